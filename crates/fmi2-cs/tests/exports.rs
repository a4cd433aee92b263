//! The example FMU `examples/lag_fmu.rs` as a real shared library: exactly the 44 FMI 2.0
//! functions are exported (nothing else), every one resolves with `dlsym` as fmpy does, and a
//! short simulation through the loaded library works, as Co-Simulation and as Model Exchange.
//!
//! `cargo test` builds examples along with the tests; when only this test target is built
//! (`cargo test --test exports`), the library is built here with the same cargo (always
//! asked, so that a stale library is never loaded).

#[path = "support/recorder.rs"]
mod recorder;

use std::path::PathBuf;
use std::process::Command;
use std::sync::OnceLock;

use fmi2_cs::sys;
use libloading::{Library, Symbol};

use fmi2_cs::testing::FUNCTIONS;

/// Path of the example FMU library, brought up to date first (once per test process).
fn library_path() -> PathBuf {
    static PATH: OnceLock<PathBuf> = OnceLock::new();
    PATH.get_or_init(build).clone()
}

fn build() -> PathBuf {
    let exe = std::env::current_exe().unwrap();
    let profile_dir = exe.parent().unwrap().parent().unwrap().to_path_buf();
    let lib = profile_dir.join("examples").join(format!(
        "{}lag_fmu{}",
        std::env::consts::DLL_PREFIX,
        std::env::consts::DLL_SUFFIX
    ));
    // Always through cargo (a no-op when `cargo test` built the examples already): a library
    // left from an older build must not be tested.
    let release = profile_dir.file_name().is_some_and(|n| n == "release");
    let mut cmd = Command::new(env!("CARGO"));
    cmd.args(["build", "--example", "lag_fmu", "--manifest-path"])
        .arg(concat!(env!("CARGO_MANIFEST_DIR"), "/Cargo.toml"));
    if release {
        cmd.arg("--release");
    }
    let status = cmd.status().expect("cargo runs");
    assert!(status.success(), "building the example FMU failed");
    assert!(lib.exists(), "{} missing", lib.display());
    lib
}

#[test]
fn exports_exactly_the_fmi2_functions() {
    let lib = library_path();
    let out = Command::new("nm")
        .args(["-D", "--defined-only", "--format=posix"])
        .arg(&lib)
        .output()
        .expect("nm (binutils) is installed");
    assert!(out.status.success());
    let mut names: Vec<String> = String::from_utf8(out.stdout)
        .unwrap()
        .lines()
        .filter_map(|l| l.split_whitespace().next().map(str::to_owned))
        .collect();
    names.sort();
    let mut expected: Vec<String> = FUNCTIONS.iter().map(|s| (*s).to_owned()).collect();
    expected.sort();
    assert_eq!(names, expected);
}

/// An instance `name` of the example FMU of type `ty` through the loaded library (NULL if
/// refused; `fmi2FreeInstance` frees it).
///
/// # Safety
///
/// `callbacks` outlives the instance.
unsafe fn instantiate(
    fmu: &fmi2_cs::testing::LoadedFmu,
    name: &std::ffi::CStr,
    ty: sys::fmi2Type,
    callbacks: &sys::fmi2CallbackFunctions,
) -> sys::fmi2Component {
    // SAFETY: valid strings and callbacks, as the standard requires.
    unsafe {
        (fmu.fmi2Instantiate)(
            name.as_ptr(),
            ty,
            c"{8c4e810f-3df3-4a00-8276-176fa3c9f000}".as_ptr(),
            std::ptr::null(),
            callbacks,
            0,
            0,
        )
    }
}

