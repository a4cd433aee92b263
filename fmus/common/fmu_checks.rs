//! Checks that every rig FMU passes through its real shared library, as an importer loads it
//! (`fmi2_cs::testing::LoadedFmu`): exactly the 44 `fmi2*` symbols are exported, every
//! declared variable can be read and every parameter and input set, a wrong GUID is refused,
//! and directional derivatives, FMU states and input derivatives work through the C ABI.
//! Each FMU crate's `tests/fmu.rs` includes this file (`#[path]`) and calls it with its own
//! [`Subject`].
#![allow(dead_code)]

use std::path::PathBuf;
use std::process::Command;

use fmi2_cs::sys;
use fmi2_cs::testing::{FUNCTIONS, LoadedFmu, Recorder, exported_symbols, instantiate};
use hybrid_model::{Causality, VarInfo, VarType, Variability};

/// Declares the checks every rig FMU runs as `#[test]` functions of the including test crate:
/// the exported symbols, the GUID check, and every variable read and set (with `n` steps of
/// `h` s between reading and setting; 50 of 1 ms unless given as `steps = (h, n)`). With
/// `$known = value, $unknown, tol` it adds the directional derivative `d unknown / d known` at
/// `known = value`, checked against a finite difference (relative tolerance `tol`), with a step
/// repeated from a restored FMU state (for FMUs with an input). `table` is the crate's
/// generated `fmu::table` module.
macro_rules! rig_fmu_tests {
    ($table:ident) => {
        rig_fmu_tests!($table, steps = (1e-3, 50));
    };
    ($table:ident, steps = ($h:expr, $n:expr)) => {
        const SUBJECT: fmu_checks::Subject = fmu_checks::Subject {
            package: env!("CARGO_PKG_NAME"),
            manifest_dir: env!("CARGO_MANIFEST_DIR"),
            guid: $table::GUID,
            variables: $table::VARIABLES,
        };

        #[test]
        fn exports_exactly_the_fmi2_functions() {
            fmu_checks::exports_exactly_the_fmi2_functions(&SUBJECT);
        }

        #[test]
        fn a_wrong_guid_is_refused() {
            fmu_checks::a_wrong_guid_is_refused(&SUBJECT);
        }

        #[test]
        fn every_variable_can_be_read_and_set() {
            fmu_checks::every_variable_can_be_read_and_set(&SUBJECT, $h, $n);
        }
    };
    ($table:ident, $known:literal = $value:expr, $unknown:literal, $tol:expr) => {
        rig_fmu_tests!($table);

        #[test]
        fn directional_derivative_and_fmu_state() {
            fmu_checks::derivatives_and_states_through_the_c_abi(
                &SUBJECT, $known, $value, $unknown, $tol,
            );
        }
    };
}

pub const OK: sys::fmi2Status = sys::fmi2Status_fmi2OK;

/// The FMU crate under test.
pub struct Subject {
    /// Cargo package name (e.g. `piston-pump`).
    pub package: &'static str,
    /// `CARGO_MANIFEST_DIR` of the package.
    pub manifest_dir: &'static str,
    /// The generated GUID.
    pub guid: &'static str,
    /// The generated variable table.
    pub variables: &'static [VarInfo],
}

impl Subject {
    /// The package's cdylib next to the test executable (`cargo test` builds it with the
    /// tests), built here with the same cargo and profile if it is missing.
    pub fn library(&self) -> PathBuf {
        let exe = std::env::current_exe().expect("test executable path");
        let deps = exe.parent().expect("deps directory").to_path_buf();
        let file = format!(
            "{}{}{}",
            std::env::consts::DLL_PREFIX,
            self.package.replace('-', "_"),
            std::env::consts::DLL_SUFFIX
        );
        let candidates = [deps.join(&file), deps.parent().unwrap().join(&file)];
        if let Some(found) = candidates.iter().find(|p| p.is_file()) {
            return found.clone();
        }
        let release = deps
            .parent()
            .unwrap()
            .file_name()
            .is_some_and(|n| n == "release");
        let mut cmd = Command::new(env!("CARGO"));
        cmd.args(["build", "--lib", "--manifest-path"])
            .arg(format!("{}/Cargo.toml", self.manifest_dir));
        if release {
            cmd.arg("--release");
        }
        assert!(
            cmd.status().expect("cargo runs").success(),
            "building {} failed",
            self.package
        );
        candidates
            .into_iter()
            .find(|p| p.is_file())
            .unwrap_or_else(|| panic!("{file} not found near {}", deps.display()))
    }

