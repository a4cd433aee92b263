//! The accumulator's Model Exchange through its C API (checks shared by every FMU,
//! `fmus/common/me_checks.rs`).

#[allow(unused_macros)]
#[path = "../../common/fmu_checks.rs"]
mod fmu_checks;
#[macro_use]
#[path = "../../common/me_checks.rs"]
mod me_checks;

use accumulator::fmu::table;
use me_checks::{Point, Start, Subject};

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
                label: "gas compressed, flows in and out",
                starts: vec![
                    ("init.p", Start::Real(5e6)),
                    ("q_in", Start::Real(2e-4)),
                    ("q_out1", Start::Real(1e-4)),
                    ("q_out2", Start::Real(0.5e-4)),
                    ("dq_dp", Start::Real(1e-11)),
                ],
            },
            Point {
                label: "below the precharge pressure",
                starts: vec![
                    ("init.p", Start::Real(0.5e6)),
                    ("q_in", Start::Real(1e-4)),
                    ("q_out1", Start::Real(0.2e-4)),
                    ("q_out2", Start::Real(0.1e-4)),
                    ("dq_dp", Start::Real(1e-11)),
                ],
            },
        ],
    }
}

me_suite!();
