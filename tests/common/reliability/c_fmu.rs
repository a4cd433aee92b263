//! The built valve shared library through its C API, as an importer uses it: loaded with
//! `dlopen`, all 44 functions resolved ([`fmi2_cs::testing::LoadedFmu`], found and loaded by
//! the shared `tests/common`), an instance wrapper that logs into a [`Recorder`] and can be
//! instantiated with any arguments, and variables looked up in the model description
//! (through `fmi2_build`, never a hand-made list). A test may choose another FMU of the
//! workspace for its thread ([`use_fmu`], [`rig_fmu`]): the functions and the wrapper then use
//! that FMU's library and description.

use std::ffi::{CStr, CString};
use std::ptr::{null, null_mut};

use fmi2_build::{Causality, ModelDescription, VarType, Variability, Variable};
use fmi2_cs::Status;
use fmi2_cs::sys;
use fmi2_cs::testing::{self, LoadedFmu, Rec, Recorder};

/// The library of this thread's FMU ([`use_fmu`]; the valve unless another was chosen),
/// loaded once per test process.
pub fn lib() -> &'static LoadedFmu {
    current_fmu().map_or_else(crate::common::fmu, |f| f.lib)
}

/// The `modelDescription.xml` of this thread's FMU ([`use_fmu`]; the valve unless another was
/// chosen), parsed and checked by `fmi2_build`.
pub fn md() -> &'static ModelDescription {
    current_fmu().map_or_else(crate::common::model_description, |f| f.md)
}

/// One FMU of the workspace: its loaded library and its model description.
pub struct Fmu {
    /// Its crate's package name (`pc-flow-control-valve`, `piston-pump`, ...).
    pub package: &'static str,
    /// The library.
    pub lib: &'static LoadedFmu,
    /// Its `modelDescription.xml`.
    pub md: &'static ModelDescription,
}

thread_local! {
    static CURRENT: std::cell::Cell<Option<&'static Fmu>> = const { std::cell::Cell::new(None) };
}

/// Makes `fmu` the FMU of [`lib`], [`md`], [`vr`] and [`CFmu`] on this thread (a test's own
/// thread: tests run in parallel, each on one FMU).
pub fn use_fmu(fmu: &'static Fmu) {
    CURRENT.with(|c| c.set(Some(fmu)));
}

/// The FMU chosen with [`use_fmu`] on this thread, if any.
pub fn current_fmu() -> Option<&'static Fmu> {
    CURRENT.with(std::cell::Cell::get)
}

/// The valve (the top-level crate) as an [`Fmu`].
pub fn valve_fmu() -> &'static Fmu {
    static VALVE: std::sync::OnceLock<Fmu> = std::sync::OnceLock::new();
    VALVE.get_or_init(|| Fmu {
        package: "pc-flow-control-valve",
        lib: crate::common::fmu(),
        md: crate::common::model_description(),
    })
}

