//! The needle valve's Model Exchange through its C API (checks shared by every FMU,
//! `fmus/common/me_checks.rs`).

#[allow(unused_macros)]
#[path = "../../common/fmu_checks.rs"]
mod fmu_checks;
#[macro_use]
#[path = "../../common/me_checks.rs"]
mod me_checks;

use me_checks::{Point, Start, Subject};
use needle_valve::fmu::table;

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
                label: "turbulent forward flow, half open",
                starts: vec![
                    ("p_u", Start::Real(2.1e6)),
                    ("p_d", Start::Real(1.1e6)),
                    ("opening", Start::Real(0.5)),
                ],
            },
            Point {
                label: "laminar reverse flow",
                starts: vec![
                    ("p_u", Start::Real(1.0e6)),
                    ("p_d", Start::Real(1.0005e6)),
                    ("opening", Start::Real(0.3)),
                ],
            },
        ],
    }
}

me_suite!();
