//! Shared helpers for the tests that drive the built valve library through its C API, as an
//! importer does: find (or build) the `.so`, load it, and create instances with a recording
//! logger. Each test binary uses a part of this, hence the `dead_code` allowance.
#![allow(dead_code)]

use std::ffi::{CString, c_char};
use std::path::{Path, PathBuf};
use std::process::Command;
use std::ptr::null_mut;
use std::sync::OnceLock;

pub use fmi2_cs::sys;
// Not every test binary uses every helper.
#[allow(unused_imports)]
pub use fmi2_cs::testing::{LoadedFmu, Recorder, callbacks, instantiate};

/// `fmi2OK` and friends, as the C API returns them.
pub const OK: sys::fmi2Status = sys::fmi2Status_fmi2OK;
/// `fmi2Warning`.
pub const WARNING: sys::fmi2Status = sys::fmi2Status_fmi2Warning;
/// `fmi2Discard`.
pub const DISCARD: sys::fmi2Status = sys::fmi2Status_fmi2Discard;
/// `fmi2Error`.
pub const ERROR: sys::fmi2Status = sys::fmi2Status_fmi2Error;
/// `fmi2Fatal`.
pub const FATAL: sys::fmi2Status = sys::fmi2Status_fmi2Fatal;

/// The model description of the valve, parsed by the same code that generates the Rust tables.
pub fn model_description() -> &'static fmi2_build::ModelDescription {
    static MD: OnceLock<fmi2_build::ModelDescription> = OnceLock::new();
    MD.get_or_init(|| {
        fmi2_build::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join("modelDescription.xml"))
            .expect("modelDescription.xml loads")
    })
}

/// Value reference of the variable `name` (panics if it is not declared).
pub fn vr(name: &str) -> u32 {
    model_description()
        .variable(name)
        .unwrap_or_else(|| panic!("{name} is not declared"))
        .vr
}

/// The valve's shared library built with this test binary, built by cargo if missing.
///
/// `cargo test` compiles the cdylib into `target/<profile>/deps/` next to the test binaries
/// but does not copy it up to `target/<profile>/`: the copy there may be stale, so `deps/`
/// comes first.
pub fn library_path() -> PathBuf {
    static PATH: OnceLock<PathBuf> = OnceLock::new();
    PATH.get_or_init(|| {
        let exe = std::env::current_exe().unwrap();
        let deps_dir = exe.parent().unwrap().to_path_buf();
        let profile_dir = deps_dir.parent().unwrap().to_path_buf();
        let name = format!(
            "{}pc_flow_control_valve{}",
            std::env::consts::DLL_PREFIX,
            std::env::consts::DLL_SUFFIX
        );
        if deps_dir.join(&name).exists() {
            return deps_dir.join(&name);
        }
        let mut cmd = Command::new(env!("CARGO"));
        cmd.args(["build", "--lib", "-p", "pc-flow-control-valve"]);
        if profile_dir.file_name().is_some_and(|n| n == "release") {
            cmd.arg("--release");
        }
        assert!(
            cmd.status().expect("cargo runs").success(),
            "building {name} failed"
        );
        profile_dir.join(&name)
    })
    .clone()
}

/// The loaded valve library (one per test process, like an importer's).
pub fn fmu() -> &'static LoadedFmu {
    static FMU: OnceLock<LoadedFmu> = OnceLock::new();
    FMU.get_or_init(|| LoadedFmu::load(&library_path()).expect("the valve library loads"))
}

/// One instance with its recorder and callbacks (kept alive together), freed on drop.
pub struct Instance {
    /// The component pointer.
    pub c: sys::fmi2Component,
    /// The messages the instance logged.
    pub rec: Box<Recorder>,
    _callbacks: Box<sys::fmi2CallbackFunctions>,
}

// SAFETY: an FMU instance may be used from any one thread at a time (the FMU keeps no
// thread-local or global state); the tests move instances into threads, never share them.
unsafe impl Send for Instance {}

impl Instance {
    /// A Co-Simulation instance named `name`, with the XML's GUID and logging on.
    pub fn new(name: &str) -> Self {
        Self::with_guid(name, &model_description().guid).expect("fmi2Instantiate succeeds")
    }

    /// An instance with an arbitrary GUID; `Err` holds the recorder if instantiation failed.
    pub fn with_guid(name: &str, guid: &str) -> Result<Self, Box<Recorder>> {
        let rec = Box::new(Recorder::default());
        let (c, cb) = instantiate(
            fmu(),
            name,
            sys::fmi2Type_fmi2CoSimulation,
            guid,
            &rec,
            true,
        );
        if c.is_null() {
            Err(rec)
        } else {
            Ok(Self {
                c,
                rec,
                _callbacks: cb,
            })
        }
    }

    /// An instance taken to step mode at `t0` with the given Real start values.
    pub fn initialized(name: &str, t0: f64, reals: &[(&str, f64)]) -> Self {
        let inst = Self::new(name);
        for (n, v) in reals {
            assert_eq!(
                inst.set_real(n, *v),
                OK,
                "setting {n} = {v}: {:?}",
                inst.rec.all()
            );
        }
        // SAFETY: live instance.
        unsafe {
            assert_eq!((fmu().fmi2SetupExperiment)(inst.c, 0, 0.0, t0, 0, 0.0), OK);
            assert_eq!((fmu().fmi2EnterInitializationMode)(inst.c), OK);
            assert_eq!(
                (fmu().fmi2ExitInitializationMode)(inst.c),
                OK,
                "{:?}",
                inst.rec.all()
            );
        }
        inst
    }

    /// `fmi2SetReal` of one variable by name.
    pub fn set_real(&self, name: &str, value: f64) -> sys::fmi2Status {
        let r = vr(name);
        // SAFETY: live instance, one value.
        unsafe { (fmu().fmi2SetReal)(self.c, &r, 1, &value) }
    }

    /// `fmi2GetReal` of one variable by name (panics on a non-OK status).
    pub fn real(&self, name: &str) -> f64 {
        let r = vr(name);
        let mut v = f64::NAN;
        // SAFETY: live instance, one value.
        let s = unsafe { (fmu().fmi2GetReal)(self.c, &r, 1, &mut v) };
        assert_eq!(s, OK, "fmi2GetReal({name}): {:?}", self.rec.all());
        v
    }

    /// `fmi2GetReal` of several variables.
    pub fn reals(&self, names: &[&str]) -> Vec<f64> {
        names.iter().map(|n| self.real(n)).collect()
    }

    /// `fmi2DoStep`.
    pub fn step(&self, t: f64, h: f64) -> sys::fmi2Status {
        // SAFETY: live instance.
        unsafe { (fmu().fmi2DoStep)(self.c, t, h, 1) }
    }
}

impl Drop for Instance {
    fn drop(&mut self) {
        // SAFETY: the instance was returned by fmi2Instantiate and is freed once.
        unsafe { (fmu().fmi2FreeInstance)(self.c) };
        self.c = null_mut();
    }
}

/// A C string pointer array kept alive with its strings.
pub struct CStrings {
    _owned: Vec<CString>,
    /// Pointers to the strings.
    pub ptrs: Vec<*const c_char>,
}

impl CStrings {
    /// Owns `items` as C strings.
    pub fn new(items: &[&str]) -> Self {
        let owned: Vec<CString> = items.iter().map(|s| CString::new(*s).unwrap()).collect();
        let ptrs = owned.iter().map(|s| s.as_ptr()).collect();
        Self {
            _owned: owned,
            ptrs,
        }
    }
}
