//! The table source's shared library as an importer sees it: the checks shared by the rig
//! FMUs (`fmus/common/fmu_checks.rs`: exports, GUID, every variable read and set), a table
//! refused at initialization with the breakpoint named, and Co-Simulation steps that land
//! exactly on the table.

#[macro_use]
#[path = "../../common/fmu_checks.rs"]
mod fmu_checks;

use fmi2_cs::sys;
use fmu_checks::Instance;
use table_source::fmu::table;
use table_source::model::vr;

// A table source steps through its breakpoints: 150 steps of 10 ms.
rig_fmu_tests!(table, steps = (1e-2, 150));

const OK: sys::fmi2Status = sys::fmi2Status_fmi2OK;

/// Sets the table `(t_i, y_i)` in initialization mode.
fn set_table(inst: &Instance<'_>, points: &[(f64, f64)]) {
    assert_eq!(inst.set_integer(vr::n, points.len() as i32), OK);
    for (i, &(t, y)) in points.iter().enumerate() {
        assert_eq!(inst.set_real(vr::t_1 + i as u32, t), OK);
        assert_eq!(inst.set_real(vr::y_1 + i as u32, y), OK);
    }
}

#[test]
fn a_table_whose_times_do_not_increase_is_refused_naming_the_breakpoint() {
    let fmu = fmi2_cs::testing::LoadedFmu::load(&SUBJECT.library()).expect("loads");
    let inst = Instance::new(&fmu, SUBJECT.guid).expect("instantiates");
    inst.enter_initialization();
    set_table(&inst, &[(0.0, 1.0), (2.0, 1.0), (2.0, 3.0)]);
    // SAFETY: a live instance in initialization mode.
    let st = unsafe { (fmu.fmi2ExitInitializationMode)(inst.c) };
    assert_eq!(st, sys::fmi2Status_fmi2Error);
    let messages: Vec<String> = inst.rec.all().into_iter().map(|r| r.message).collect();
    assert!(
        messages
            .iter()
            .any(|m| m.contains("t_3 = 2 s is not greater than t_2 = 2 s")),
        "{messages:?}"
    );
    // Too many breakpoints: the declared range of n refuses the value itself.
    let other = Instance::new(&fmu, SUBJECT.guid).expect("instantiates");
    other.enter_initialization();
    assert_ne!(other.set_integer(vr::n, 33), OK);
}

#[test]
fn steps_that_straddle_breakpoints_give_the_table_exactly() {
    let fmu = fmi2_cs::testing::LoadedFmu::load(&SUBJECT.library()).expect("loads");
    let inst = Instance::new(&fmu, SUBJECT.guid).expect("instantiates");
    inst.enter_initialization();
    let points = [(0.05, 1.0), (0.13, 0.2), (0.31, 0.2), (0.37, 0.9)];
    set_table(&inst, &points);
    inst.exit_initialization();
    assert_eq!(inst.get_real(vr::y).1, 1.0);
    let h = 0.04;
    for k in 0..12 {
        let t = k as f64 * h;
        assert_eq!(inst.do_step(t, h), OK, "{:?}", inst.rec.all());
        let t_end = t + h;
        let want = interpolate(&points, t_end);
        let got = inst.get_real(vr::y).1;
        assert!((got - want).abs() <= 1e-14, "t = {t_end}: {got} vs {want}");
    }
}

/// The table's value at `t` by a direct search over the segments.
fn interpolate(points: &[(f64, f64)], t: f64) -> f64 {
    let first = points[0];
    let last = points[points.len() - 1];
    if t <= first.0 {
        return first.1;
    }
    if t >= last.0 {
        return last.1;
    }
    for w in points.windows(2) {
        let ((ta, ya), (tb, yb)) = (w[0], w[1]);
        if ta <= t && t <= tb {
            return ya + (yb - ya) * (t - ta) / (tb - ta);
        }
    }
    unreachable!("t inside the table")
}