    pub fn load(&self) -> LoadedFmu {
        LoadedFmu::load(&self.library()).expect("the FMU library loads and resolves all functions")
    }

    fn var(&self, name: &str) -> &VarInfo {
        self.variables
            .iter()
            .find(|v| v.name == name)
            .unwrap_or_else(|| panic!("no variable {name}"))
    }
}

/// An instance with its logger; freed on drop.
pub struct Instance<'a> {
    pub fmu: &'a LoadedFmu,
    pub c: sys::fmi2Component,
    pub rec: Box<Recorder>,
    _cb: Box<sys::fmi2CallbackFunctions>,
}

impl<'a> Instance<'a> {
    /// `fmi2Instantiate` with `guid`; if it returned NULL, the messages the FMU logged.
    pub fn new(fmu: &'a LoadedFmu, guid: &str) -> Result<Self, Vec<String>> {
        let rec = Box::new(Recorder::default());
        let co_simulation = sys::fmi2Type_fmi2CoSimulation;
        let (c, cb) = instantiate(fmu, "rig-test", co_simulation, guid, &rec, false);
        if c.is_null() {
            return Err(rec.all().into_iter().map(|r| r.message).collect());
        }
        Ok(Self {
            fmu,
            c,
            rec,
            _cb: cb,
        })
    }

    pub fn get_real(&self, vr: u32) -> (sys::fmi2Status, f64) {
        let mut x = f64::NAN;
        // SAFETY: a live instance, one value reference, one output slot.
        let s = unsafe { (self.fmu.fmi2GetReal)(self.c, &vr, 1, &mut x) };
        (s, x)
    }

    pub fn set_real(&self, vr: u32, x: f64) -> sys::fmi2Status {
        // SAFETY: as above.
        unsafe { (self.fmu.fmi2SetReal)(self.c, &vr, 1, &x) }
    }

    pub fn get_integer(&self, vr: u32) -> (sys::fmi2Status, sys::fmi2Integer) {
        let mut i: sys::fmi2Integer = -1;
        // SAFETY: as above.
        let s = unsafe { (self.fmu.fmi2GetInteger)(self.c, &vr, 1, &mut i) };
        (s, i)
    }

    pub fn set_integer(&self, vr: u32, i: sys::fmi2Integer) -> sys::fmi2Status {
        // SAFETY: as above.
        unsafe { (self.fmu.fmi2SetInteger)(self.c, &vr, 1, &i) }
    }

    pub fn get_boolean(&self, vr: u32) -> (sys::fmi2Status, sys::fmi2Boolean) {
        let mut b: sys::fmi2Boolean = -1;
        // SAFETY: as above.
        let s = unsafe { (self.fmu.fmi2GetBoolean)(self.c, &vr, 1, &mut b) };
        (s, b)
    }

    pub fn set_boolean(&self, vr: u32, b: sys::fmi2Boolean) -> sys::fmi2Status {
        // SAFETY: as above.
        unsafe { (self.fmu.fmi2SetBoolean)(self.c, &vr, 1, &b) }
    }

    /// setupExperiment(start 0), enterInitializationMode.
    pub fn enter_initialization(&self) {
        // SAFETY: a live instance.
        unsafe {
            assert_eq!(
                (self.fmu.fmi2SetupExperiment)(self.c, 0, 0.0, 0.0, 0, 0.0),
                OK
            );
            assert_eq!((self.fmu.fmi2EnterInitializationMode)(self.c), OK);
        }
    }

    pub fn exit_initialization(&self) {
        // SAFETY: a live instance.
        assert_eq!(
            unsafe { (self.fmu.fmi2ExitInitializationMode)(self.c) },
            OK,
            "{:?}",
            self.rec.all()
        );
    }

    pub fn do_step(&self, t: f64, h: f64) -> sys::fmi2Status {
        // SAFETY: a live instance.
        unsafe { (self.fmu.fmi2DoStep)(self.c, t, h, 1) }
    }
}

impl Drop for Instance<'_> {
    fn drop(&mut self) {
        // SAFETY: the instance is live and freed once.
        unsafe { (self.fmu.fmi2FreeInstance)(self.c) };
    }
}

/// `nm -D` shows exactly the 44 FMI 2.0 functions (common, Model Exchange, Co-Simulation).
pub fn exports_exactly_the_fmi2_functions(s: &Subject) {
    let names = exported_symbols(&s.library()).expect("nm runs");
    let mut expected: Vec<String> = FUNCTIONS.iter().map(|f| (*f).to_owned()).collect();
    expected.sort();
    assert_eq!(names, expected);
}