/// The rig FMU of the crate `fmus/<package>` (`piston-pump`, `accumulator`, `needle-valve`),
/// loaded once per test process: its library from the profile directory of this test
/// binary, built there first by `cargo build --lib -p <package>` (same profile) so that it is
/// never older than its sources. A Windows build of the test (run under wine, where it cannot
/// start cargo) takes the library that `scripts/windows/test` builds before it.
pub fn rig_fmu(package: &'static str) -> &'static Fmu {
    static RIG: std::sync::Mutex<Vec<&'static Fmu>> = std::sync::Mutex::new(Vec::new());
    let mut loaded = RIG
        .lock()
        .unwrap_or_else(std::sync::PoisonError::into_inner);
    if let Some(f) = loaded.iter().find(|f| f.package == package) {
        return f;
    }
    let exe = std::env::current_exe().expect("test executable path");
    let deps = exe.parent().expect("deps directory");
    let profile = deps.parent().expect("profile directory");
    if !cfg!(windows) {
        let mut cmd = std::process::Command::new(env!("CARGO"));
        // With the features a test build gives the crate (its dev-dependency enables
        // `fmi2-cs/testing`), so that this build and `cargo test` do not rebuild the library
        // in turn.
        cmd.args([
            "build",
            "--lib",
            "-p",
            package,
            "--features",
            "fmi2-cs/testing",
        ]);
        if profile.file_name().is_some_and(|n| n == "release") {
            cmd.arg("--release");
        }
        assert!(
            cmd.status().expect("cargo runs").success(),
            "building {package} failed"
        );
    }
    let file = format!(
        "{}{}{}",
        std::env::consts::DLL_PREFIX,
        package.replace('-', "_"),
        std::env::consts::DLL_SUFFIX
    );
    let path = [profile.join(&file), deps.join(&file)]
        .into_iter()
        .find(|p| p.is_file())
        .unwrap_or_else(|| panic!("{file} not found in {}", profile.display()));
    let xml = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("fmus")
        .join(package)
        .join("modelDescription.xml");
    let fmu: &'static Fmu = Box::leak(Box::new(Fmu {
        package,
        lib: Box::leak(Box::new(
            LoadedFmu::load(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display())),
        )),
        md: Box::leak(Box::new(
            fmi2_build::load(&xml).unwrap_or_else(|e| panic!("{}: {e}", xml.display())),
        )),
    }));
    loaded.push(fmu);
    fmu
}

/// The variable `name` of the model description.
pub fn var(name: &str) -> &'static Variable {
    md().variable(name)
        .unwrap_or_else(|| panic!("no variable {name} in modelDescription.xml"))
}

/// Value reference of `name`.
pub fn vr(name: &str) -> u32 {
    var(name).vr
}

/// Variables of the description that satisfy `f`.
pub fn vars_where(f: impl Fn(&Variable) -> bool) -> Vec<&'static Variable> {
    md().variables.iter().filter(|v| f(v)).collect()
}

/// All Real outputs, in the order of the description.
pub fn real_outputs() -> Vec<&'static Variable> {
    vars_where(|v| v.causality == Causality::Output && v.ty == VarType::Real)
}

/// Value references of all Real outputs.
pub fn real_output_vrs() -> Vec<u32> {
    real_outputs().iter().map(|v| v.vr).collect()
}

/// A fixed Real parameter (the first of the description).
pub fn a_fixed_real_parameter() -> &'static Variable {
    vars_where(|v| {
        v.causality == Causality::Parameter
            && v.variability == Variability::Fixed
            && v.ty == VarType::Real
    })[0]
}

/// A value reference that no variable of any type has.
pub fn unused_vr() -> u32 {
    md().variables.iter().map(|v| v.vr).max().unwrap_or(0) + 1000
}

/// The GUID of the description.
pub fn guid() -> CString {
    CString::new(md().guid.clone()).expect("GUID without NUL")
}

/// A raw status as [`Status`] (panics on a value outside the FMI 2.0 enumeration).
pub fn st(raw: sys::fmi2Status) -> Status {
    Status::from_raw(raw).unwrap_or_else(|| panic!("status {raw} is not an fmi2Status"))
}

/// One instance of the loaded valve library with its recorder.
pub struct CFmu {
    /// The `fmi2Component`.
    pub c: sys::fmi2Component,
    /// The log of this instance (its `componentEnvironment`).
    pub rec: Box<Recorder>,
    _callbacks: Box<sys::fmi2CallbackFunctions>,
    /// The library that made the instance (frees it).
    owner: &'static LoadedFmu,
    /// The interface type it was instantiated as.
    pub fmu_type: sys::fmi2Type,
}

// SAFETY: an instance may be moved to another thread (the FMI standard only forbids
// concurrent calls on one instance; the layer keeps no thread-bound state), and the recorder
// synchronizes itself.
unsafe impl Send for CFmu {}

