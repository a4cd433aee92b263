//! The valve's Model Exchange through its C API (checks shared by every FMU,
//! `fmus/common/me_checks.rs`), at operating points that reach its modes: regulating at a
//! high and a low inlet pressure, resting on the left stop below the spring setting, pushed
//! against the right stop, with unequal throttle overlaps, stuck by Coulomb friction, the
//! printed Eq. 9 and Eq. 14, chamber cavitation enabled, and water properties from the
//! temperature.

mod common;
#[macro_use]
#[path = "../fmus/common/me_checks.rs"]
mod me_checks;

use me_checks::{Point, Start, Subject};

fn subject() -> Subject<'static> {
    let (fmu, md) = me_checks::load(&common::library_path(), env!("CARGO_MANIFEST_DIR"));
    let p = |label, starts: &[(&'static str, Start)]| Point {
        label,
        starts: starts.to_vec(),
    };
    let pu = |x: f64| ("p_u", Start::Real(x));
    Subject {
        fmu,
        md,
        points: vec![
            p("regulating at 14 MPa", &[pu(14.1e6)]),
            p(
                "regulating at 2 MPa",
                &[pu(2.1e6), ("p_d", Start::Real(0.3e6))],
            ),
            p("on the left stop", &[pu(0.4e6)]),
            // At 40 MPa the spool regulates at about 0.94 mm with the default stroke; a
            // stroke of 0.9 mm puts it on the right stop, where x is pc.x_max. With equal
            // throttles q1 = q2 makes r_m 0.5 and cancels psi_m from F_s (Eq. 9) whatever
            // the spool does: unequal overlaps show what both depend on.
            p(
                "on the right stop, unequal throttle overlaps",
                &[
                    pu(40e6),
                    ("pc.x_max", Start::Real(0.9e-3)),
                    ("pc.h02", Start::Real(1.1e-3)),
                ],
            ),
            p(
                "regulating, unequal throttle overlaps",
                &[pu(8e6), ("pc.h02", Start::Real(1.1e-3))],
            ),
            p(
                "regulating, unequal throttle overlaps, water from the temperature",
                &[
                    pu(8e6),
                    ("pc.h02", Start::Real(1.1e-3)),
                    ("fluid.properties", Start::Integer(1)),
                ],
            ),
            p(
                "stuck by friction",
                &[pu(8e6), ("pc.F_c", Start::Real(5.0))],
            ),
            p(
                "printed Eq. 9 and Eq. 14",
                &[
                    pu(8e6),
                    ("model.eq9_literal", Start::Boolean(true)),
                    ("model.eq14_literal", Start::Boolean(true)),
                ],
            ),
            p(
                "outlet below the vapour pressure, chamber cavitation",
                &[
                    pu(2.1e6),
                    ("p_d", Start::Real(1000.0)),
                    ("model.chamber_cavitation", Start::Boolean(true)),
                ],
            ),
            p(
                "chamber cavitation, water from the temperature",
                &[
                    pu(8e6),
                    ("model.chamber_cavitation", Start::Boolean(true)),
                    ("fluid.properties", Start::Integer(1)),
                ],
            ),
        ],
    }
}

me_suite!();

/// An event in which none of the valve's indicators fired (another FMU's event, in a master
/// that integrates several) leaves a spool resting on its stop there, also when the importer
/// hands back the position with rounding (3e-25 m instead of 0): the resting force, not the
/// last bit of `x`, decides.
#[test]
fn a_resting_spool_stays_on_its_stop_through_an_event_of_another_fmu() {
    let s = subject();
    let me = me_checks::in_continuous_time(&s, &s.points[2]);
    let contact = |me: &me_checks::Me<'_>| {
        let vr = common::vr("contact");
        let mut c = -1;
        // SAFETY: a live instance, one value.
        assert_eq!(
            unsafe { (me.fmu.fmi2GetInteger)(me.c, &vr, 1, &mut c) },
            common::OK
        );
        c
    };
    let resting = contact(&me);
    let mut x = me.x();
    assert_eq!(x[0], 0.0, "{}: x = {} m", s.points[2].label, x[0]);
    x[0] = 3e-25;
    assert_eq!(me.set_x(&x), common::OK);
    assert_eq!(me.enter_event(), common::OK);
    me.iterate();
    assert_eq!(me.enter_ct(), common::OK);
    assert_eq!(
        contact(&me),
        resting,
        "the spool left its stop: {}",
        me.log()
    );
    assert_eq!(me.dx()[0], 0.0);
}