/// A GUID other than the model description's makes `fmi2Instantiate` return NULL, and the
/// logger says why.
pub fn a_wrong_guid_is_refused(s: &Subject) {
    let fmu = s.load();
    let wrong = "{00000000-0000-8000-8000-000000000000}";
    assert_ne!(wrong, s.guid);
    let messages = Instance::new(&fmu, wrong)
        .err()
        .expect("a wrong GUID is refused");
    assert!(
        messages
            .iter()
            .any(|m| m.contains("GUID") || m.contains("guid")),
        "{messages:?}"
    );
    assert!(Instance::new(&fmu, s.guid).is_ok());
}

/// In initialization mode every variable reads as a finite value (Booleans as 0 or 1); every
/// parameter and input takes a value (its own, written back) and exactly they may be set;
/// after initialization and `steps` steps of `h` seconds every variable still reads finite.
pub fn every_variable_can_be_read_and_set(s: &Subject, h: f64, steps: usize) {
    let fmu = s.load();
    let inst = Instance::new(&fmu, s.guid).expect("instantiates");
    inst.enter_initialization();
    let read_all = |phase: &str| {
        for v in s.variables {
            match v.ty {
                VarType::Real => {
                    let (st, x) = inst.get_real(v.vr);
                    assert_eq!(
                        st,
                        OK,
                        "{phase}: reading {} failed: {:?}",
                        v.name,
                        inst.rec.all()
                    );
                    assert!(x.is_finite(), "{phase}: {} = {x}", v.name);
                }
                VarType::Integer => {
                    let (st, _) = inst.get_integer(v.vr);
                    assert_eq!(st, OK, "{phase}: reading {} failed", v.name);
                }
                VarType::Boolean => {
                    let (st, b) = inst.get_boolean(v.vr);
                    assert_eq!(st, OK, "{phase}: reading {} failed", v.name);
                    assert!(b == 0 || b == 1, "{phase}: {} = {b}", v.name);
                }
                other => panic!("{}: unexpected type {other:?}", v.name),
            }
        }
    };
    read_all("initialization mode");
    let write_back = |inst: &Instance<'_>, v: &VarInfo| match v.ty {
        VarType::Real => inst.set_real(v.vr, inst.get_real(v.vr).1),
        VarType::Integer => inst.set_integer(v.vr, inst.get_integer(v.vr).1),
        _ => inst.set_boolean(v.vr, inst.get_boolean(v.vr).1),
    };
    let (settable, fixed): (Vec<&VarInfo>, Vec<&VarInfo>) = s
        .variables
        .iter()
        .partition(|v| matches!(v.causality, Causality::Parameter | Causality::Input));
    for v in settable {
        assert_eq!(
            write_back(&inst, v),
            OK,
            "setting {} failed: {:?}",
            v.name,
            inst.rec.all()
        );
    }
    // A refused set puts the instance into the error state: one fresh instance each.
    for v in fixed {
        let other = Instance::new(&fmu, s.guid).expect("instantiates");
        other.enter_initialization();
        assert_ne!(
            write_back(&other, v),
            OK,
            "{} ({:?}) must not be settable",
            v.name,
            v.causality
        );
    }
    inst.exit_initialization();
    read_all("after initialization");
    for k in 0..steps {
        assert_eq!(
            inst.do_step(k as f64 * h, h),
            OK,
            "step {k}: {:?}",
            inst.rec.all()
        );
    }
    read_all("after the steps");
    assert!(
        inst.rec.violations().is_empty(),
        "{:?}",
        inst.rec.violations()
    );
}