#[test]
fn every_function_resolves_and_a_simulation_runs() {
    let path = library_path();
    // SAFETY: loading our own example library, whose initializers are plain Rust.
    let lib = unsafe { Library::new(&path) }.unwrap();
    for name in FUNCTIONS {
        // SAFETY: only the address is looked up.
        let sym: Result<Symbol<'_, unsafe extern "C" fn()>, _> =
            unsafe { lib.get(name.as_bytes()) };
        assert!(sym.is_ok(), "{name} does not resolve");
    }
    // The simulation through the same symbols, each typed by the standard's typedef.
    let fmu = fmi2_cs::testing::LoadedFmu::load(&path).unwrap();
    let rec = recorder::Recorder::default();
    let cb = recorder::callbacks(Some(&rec));
    // SAFETY: the functions of the loaded library, called as the standard requires.
    unsafe {
        let c = instantiate(&fmu, c"lag", sys::fmi2Type_fmi2CoSimulation, &cb);
        assert!(!c.is_null(), "{:?}", rec.all());
        assert_eq!((fmu.fmi2SetupExperiment)(c, 0, 0.0, 0.0, 0, 0.0), 0);
        assert_eq!((fmu.fmi2SetReal)(c, &0, 1, &0.5), 0); // tau
        assert_eq!((fmu.fmi2EnterInitializationMode)(c), 0);
        assert_eq!((fmu.fmi2ExitInitializationMode)(c), 0);
        assert_eq!((fmu.fmi2SetReal)(c, &1, 1, &1.0), 0); // u
        let mut t = 0.0;
        let mut expected = 0.0f64;
        for _ in 0..10 {
            assert_eq!((fmu.fmi2DoStep)(c, t, 0.05, 1), 0);
            expected = 1.0 + (expected - 1.0) * (-0.05f64 / 0.5).exp();
            t += 0.05;
        }
        let mut y = 0.0;
        assert_eq!((fmu.fmi2GetReal)(c, &2, 1, &mut y), 0);
        assert_eq!(y, expected);
        // An error through the loaded library is logged through the recorder.
        assert_eq!(
            (fmu.fmi2SetReal)(c, &1, 1, &f64::NAN),
            sys::fmi2Status_fmi2Error
        );
        assert!(
            rec.all()
                .iter()
                .any(|r| r.message == "fmi2SetReal: u = NaN is not a finite number")
        );
        (fmu.fmi2FreeInstance)(c);
        assert!(rec.violations().is_empty());
    }
}

/// Model Exchange through the loaded library ([`fmi2_cs::testing::LoadedFmu`], every function
/// typed by the standard's typedef), integrated with explicit Euler as the simplest importer
/// would: the result is Euler's, `y_n = 1 - (1 - h / tau)^n` for a unit step of `u`.
#[test]
fn a_model_exchange_simulation_through_the_loaded_library() {
    let fmu = fmi2_cs::testing::LoadedFmu::load(&library_path()).unwrap();
    let rec = recorder::Recorder::default();
    let cb = recorder::callbacks(Some(&rec));
    // SAFETY: the functions of the loaded library, called as the standard requires.
    unsafe {
        let c = instantiate(&fmu, c"lag-me", sys::fmi2Type_fmi2ModelExchange, &cb);
        assert!(!c.is_null(), "{:?}", rec.all());
        let (tau, h) = (0.5, 0.01);
        assert_eq!((fmu.fmi2SetReal)(c, &0, 1, &tau), 0);
        assert_eq!((fmu.fmi2EnterInitializationMode)(c), 0);
        assert_eq!((fmu.fmi2ExitInitializationMode)(c), 0);
        let mut info = sys::fmi2EventInfo::default();
        assert_eq!((fmu.fmi2NewDiscreteStates)(c, &mut info), 0);
        assert_eq!(info.newDiscreteStatesNeeded, 0);
        assert_eq!((fmu.fmi2EnterContinuousTimeMode)(c), 0);
        assert_eq!((fmu.fmi2SetReal)(c, &1, 1, &1.0), 0); // u, a continuous input
        let (mut x, mut dx) = ([0.0], [0.0]);
        assert_eq!((fmu.fmi2GetContinuousStates)(c, x.as_mut_ptr(), 1), 0);
        assert_eq!(x, [0.0]);
        let mut t = 0.0;
        for _ in 0..20 {
            assert_eq!((fmu.fmi2GetDerivatives)(c, dx.as_mut_ptr(), 1), 0);
            x[0] += h * dx[0];
            t += h;
            assert_eq!((fmu.fmi2SetTime)(c, t), 0);
            assert_eq!((fmu.fmi2SetContinuousStates)(c, x.as_ptr(), 1), 0);
            let (mut enter, mut terminate) = (1, 1);
            assert_eq!(
                (fmu.fmi2CompletedIntegratorStep)(c, 1, &mut enter, &mut terminate),
                0
            );
            assert_eq!((enter, terminate), (0, 0));
        }
        let mut y = 0.0;
        assert_eq!((fmu.fmi2GetReal)(c, &2, 1, &mut y), 0);
        let euler = 1.0 - (1.0 - h / tau).powi(20);
        assert!((y - euler).abs() < 1e-12, "{y} vs {euler}");
        // One state, so nx = 2 is refused.
        let mut two = [0.0; 2];
        assert_eq!(
            (fmu.fmi2GetDerivatives)(c, two.as_mut_ptr(), 2),
            sys::fmi2Status_fmi2Error
        );
        assert!(rec.has(&["fmi2GetDerivatives: nx = 2, but Lag has numberOfContinuousStates = 1"]));
        (fmu.fmi2FreeInstance)(c);
    }
    assert!(rec.violations().is_empty());
}
