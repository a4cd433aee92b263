//! The piston pump's Model Exchange through its C API (checks shared by every FMU,
//! `fmus/common/me_checks.rs`).

#[allow(unused_macros)]
#[path = "../../common/fmu_checks.rs"]
mod fmu_checks;
#[macro_use]
#[path = "../../common/me_checks.rs"]
mod me_checks;

use me_checks::{Point, Start, Subject};
use piston_pump::fmu::table;

fn subject() -> Subject<'static> {
    let library = fmu_checks::Subject {
        package: env!("CARGO_PKG_NAME"),
        manifest_dir: env!("CARGO_MANIFEST_DIR"),
        guid: table::GUID,
        variables: table::VARIABLES,
    }
    .library();
    let (fmu, md) = me_checks::load(&library, env!("CARGO_MANIFEST_DIR"));
    Subject {
        fmu,
        md,
        points: vec![
            Point {
                label: "delivering below the relief setting",
                starts: vec![("p", Start::Real(14e6))],
            },
            Point {
                label: "relief valve open",
                starts: vec![("p", Start::Real(22.5e6))],
            },
            Point {
                label: "no relief valve, at a shaft angle",
                starts: vec![
                    ("p", Start::Real(22.5e6)),
                    ("relief.on", Start::Boolean(false)),
                    ("init.theta", Start::Real(0.7)),
                ],
            },
        ],
    }
}

me_suite!();