/// Arguments of `fmi2Instantiate` that the tests vary.
#[derive(Debug, Clone)]
pub struct InstantiateArgs {
    /// `instanceName` (`None`: NULL).
    pub name: Option<CString>,
    /// `fmuType`.
    pub fmu_type: sys::fmi2Type,
    /// `fmuGUID` (`None`: NULL).
    pub guid: Option<CString>,
    /// `fmuResourceLocation` (`None`: NULL).
    pub resources: Option<CString>,
    /// Pass NULL as `functions`.
    pub null_callbacks: bool,
    /// Pass NULL as `functions->logger`.
    pub null_logger: bool,
    /// `loggingOn`.
    pub logging_on: bool,
}

impl Default for InstantiateArgs {
    fn default() -> Self {
        InstantiateArgs {
            name: Some(c"valve".to_owned()),
            fmu_type: sys::fmi2Type_fmi2CoSimulation,
            guid: Some(guid()),
            resources: None,
            null_callbacks: false,
            null_logger: false,
            logging_on: false,
        }
    }
}

impl CFmu {
    /// A Co-Simulation instance with the right GUID; panics if that fails.
    pub fn new() -> CFmu {
        CFmu::instantiate(&InstantiateArgs::default())
            .unwrap_or_else(|log| panic!("fmi2Instantiate failed: {log:?}"))
    }

    /// `fmi2Instantiate` with `args`; on NULL, the messages logged.
    pub fn instantiate(args: &InstantiateArgs) -> Result<CFmu, Vec<Rec>> {
        let rec = Box::new(Recorder::default());
        let mut callbacks = testing::callbacks(Some(&rec));
        if args.null_logger {
            callbacks.logger = None;
        }
        let cstr = |s: &Option<CString>| s.as_ref().map_or(null(), |s| s.as_ptr());
        // SAFETY: valid strings or NULL, callbacks alive as long as the instance (kept in it).
        let c = unsafe {
            (lib().fmi2Instantiate)(
                cstr(&args.name),
                args.fmu_type,
                cstr(&args.guid),
                cstr(&args.resources),
                if args.null_callbacks {
                    null()
                } else {
                    &*callbacks
                },
                0,
                i32::from(args.logging_on),
            )
        };
        if c.is_null() {
            assert!(rec.violations().is_empty(), "{:?}", rec.violations());
            return Err(rec.take());
        }
        Ok(CFmu {
            c,
            rec,
            _callbacks: callbacks,
            owner: lib(),
            fmu_type: args.fmu_type,
        })
    }

    /// Messages logged so far (and forgets them).
    pub fn take_log(&self) -> Vec<Rec> {
        self.rec.take()
    }

    /// Asserts that no log call broke the rules (NULL category or name, a format other than
    /// "%s").
    pub fn assert_no_violations(&self) {
        let v = self.rec.violations();
        assert!(v.is_empty(), "logger rule violations: {v:?}");
    }

    /// Asserts that a message of `status` containing every needle was logged (and forgets the
    /// log).
    pub fn assert_logged(&self, status: Status, needles: &[&str]) {
        let log = self.take_log();
        assert!(
            log.iter()
                .any(|r| st(r.status) == status && needles.iter().all(|n| r.message.contains(n))),
            "no {status} message with {needles:?} in {log:?}"
        );
    }

    // ---------------------------------------------------------------------------------------
    // Thin wrappers (valid pointers; the catalog calls the raw functions for invalid ones)

    /// `fmi2SetupExperiment(no tolerance, start, no stop time)`.
    pub fn setup(&self, start: f64) -> Status {
        // SAFETY: live instance.
        st(unsafe { (lib().fmi2SetupExperiment)(self.c, 0, 0.0, start, 0, 0.0) })
    }

    /// `fmi2SetupExperiment` with a tolerance and a stop time where given.
    pub fn setup_experiment(
        &self,
        tolerance: Option<f64>,
        start: f64,
        stop: Option<f64>,
    ) -> Status {
        let flag = |x: Option<f64>| i32::from(x.is_some());
        // SAFETY: live instance.
        st(unsafe {
            (lib().fmi2SetupExperiment)(
                self.c,
                flag(tolerance),
                tolerance.unwrap_or(0.0),
                start,
                flag(stop),
                stop.unwrap_or(0.0),
            )
        })
    }