/// Through the C ABI: `output` reacts to `input` as the directional derivative says
/// (against a finite difference of two instances), and an FMU state taken before a step with
/// a ramped `input` gives the same output again when the step is repeated after restoring it.
pub fn derivatives_and_states_through_the_c_abi(
    s: &Subject,
    input: &str,
    value: f64,
    output: &str,
    h: f64,
) {
    let fmu = s.load();
    let (u, y) = (s.var(input), s.var(output));
    let start = |x: f64| {
        let inst = Instance::new(&fmu, s.guid).expect("instantiates");
        inst.enter_initialization();
        assert_eq!(inst.set_real(u.vr, x), OK);
        inst.exit_initialization();
        inst
    };
    let a = start(value);
    let mut dy = f64::NAN;
    let seed = 1.0;
    // SAFETY: a live instance, one unknown and one known.
    let st = unsafe { (fmu.fmi2GetDirectionalDerivative)(a.c, &y.vr, 1, &u.vr, 1, &seed, &mut dy) };
    assert_eq!(st, OK, "{:?}", a.rec.all());
    let d = 1e-4 * value.abs().max(u.nominal);
    let (hi, lo) = (start(value + d), start(value - d));
    let fd = (hi.get_real(y.vr).1 - lo.get_real(y.vr).1) / (2.0 * d);
    assert!(
        (dy - fd).abs() <= 1e-4 * fd.abs().max(1e-30),
        "d{output}/d{input}: directional {dy} vs finite difference {fd}"
    );

    // FMU state round trip with a ramped input.
    let rate = value.abs().max(u.nominal) / h * 1e-2;
    let order = 1;
    let mut state: sys::fmi2FMUstate = std::ptr::null_mut();
    // SAFETY: a live instance; the state pointer is written by the FMU and freed below.
    unsafe {
        assert_eq!(
            (fmu.fmi2SetRealInputDerivatives)(a.c, &u.vr, 1, &order, &rate),
            OK
        );
        assert_eq!((fmu.fmi2GetFMUstate)(a.c, &mut state), OK);
    }
    assert_eq!(a.do_step(0.0, h), OK, "{:?}", a.rec.all());
    let first = a.get_real(y.vr).1;
    let ramped = a.get_real(u.vr).1;
    assert!((ramped - (value + rate * h)).abs() <= 1e-12 * ramped.abs().max(1.0));
    // SAFETY: the state belongs to this instance.
    unsafe {
        assert_eq!((fmu.fmi2SetFMUstate)(a.c, state), OK);
    }
    assert_eq!(a.do_step(0.0, h), OK);
    assert_eq!(a.get_real(y.vr).1.to_bits(), first.to_bits());
    // SAFETY: freeing the state once.
    unsafe {
        assert_eq!((fmu.fmi2FreeFMUstate)(a.c, &mut state), OK);
    }
}

/// An operating point for [`output_derivatives_match_a_short_step`]: start values set in
/// initialization mode, input ramps, and warm-up steps along them before the check.
pub struct OutputDerivativePoint {
    /// What the point is, for messages.
    pub name: &'static str,
    /// `(variable, value)` set in initialization mode.
    pub start: &'static [(&'static str, f64)],
    /// `(input, rate per s)` given by `fmi2SetRealInputDerivatives` (order 1) after
    /// initialization.
    pub rates: &'static [(&'static str, f64)],
    /// `n` warm-up steps of `h` s along the ramps before the check, as `(h, n)`.
    pub warmup: (f64, usize),
    /// Whether some output feeds through from a ramped input (then the check also shows that
    /// the ramps' term matters at this point).
    pub feedthrough: bool,
}

/// At each point, through the C ABI: [`output_derivatives_over_a_step`] with a step of `h` s.
pub fn output_derivatives_at_points(
    s: &Subject,
    points: &[OutputDerivativePoint],
    h: f64,
    tol: f64,
) {
    let fmu = s.load();
    for p in points {
        let inst = Instance::new(&fmu, s.guid).expect("instantiates");
        inst.enter_initialization();
        for &(name, x) in p.start {
            assert_eq!(inst.set_real(s.var(name).vr, x), OK, "{}: {name}", p.name);
        }
        inst.exit_initialization();
        let rates: Vec<(u32, f64)> = p.rates.iter().map(|&(n, r)| (s.var(n).vr, r)).collect();
        set_input_rates(&fmu, inst.c, &rates);
        let (h0, n) = p.warmup;
        for k in 0..n {
            assert_eq!(
                inst.do_step(k as f64 * h0, h0),
                OK,
                "{}: warm-up step {k}",
                p.name
            );
        }
        let t = n as f64 * h0;
        let worst = output_derivatives_over_a_step(
            &fmu,
            inst.c,
            s.variables,
            (&rates, p.feedthrough),
            t,
            h,
            tol,
        );
        println!("{}: {}", p.name, worst);
    }
}

/// `fmi2SetRealInputDerivatives` (order 1) of each `(input, rate)`.
fn set_input_rates(fmu: &LoadedFmu, c: sys::fmi2Component, rates: &[(u32, f64)]) {
    for &(vr, rate) in rates {
        // SAFETY: a live instance, one value.
        let st = unsafe { (fmu.fmi2SetRealInputDerivatives)(c, &vr, 1, &1, &rate) };
        assert_eq!(st, OK, "input derivative of value reference {vr}");
    }
}

