//! The built valve shared library through its C API, as an importer uses it: loaded with
//! `dlopen`, all 44 functions resolved ([`fmi2_cs::testing::LoadedFmu`], found and loaded by
//! the shared `tests/common`), an instance wrapper that logs into a [`Recorder`] and can be
//! instantiated with any arguments, and variables looked up in the model description
//! (through `fmi2_build`, never a hand-made list). [`CFmu::of`] makes an instance of any
//! other loaded FMU library, of either interface type, with the Model Exchange calls too.

use std::ffi::{CStr, CString};
use std::ptr::{null, null_mut};

use fmi2_build::{Causality, ModelDescription, VarType, Variability, Variable};
use fmi2_cs::Status;
use fmi2_cs::sys;
use fmi2_cs::testing::{self, LoadedFmu, Rec, Recorder};

/// The valve library, loaded once per test process (by the shared `tests/common`).
pub fn lib() -> &'static LoadedFmu {
    crate::common::fmu()
}

/// `modelDescription.xml`, parsed and checked by `fmi2_build` (by the shared `tests/common`).
pub fn md() -> &'static ModelDescription {
    crate::common::model_description()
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
    /// The library the instance is of (the valve's unless made by [`CFmu::of`]).
    pub lib: &'static LoadedFmu,
    /// That library's model description.
    pub md: &'static ModelDescription,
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
        CFmu::instantiate_in(lib(), md(), args)
    }

    /// An instance of type `fmu_type` of the library `lib` described by `md`, with its GUID;
    /// panics if that fails.
    pub fn of(
        lib: &'static LoadedFmu,
        md: &'static ModelDescription,
        fmu_type: sys::fmi2Type,
    ) -> CFmu {
        let args = InstantiateArgs {
            name: Some(CString::new(md.model_name.clone()).expect("name without NUL")),
            fmu_type,
            guid: Some(CString::new(md.guid.clone()).expect("GUID without NUL")),
            ..InstantiateArgs::default()
        };
        CFmu::instantiate_in(lib, md, &args)
            .unwrap_or_else(|log| panic!("fmi2Instantiate failed: {log:?}"))
    }

    /// `fmi2Instantiate` with `args` in the library `lib` described by `md`.
    pub fn instantiate_in(
        lib: &'static LoadedFmu,
        md: &'static ModelDescription,
        args: &InstantiateArgs,
    ) -> Result<CFmu, Vec<Rec>> {
        let rec = Box::new(Recorder::default());
        let mut callbacks = testing::callbacks(Some(&rec));
        if args.null_logger {
            callbacks.logger = None;
        }
        let cstr = |s: &Option<CString>| s.as_ref().map_or(null(), |s| s.as_ptr());
        // SAFETY: valid strings or NULL, callbacks alive as long as the instance (kept in it).
        let c = unsafe {
            (lib.fmi2Instantiate)(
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
            lib,
            md,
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
        self.setup_experiment(None, start, None)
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
            (self.lib.fmi2SetupExperiment)(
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
        st(unsafe { (self.lib.fmi2EnterInitializationMode)(self.c) })
    }

    /// `fmi2ExitInitializationMode`.
    pub fn exit(&self) -> Status {
        // SAFETY: live instance.
        st(unsafe { (self.lib.fmi2ExitInitializationMode)(self.c) })
    }

    /// `fmi2Terminate`.
    pub fn terminate(&self) -> Status {
        // SAFETY: live instance.
        st(unsafe { (self.lib.fmi2Terminate)(self.c) })
    }

    /// `fmi2Reset`.
    pub fn reset(&self) -> Status {
        // SAFETY: live instance.
        st(unsafe { (self.lib.fmi2Reset)(self.c) })
    }

    /// `fmi2DoStep(t, h, noSetFMUStatePriorToCurrentPoint = false)`.
    pub fn do_step(&self, t: f64, h: f64) -> Status {
        // SAFETY: live instance.
        st(unsafe { (self.lib.fmi2DoStep)(self.c, t, h, 0) })
    }

    /// `fmi2SetReal`.
    pub fn set_real(&self, vrs: &[u32], values: &[f64]) -> Status {
        assert_eq!(vrs.len(), values.len());
        // SAFETY: live instance, arrays of the given length.
        st(unsafe { (self.lib.fmi2SetReal)(self.c, vrs.as_ptr(), vrs.len(), values.as_ptr()) })
    }

    /// `fmi2GetReal`.
    pub fn get_real(&self, vrs: &[u32]) -> (Status, Vec<f64>) {
        let mut values = vec![0.0; vrs.len()];
        // SAFETY: live instance, arrays of the given length.
        let s =
            unsafe { (self.lib.fmi2GetReal)(self.c, vrs.as_ptr(), vrs.len(), values.as_mut_ptr()) };
        (st(s), values)
    }

    /// `fmi2SetInteger`.
    pub fn set_integer(&self, vrs: &[u32], values: &[i32]) -> Status {
        assert_eq!(vrs.len(), values.len());
        // SAFETY: live instance, arrays of the given length.
        st(unsafe { (self.lib.fmi2SetInteger)(self.c, vrs.as_ptr(), vrs.len(), values.as_ptr()) })
    }

    /// `fmi2GetInteger`.
    pub fn get_integer(&self, vrs: &[u32]) -> (Status, Vec<i32>) {
        let mut values = vec![0; vrs.len()];
        // SAFETY: live instance, arrays of the given length.
        let s = unsafe {
            (self.lib.fmi2GetInteger)(self.c, vrs.as_ptr(), vrs.len(), values.as_mut_ptr())
        };
        (st(s), values)
    }

    /// `fmi2GetBoolean`.
    pub fn get_boolean(&self, vrs: &[u32]) -> (Status, Vec<i32>) {
        let mut values = vec![0; vrs.len()];
        // SAFETY: live instance, arrays of the given length.
        let s = unsafe {
            (self.lib.fmi2GetBoolean)(self.c, vrs.as_ptr(), vrs.len(), values.as_mut_ptr())
        };
        (st(s), values)
    }

    /// `fmi2SetRealInputDerivatives` of one input.
    pub fn set_input_derivative(&self, vr: u32, order: i32, value: f64) -> Status {
        // SAFETY: live instance, one-element arrays.
        st(unsafe { (self.lib.fmi2SetRealInputDerivatives)(self.c, &vr, 1, &order, &value) })
    }

    /// `fmi2GetRealOutputDerivatives` of order `order` of `vrs`.
    pub fn output_derivatives(&self, vrs: &[u32], order: i32) -> (Status, Vec<f64>) {
        let orders = vec![order; vrs.len()];
        let mut values = vec![f64::NAN; vrs.len()];
        // SAFETY: live instance, arrays of the given length.
        let s = unsafe {
            (self.lib.fmi2GetRealOutputDerivatives)(
                self.c,
                vrs.as_ptr(),
                vrs.len(),
                orders.as_ptr(),
                values.as_mut_ptr(),
            )
        };
        (st(s), values)
    }

    /// `fmi2GetFMUstate` into a new state.
    pub fn get_state(&self) -> (Status, sys::fmi2FMUstate) {
        let mut s: sys::fmi2FMUstate = null_mut();
        // SAFETY: live instance, a valid slot.
        let r = unsafe { (self.lib.fmi2GetFMUstate)(self.c, &mut s) };
        (st(r), s)
    }

    /// `fmi2SetFMUstate`.
    pub fn set_state(&self, s: sys::fmi2FMUstate) -> Status {
        // SAFETY: live instance; the layer checks `s` against its registry.
        st(unsafe { (self.lib.fmi2SetFMUstate)(self.c, s) })
    }

    /// `fmi2FreeFMUstate`.
    pub fn free_state(&self, s: &mut sys::fmi2FMUstate) -> Status {
        // SAFETY: live instance, a valid slot.
        st(unsafe { (self.lib.fmi2FreeFMUstate)(self.c, s) })
    }

    /// `fmi2SerializedFMUstateSize` and `fmi2SerializeFMUstate`.
    pub fn serialize(&self, s: sys::fmi2FMUstate) -> (Status, Vec<u8>) {
        let mut size = 0usize;
        // SAFETY: live instance, a valid size slot.
        let r = st(unsafe { (self.lib.fmi2SerializedFMUstateSize)(self.c, s, &mut size) });
        if r != Status::Ok {
            return (r, Vec::new());
        }
        let mut bytes = vec![0u8; size];
        // SAFETY: a buffer of `size` bytes.
        let r =
            unsafe { (self.lib.fmi2SerializeFMUstate)(self.c, s, bytes.as_mut_ptr().cast(), size) };
        (st(r), bytes)
    }

    /// `fmi2DeSerializeFMUstate` into `*slot` (NULL: a new state).
    pub fn deserialize_into(&self, bytes: &[u8], slot: &mut sys::fmi2FMUstate) -> Status {
        // SAFETY: live instance, `bytes.len()` readable bytes, a valid slot.
        st(unsafe {
            (self.lib.fmi2DeSerializeFMUstate)(self.c, bytes.as_ptr().cast(), bytes.len(), slot)
        })
    }

    /// `fmi2DeSerializeFMUstate` into a new state.
    pub fn deserialize(&self, bytes: &[u8]) -> (Status, sys::fmi2FMUstate) {
        let mut s: sys::fmi2FMUstate = null_mut();
        let r = self.deserialize_into(bytes, &mut s);
        (r, s)
    }

    /// Value references of the Real outputs of the instance's description.
    pub fn output_vrs(&self) -> Vec<u32> {
        let outputs = self.md.variables.iter();
        outputs
            .filter(|v| v.causality == Causality::Output && v.ty == VarType::Real)
            .map(|v| v.vr)
            .collect()
    }

    /// All Real outputs; panics unless `fmi2GetReal` returns OK.
    pub fn outputs(&self) -> Vec<f64> {
        let (s, v) = self.get_real(&self.output_vrs());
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

/// A Model Exchange array getter of the C API (`fmi2GetContinuousStates` and its kind).
type ArrayGetter = <sys::fmi2GetDerivativesTYPE as testing::FnOf>::F;

/// Model Exchange (thin wrappers, valid pointers; the lengths from the model description).
impl CFmu {
    /// `fmi2SetTime`.
    pub fn set_time(&self, t: f64) -> Status {
        // SAFETY: live instance.
        st(unsafe { (self.lib.fmi2SetTime)(self.c, t) })
    }

    /// `fmi2SetContinuousStates`.
    pub fn set_continuous_states(&self, x: &[f64]) -> Status {
        // SAFETY: live instance, `x.len()` readable values.
        st(unsafe { (self.lib.fmi2SetContinuousStates)(self.c, x.as_ptr(), x.len()) })
    }

    fn array(&self, get: ArrayGetter, n: usize) -> (Status, Vec<f64>) {
        let mut v = vec![f64::NAN; n];
        // SAFETY: live instance, `n` writable values.
        let s = unsafe { get(self.c, v.as_mut_ptr(), n) };
        (st(s), v)
    }

    /// `fmi2GetContinuousStates` of all the description's states.
    pub fn continuous_states(&self) -> (Status, Vec<f64>) {
        self.array(self.lib.fmi2GetContinuousStates, self.md.states().len())
    }

    /// `fmi2GetDerivatives` of all the description's states.
    pub fn derivatives(&self) -> (Status, Vec<f64>) {
        self.array(self.lib.fmi2GetDerivatives, self.md.states().len())
    }

    /// `fmi2GetEventIndicators`, `numberOfEventIndicators` of them.
    pub fn event_indicators(&self) -> (Status, Vec<f64>) {
        let n = self.md.number_of_event_indicators;
        self.array(self.lib.fmi2GetEventIndicators, n)
    }

    /// `fmi2GetNominalsOfContinuousStates` of all the description's states.
    pub fn nominals(&self) -> (Status, Vec<f64>) {
        let n = self.md.states().len();
        self.array(self.lib.fmi2GetNominalsOfContinuousStates, n)
    }

    /// `fmi2CompletedIntegratorStep(noSetFMUStatePriorToCurrentPoint = false)`: the status,
    /// `enterEventMode` and `terminateSimulation`.
    pub fn completed_integrator_step(&self) -> (Status, bool, bool) {
        let (mut enter, mut stop) = (0, 0);
        // SAFETY: live instance, two writable flags.
        let s = unsafe { (self.lib.fmi2CompletedIntegratorStep)(self.c, 0, &mut enter, &mut stop) };
        (st(s), enter != 0, stop != 0)
    }

    /// `fmi2EnterEventMode`.
    pub fn enter_event_mode(&self) -> Status {
        // SAFETY: live instance.
        st(unsafe { (self.lib.fmi2EnterEventMode)(self.c) })
    }

    /// `fmi2EnterContinuousTimeMode`.
    pub fn enter_continuous_time_mode(&self) -> Status {
        // SAFETY: live instance.
        st(unsafe { (self.lib.fmi2EnterContinuousTimeMode)(self.c) })
    }

    /// `fmi2NewDiscreteStates`.
    pub fn new_discrete_states(&self) -> (Status, sys::fmi2EventInfo) {
        // SAFETY: five integers and a double: all zero is a valid value.
        let mut e: sys::fmi2EventInfo = unsafe { std::mem::zeroed() };
        // SAFETY: live instance, a writable event info.
        let s = unsafe { (self.lib.fmi2NewDiscreteStates)(self.c, &mut e) };
        (st(s), e)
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
            unsafe { (self.lib.fmi2FreeInstance)(self.c) };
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