    /// `fmi2EnterInitializationMode`.
    pub fn enter(&self) -> Status {
        // SAFETY: live instance.
        st(unsafe { (lib().fmi2EnterInitializationMode)(self.c) })
    }

    /// `fmi2ExitInitializationMode`.
    pub fn exit(&self) -> Status {
        // SAFETY: live instance.
        st(unsafe { (lib().fmi2ExitInitializationMode)(self.c) })
    }

    /// `fmi2Terminate`.
    pub fn terminate(&self) -> Status {
        // SAFETY: live instance.
        st(unsafe { (lib().fmi2Terminate)(self.c) })
    }

    /// `fmi2Reset`.
    pub fn reset(&self) -> Status {
        // SAFETY: live instance.
        st(unsafe { (lib().fmi2Reset)(self.c) })
    }

    /// `fmi2DoStep(t, h, noSetFMUStatePriorToCurrentPoint = false)`.
    pub fn do_step(&self, t: f64, h: f64) -> Status {
        // SAFETY: live instance.
        st(unsafe { (lib().fmi2DoStep)(self.c, t, h, 0) })
    }

    /// `fmi2SetReal`.
    pub fn set_real(&self, vrs: &[u32], values: &[f64]) -> Status {
        assert_eq!(vrs.len(), values.len());
        // SAFETY: live instance, arrays of the given length.
        st(unsafe { (lib().fmi2SetReal)(self.c, vrs.as_ptr(), vrs.len(), values.as_ptr()) })
    }

    /// `fmi2GetReal`.
    pub fn get_real(&self, vrs: &[u32]) -> (Status, Vec<f64>) {
        let mut values = vec![0.0; vrs.len()];
        // SAFETY: live instance, arrays of the given length.
        let s =
            unsafe { (lib().fmi2GetReal)(self.c, vrs.as_ptr(), vrs.len(), values.as_mut_ptr()) };
        (st(s), values)
    }

    /// `fmi2SetInteger`.
    pub fn set_integer(&self, vrs: &[u32], values: &[i32]) -> Status {
        assert_eq!(vrs.len(), values.len());
        // SAFETY: live instance, arrays of the given length.
        st(unsafe { (lib().fmi2SetInteger)(self.c, vrs.as_ptr(), vrs.len(), values.as_ptr()) })
    }

    /// `fmi2GetInteger`.
    pub fn get_integer(&self, vrs: &[u32]) -> (Status, Vec<i32>) {
        let mut values = vec![0; vrs.len()];
        // SAFETY: live instance, arrays of the given length.
        let s =
            unsafe { (lib().fmi2GetInteger)(self.c, vrs.as_ptr(), vrs.len(), values.as_mut_ptr()) };
        (st(s), values)
    }

    /// `fmi2GetBoolean`.
    pub fn get_boolean(&self, vrs: &[u32]) -> (Status, Vec<i32>) {
        let mut values = vec![0; vrs.len()];
        // SAFETY: live instance, arrays of the given length.
        let s =
            unsafe { (lib().fmi2GetBoolean)(self.c, vrs.as_ptr(), vrs.len(), values.as_mut_ptr()) };
        (st(s), values)
    }

    /// `fmi2GetRealOutputDerivatives` of order `order` of `vrs`.
    pub fn output_derivatives(&self, vrs: &[u32], order: i32) -> (Status, Vec<f64>) {
        let orders = vec![order; vrs.len()];
        let mut values = vec![f64::NAN; vrs.len()];
        // SAFETY: live instance, arrays of the given length.
        let s = unsafe {
            (lib().fmi2GetRealOutputDerivatives)(
                self.c,
                vrs.as_ptr(),
                vrs.len(),
                orders.as_ptr(),
                values.as_mut_ptr(),
            )
        };
        (st(s), values)
    }

    /// `fmi2SetRealInputDerivatives` of one input.
    pub fn set_input_derivative(&self, vr: u32, order: i32, value: f64) -> Status {
        // SAFETY: live instance, one-element arrays.
        st(unsafe { (lib().fmi2SetRealInputDerivatives)(self.c, &vr, 1, &order, &value) })
    }

