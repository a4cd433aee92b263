//! The line's shared library as an importer sees it: the checks shared by the rig FMUs
//! (`fmus/common/fmu_checks.rs`: exported symbols, GUID, every variable read and set), and the
//! line's own refusals through the C ABI: a bad parameter gets `fmi2Error` at the end of
//! initialization and a step longer than the delay `fmi2Discard`, each with a message that
//! names the parameter; the instance goes on from an FMU state taken
//! before the discarded step.

#[macro_use]
#[path = "../../common/fmu_checks.rs"]
mod fmu_checks;

use fmi2_cs::sys;
use fmu_checks::Instance;
use hydraulic_line::fmu::table;
use hydraulic_line::model::vr;

// 1 ms steps in the shared checks: just inside the default line's delay of 1.05 ms.
rig_fmu_tests!(table);

#[test]
fn bad_parameters_get_fmi2_error_naming_the_parameter() {
    let fmu = fmi2_cs::testing::LoadedFmu::load(&SUBJECT.library()).unwrap();
    for (vr, value, name) in [
        (vr::line_L, 0.0, "line.L"),
        (vr::line_beta_eff, -2e9, "line.beta_eff"),
    ] {
        let inst = Instance::new(&fmu, SUBJECT.guid).unwrap();
        inst.enter_initialization();
        assert_eq!(inst.set_real(vr, value), sys::fmi2Status_fmi2OK);
        // SAFETY: a live instance in initialization mode.
        let st = unsafe { (fmu.fmi2ExitInitializationMode)(inst.c) };
        assert_eq!(st, sys::fmi2Status_fmi2Error);
        assert!(
            inst.rec.has(&[name, "must be positive"]),
            "{:?}",
            inst.rec.all()
        );
    }
}

#[test]
fn a_step_longer_than_the_delay_gets_fmi2_discard() {
    let fmu = fmi2_cs::testing::LoadedFmu::load(&SUBJECT.library()).unwrap();
    let inst = Instance::new(&fmu, SUBJECT.guid).unwrap();
    inst.enter_initialization();
    inst.exit_initialization();
    let t_delay = inst.get_real(vr::T).1;
    let mut state: sys::fmi2FMUstate = std::ptr::null_mut();
    // SAFETY: a live instance; the state is written by the FMU and freed below.
    assert_eq!(
        unsafe { (fmu.fmi2GetFMUstate)(inst.c, &mut state) },
        sys::fmi2Status_fmi2OK
    );
    assert_eq!(inst.do_step(0.0, 2e-3), sys::fmi2Status_fmi2Discard);
    assert!(
        inst.rec
            .has(&["longer than the line's wave delay", "line.L"]),
        "{:?}",
        inst.rec.all()
    );
    // After the discard the importer rolls back (FMI 2.0 allows no further step without it)
    // and steps within the delay.
    // SAFETY: the state belongs to this instance and is freed once.
    unsafe {
        assert_eq!((fmu.fmi2SetFMUstate)(inst.c, state), sys::fmi2Status_fmi2OK);
        assert_eq!(inst.do_step(0.0, t_delay), sys::fmi2Status_fmi2OK);
        assert_eq!(
            (fmu.fmi2FreeFMUstate)(inst.c, &mut state),
            sys::fmi2Status_fmi2OK
        );
    }
}