/// Through the C ABI, at time `t` of an instance in step mode whose inputs move at `ramps.0`
/// (`(input, rate per s)`, set again here): `fmi2GetRealOutputDerivatives` (order 1) of every
/// continuous Real output at the start and at the end of one `fmi2DoStep` of `h` s, averaged
/// (the trapezoidal rule, error O(h^2)), equals the output's difference quotient over the step,
/// to `tol` relative or `1e-10` of `max(|output|, nominal)` per step. With `ramps.1` (an output
/// feeds through from a ramped input) the ramps must matter as well: with the input derivatives
/// zero, some output's derivative changes by more than `100 tol` relative (so a derivative that
/// ignored them would fail). Returns the worst output and its relative disagreement, and the
/// shortest time scale of an output, as text.
pub fn output_derivatives_over_a_step(
    fmu: &LoadedFmu,
    c: sys::fmi2Component,
    variables: &[VarInfo],
    ramps: (&[(u32, f64)], bool),
    t: f64,
    h: f64,
    tol: f64,
) -> String {
    let (rates, feedthrough) = ramps;
    let outputs: Vec<&VarInfo> = variables
        .iter()
        .filter(|v| {
            v.ty == VarType::Real
                && v.causality == Causality::Output
                && v.variability == Variability::Continuous
        })
        .collect();
    let vrs: Vec<u32> = outputs.iter().map(|v| v.vr).collect();
    let n = vrs.len();
    let orders = vec![1; n];
    let read = |what: &str| {
        let (mut y, mut d) = (vec![f64::NAN; n], vec![f64::NAN; n]);
        // SAFETY: a live instance; arrays of n.
        unsafe {
            assert_eq!(
                (fmu.fmi2GetReal)(c, vrs.as_ptr(), n, y.as_mut_ptr()),
                OK,
                "{what}"
            );
            let st = (fmu.fmi2GetRealOutputDerivatives)(
                c,
                vrs.as_ptr(),
                n,
                orders.as_ptr(),
                d.as_mut_ptr(),
            );
            assert_eq!(st, OK, "output derivatives {what}");
        }
        (y, d)
    };
    set_input_rates(fmu, c, rates);
    let (y0, d0) = read("at the start of the step");
    // SAFETY: a live instance.
    assert_eq!(unsafe { (fmu.fmi2DoStep)(c, t, h, 1) }, OK, "step at {t} s");
    let (y1, d1) = read("at the end of the step");
    let mut worst = (0.0, "");
    for (i, v) in outputs.iter().enumerate() {
        let secant = (y1[i] - y0[i]) / h;
        let mean = 0.5 * (d0[i] + d1[i]);
        let floor = 1e-10 * y0[i].abs().max(y1[i].abs()).max(v.nominal) / h;
        let err = (mean - secant).abs();
        assert!(
            err <= tol * secant.abs().max(mean.abs()) + floor,
            "d{}/dt at {t} s: fmi2GetRealOutputDerivatives {} .. {} (mean {mean}) vs the step's \
             difference quotient {secant}",
            v.name,
            d0[i],
            d1[i]
        );
        let rel = err / secant.abs().max(mean.abs()).max(floor);
        if rel >= worst.0 {
            worst = (rel, v.name);
        }
    }
    let still: Vec<(u32, f64)> = rates.iter().map(|&(vr, _)| (vr, 0.0)).collect();
    set_input_rates(fmu, c, &still);
    let (_, d_still) = read("with the ramps stopped");
    let moved = (0..n).any(|i| (d_still[i] - d1[i]).abs() > 100.0 * tol * d1[i].abs());
    assert!(
        moved || !feedthrough,
        "at {t} s the input ramps change no output derivative by more than {} relative: the \
         point does not test their term",
        100.0 * tol
    );
    // The shortest time scale |dy/dt| / |d2y/dt2| (the second derivative from the first
    // derivatives at both ends of the step): what a second-order extrapolation term is measured
    // against.
    let (tau, fastest) = (0..n)
        .filter(|&i| d1[i] != d0[i])
        .map(|i| {
            (
                0.5 * (d0[i] + d1[i]).abs() * h / (d1[i] - d0[i]).abs(),
                outputs[i].name,
            )
        })
        .fold((f64::INFINITY, "-"), |a, b| if b.0 < a.0 { b } else { a });
    format!(
        "worst agreement of the output derivatives with a {h} s step: d{}/dt, {:.1e} relative; \
         shortest |dy/dt| / |d2y/dt2|: {tau:.2e} s ({fastest})",
        worst.1, worst.0
    )
}