    /// `fmi2GetFMUstate` into a new state.
    pub fn get_state(&self) -> (Status, sys::fmi2FMUstate) {
        let mut s: sys::fmi2FMUstate = null_mut();
        // SAFETY: live instance, a valid slot.
        let r = unsafe { (lib().fmi2GetFMUstate)(self.c, &mut s) };
        (st(r), s)
    }

    /// `fmi2SetFMUstate`.
    pub fn set_state(&self, s: sys::fmi2FMUstate) -> Status {
        // SAFETY: live instance; the layer checks `s` against its registry.
        st(unsafe { (lib().fmi2SetFMUstate)(self.c, s) })
    }

    /// `fmi2FreeFMUstate`.
    pub fn free_state(&self, s: &mut sys::fmi2FMUstate) -> Status {
        // SAFETY: live instance, a valid slot.
        st(unsafe { (lib().fmi2FreeFMUstate)(self.c, s) })
    }

    /// `fmi2SerializedFMUstateSize` and `fmi2SerializeFMUstate`.
    pub fn serialize(&self, s: sys::fmi2FMUstate) -> (Status, Vec<u8>) {
        let mut size = 0usize;
        // SAFETY: live instance, a valid size slot.
        let r = st(unsafe { (lib().fmi2SerializedFMUstateSize)(self.c, s, &mut size) });
        if r != Status::Ok {
            return (r, Vec::new());
        }
        let mut bytes = vec![0u8; size];
        // SAFETY: a buffer of `size` bytes.
        let r =
            unsafe { (lib().fmi2SerializeFMUstate)(self.c, s, bytes.as_mut_ptr().cast(), size) };
        (st(r), bytes)
    }

    /// `fmi2DeSerializeFMUstate` into `*slot` (NULL: a new state).
    pub fn deserialize_into(&self, bytes: &[u8], slot: &mut sys::fmi2FMUstate) -> Status {
        // SAFETY: live instance, `bytes.len()` readable bytes, a valid slot.
        st(unsafe {
            (lib().fmi2DeSerializeFMUstate)(self.c, bytes.as_ptr().cast(), bytes.len(), slot)
        })
    }

    /// `fmi2DeSerializeFMUstate` into a new state.
    pub fn deserialize(&self, bytes: &[u8]) -> (Status, sys::fmi2FMUstate) {
        let mut s: sys::fmi2FMUstate = null_mut();
        let r = self.deserialize_into(bytes, &mut s);
        (r, s)
    }

    /// All Real outputs; panics unless `fmi2GetReal` returns OK.
    pub fn outputs(&self) -> Vec<f64> {
        let (s, v) = self.get_real(&real_output_vrs());
        assert_eq!(
            s,
            Status::Ok,
            "fmi2GetReal of the outputs: {:?}",
            self.take_log()
        );
        v
    }

    /// From instantiated to stepComplete at `t = 0` with inlet pressure `p_u` (Pa).
    pub fn init(&self, p_u: f64) {
        let s = [
            self.setup(0.0),
            self.set_real(&[vr("p_u")], &[p_u]),
            self.enter(),
            self.exit(),
        ];
        assert!(
            s.iter().all(|s| *s == Status::Ok),
            "initialization: {s:?} {:?}",
            self.take_log()
        );
    }
}

/// The Model Exchange functions of a [`CFmu`] (valid pointers; the catalog calls the raw
/// functions for invalid ones).
impl CFmu {
    /// `fmi2EnterEventMode`.
    pub fn enter_event(&self) -> Status {
        // SAFETY: live instance.
        st(unsafe { (lib().fmi2EnterEventMode)(self.c) })
    }

    /// `fmi2NewDiscreteStates`, with the event info it wrote.
    pub fn new_discrete_states(&self) -> (Status, sys::fmi2EventInfo) {
        let mut info = sys::fmi2EventInfo::default();
        // SAFETY: live instance, a writable event info.
        let s = st(unsafe { (lib().fmi2NewDiscreteStates)(self.c, &mut info) });
        (s, info)
    }

    /// Event iteration until no new discrete states are needed (at most 20 rounds); the
    /// first status other than OK, if any.
    pub fn iterate(&self) -> Status {
        for _ in 0..20 {
            let (s, info) = self.new_discrete_states();
            if s != Status::Ok || info.newDiscreteStatesNeeded == 0 {
                return s;
            }
        }
        panic!("event iteration does not converge: {:?}", self.take_log());
    }

    /// `fmi2EnterContinuousTimeMode`.
    pub fn enter_ct(&self) -> Status {
        // SAFETY: live instance.
        st(unsafe { (lib().fmi2EnterContinuousTimeMode)(self.c) })
    }

    /// `fmi2CompletedIntegratorStep(noSetFMUStatePriorToCurrentPoint = false)`: the status and
    /// whether the FMU asks for an event.
    pub fn completed(&self) -> (Status, bool) {
        let (mut enter, mut terminate) = (0, 0);
        // SAFETY: live instance, two writable flags.
        let s = st(unsafe {
            (lib().fmi2CompletedIntegratorStep)(self.c, 0, &mut enter, &mut terminate)
        });
        (s, enter != 0)
    }

    /// `fmi2SetTime`.
    pub fn set_time(&self, t: f64) -> Status {
        // SAFETY: live instance.
        st(unsafe { (lib().fmi2SetTime)(self.c, t) })
    }

    /// `fmi2SetContinuousStates`.
    pub fn set_x(&self, x: &[f64]) -> Status {
        // SAFETY: live instance, `x.len()` readable values.
        st(unsafe { (lib().fmi2SetContinuousStates)(self.c, x.as_ptr(), x.len()) })
    }

    /// `n` values of a Model Exchange array getter.
    fn me_array(
        &self,
        n: usize,
        get: <sys::fmi2GetDerivativesTYPE as testing::FnOf>::F,
    ) -> (Status, Vec<f64>) {
        let mut v = vec![f64::NAN; n];
        // SAFETY: live instance, `n` writable values.
        let s = st(unsafe { get(self.c, v.as_mut_ptr(), n) });
        (s, v)
    }

    /// `fmi2GetContinuousStates` of the description's `nx` states.
    pub fn get_x(&self) -> (Status, Vec<f64>) {
        self.me_array(md().states().len(), lib().fmi2GetContinuousStates)
    }

    /// `fmi2GetDerivatives` of the description's `nx` states.
    pub fn get_dx(&self) -> (Status, Vec<f64>) {
        self.me_array(md().states().len(), lib().fmi2GetDerivatives)
    }

    /// `fmi2GetEventIndicators` of the description's `ni` indicators.
    pub fn get_z(&self) -> (Status, Vec<f64>) {
        self.me_array(
            md().number_of_event_indicators,
            lib().fmi2GetEventIndicators,
        )
    }

    /// `fmi2GetNominalsOfContinuousStates` of the description's `nx` states.
    pub fn nominals(&self) -> (Status, Vec<f64>) {
        self.me_array(md().states().len(), lib().fmi2GetNominalsOfContinuousStates)
    }
}

impl Default for CFmu {
    fn default() -> Self {
        CFmu::new()
    }
}

impl Drop for CFmu {
    fn drop(&mut self) {
        if !self.c.is_null() {
            // SAFETY: the live instance, freed exactly once (the recorder outlives it: fields
            // drop after this).
            unsafe { (self.owner.fmi2FreeInstance)(self.c) };
        }
    }
}

/// Bits of a vector of reals, for bit-exact comparisons.
pub fn bits(values: &[f64]) -> Vec<u64> {
    values.iter().map(|x| x.to_bits()).collect()
}

/// The text of a C string returned by the library.
///
/// # Safety
///
/// `p` must be NULL or a NUL-terminated string that stays valid.
pub unsafe fn text(p: *const std::ffi::c_char) -> Option<String> {
    // SAFETY: by the contract.
    (!p.is_null()).then(|| unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned())
}
