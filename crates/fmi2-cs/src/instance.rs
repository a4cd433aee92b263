//! One FMU instance: the model, the state machine, the clock, the logger; the safe core that
//! the C boundary ([`crate::boundary`]) calls, usable from Rust directly (tests, fuzzing).
//!
//! Every public operation is named after the FMI function it implements and
//!
//! 1. checks that the function may be called in the current [`MachineState`] (else
//!    `fmi2Error`, logged with the function and the state),
//! 2. checks its arguments (value references, access rules, values) before changing anything,
//! 3. calls the model, and
//! 4. moves the state machine: any `fmi2Error` puts the instance into `error` (from which
//!    only reading, restoring an FMU state, `fmi2Reset` and freeing remain), any `fmi2Fatal`
//!    into `fatal` (only freeing remains), as the FMI 2.0 standard prescribes.
//!
//! # Time
//!
//! `fmi2DoStep(t, h)` requires `|t - time| <= 1e-9 * max(1, |time|)` where `time` is the end of
//! the previous step (or the start time). A long run of `t += h` in the importer and in the
//! FMU drifts apart by rounding (about `1e-16 * |t|` per step); the tolerance covers `1e7`
//! steps of worst-case drift and is still far below any sensible step size. The model is then
//! called with the importer's `t`, and the new time is `t + h` as the importer computes it, so
//! the two clocks cannot drift further apart. The same tolerance applies to the stop time.
//!
//! In Model Exchange the importer sets the time (`fmi2SetTime`): it must be finite and not
//! before the last completed integrator step or event (the time of the last
//! `fmi2ExitInitializationMode`, `fmi2EnterEventMode`, `fmi2EnterContinuousTimeMode` or
//! `fmi2CompletedIntegratorStep`) by more than the same tolerance. Between those points the
//! importer may go back and forth (a rejected integrator step is retried with a smaller one).
//!
//! # Model Exchange
//!
//! An instance is of the type the importer instantiated ([`FmuType`], see
//! [`crate::machine`]). The Model Exchange operations check that `nx` / `ni` equal
//! [`Fmi2Model::N_STATES`] / [`Fmi2Model::N_EVENT_INDICATORS`] and that state values are
//! finite before calling the model, and check what the model returns: derivatives and event
//! indicators finite, nominals finite and positive, a next event time finite and not in the
//! past. A model's `fmi2Discard` is passed on from `fmi2SetContinuousStates`,
//! `fmi2GetDerivatives`, `fmi2GetEventIndicators` and `fmi2GetContinuousStates` (the functions
//! for which the standard allows it); from the others it becomes `fmi2Error`.

use std::ffi::CString;

use crate::boundary::StateRegistry;
use crate::checks::{self, VarIndex};
use crate::directional;
use crate::logging::{CAT_ALL, Ctx, LogRecord, Logger, c_string_lossy};
use crate::machine::{self as m, FnRule, MachineState};
use crate::model::{ErrorStatus, EventInfo, Fmi2Model, FmuType, ModelError};
use crate::state_bytes;
use crate::status::Status;
use crate::sys;
use crate::variables::{Causality, VarInfo, VarType, Variability};

/// Relative tolerance for matching `currentCommunicationPoint` with the instance time (see
/// the module documentation).
pub const TIME_TOLERANCE: f64 = 1e-9;

/// The absolute tolerance at time `t`: `TIME_TOLERANCE * max(1, |t|)`.
pub fn time_tolerance(t: f64) -> f64 {
    TIME_TOLERANCE * t.abs().max(1.0)
}

/// Time-related part of an instance, saved in FMU states.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Clock {
    /// Current communication point.
    pub(crate) time: f64,
    /// End of the last successful step (`fmi2LastSuccessfulTime`); in Model Exchange the time
    /// of the last completed integrator step or event, before which `fmi2SetTime` may not go.
    pub(crate) last_successful_time: f64,
    /// Start time of `fmi2SetupExperiment`.
    pub(crate) start_time: f64,
    /// Stop time of `fmi2SetupExperiment`, if defined.
    pub(crate) stop_time: Option<f64>,
    /// Tolerance of `fmi2SetupExperiment`, if defined.
    pub(crate) tolerance: Option<f64>,
    /// Whether `fmi2SetupExperiment` was called.
    pub(crate) experiment_set: bool,
    /// Status of the last `fmi2DoStep` (`fmi2DoStepStatus`).
    pub(crate) last_step: Status,
}

impl Default for Clock {
    fn default() -> Self {
        Clock {
            time: 0.0,
            last_successful_time: 0.0,
            start_time: 0.0,
            stop_time: None,
            tolerance: None,
            experiment_set: false,
            last_step: Status::Ok,
        }
    }
}

/// A saved FMU state (`fmi2FMUstate`): a clone of the model, the clock and the state machine
/// state. Restoring it reproduces the following steps bit for bit.
#[derive(Clone)]
pub struct FmuState<M> {
    pub(crate) model: M,
    pub(crate) clock: Clock,
    pub(crate) machine: MachineState,
}

impl<M> FmuState<M> {
    /// The saved model.
    pub fn model(&self) -> &M {
        &self.model
    }

    /// The saved time (current communication point).
    pub fn time(&self) -> f64 {
        self.clock.time
    }

    /// The saved state machine state.
    pub fn machine_state(&self) -> MachineState {
        self.machine
    }
}

/// FNV-1a (64 bit) at compile time, for the instance tag.
const fn fnv1a(bytes: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    let mut i = 0;
    while i < bytes.len() {
        h ^= bytes[i] as u64;
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
        i += 1;
    }
    h
}

/// Tag in the first word of every live instance of model `M`.
struct Tag<M>(std::marker::PhantomData<M>);

impl<M: Fmi2Model> Tag<M> {
    const LIVE: u64 = fnv1a(M::GUID.as_bytes()) ^ 0x4649_3243_5349_4e53;
}

/// One FMU instance of model `M` (`fmi2Component` points to one of these).
#[repr(C)]
pub struct Instance<M: Fmi2Model> {
    /// [`Tag::LIVE`] while alive, 0 once freed: lets the boundary refuse pointers that are
    /// obviously not an instance of this FMU.
    tag: u64,
    model: M,
    logger: Logger,
    index: VarIndex,
    resource_location: Option<String>,
    visible: bool,
    fmu_type: FmuType,
    machine: MachineState,
    clock: Clock,
    /// Strings of the last `fmi2GetString`, valid until the next one (the standard requires
    /// only until the next call of any function).
    strings: Vec<CString>,
    /// FMU states handed out through the C API.
    pub(crate) states: StateRegistry<M>,
}

/// Shorthand: the result of an operation's body; `Err` carries `Error`, `Fatal` (which move
/// the state machine) or `Discard` (which does not).
type Op<T> = Result<T, Status>;

impl<M: Fmi2Model> Instance<M> {
    /// `fmi2Instantiate` after the C arguments were checked: checks the GUID and the variable
    /// table and instantiates the model. On failure the reason is logged through `logger`,
    /// which is handed back (boxed: it is large).
    pub(crate) fn create(
        mut logger: Logger,
        fmu_type: FmuType,
        guid: &str,
        resource_location: Option<&str>,
        visible: bool,
    ) -> Result<Self, Box<Logger>> {
        let name = m::INSTANTIATE.name;
        let supported = match fmu_type {
            FmuType::ModelExchange => M::MODEL_EXCHANGE,
            FmuType::CoSimulation => M::CO_SIMULATION,
        };
        if !supported {
            let code = match fmu_type {
                FmuType::ModelExchange => sys::fmi2Type_fmi2ModelExchange,
                FmuType::CoSimulation => sys::fmi2Type_fmi2CoSimulation,
            };
            let implemented = match (M::MODEL_EXCHANGE, M::CO_SIMULATION) {
                (true, _) => "fmi2ModelExchange only",
                (false, true) => "fmi2CoSimulation only",
                (false, false) => "neither interface",
            };
            logger.log_status(
                Status::Error,
                &format!(
                    "{name}: fmuType = {code} ({}) is not supported: {} implements {implemented}",
                    fmu_type.c_name(),
                    M::MODEL_IDENTIFIER
                ),
            );
            return Err(Box::new(logger));
        }
        if guid != M::GUID {
            logger.log_status(
                Status::Error,
                &format!(
                    "{name}: fmuGUID \"{guid}\" does not match the GUID \"{}\" of {}",
                    M::GUID,
                    M::MODEL_IDENTIFIER
                ),
            );
            return Err(Box::new(logger));
        }
        if let Err(e) = checks::validate_table(M::VARIABLES) {
            logger.log_status(
                Status::Error,
                &format!(
                    "{name}: the variable table of {} is invalid: {e}",
                    M::MODEL_IDENTIFIER
                ),
            );
            return Err(Box::new(logger));
        }
        let mut model = match M::instantiate(resource_location) {
            Ok(model) => model,
            Err(e) => {
                logger.log_status(Status::Error, &format!("{name}: {e}"));
                return Err(Box::new(logger));
            }
        };
        model.fmu_type(fmu_type);
        let mut instance = Instance {
            tag: Tag::<M>::LIVE,
            model,
            logger,
            index: VarIndex::new(M::VARIABLES),
            resource_location: resource_location.map(str::to_owned),
            visible,
            fmu_type,
            machine: MachineState::Instantiated,
            clock: Clock::default(),
            strings: Vec::new(),
            states: StateRegistry::new(),
        };
        instance.trace(|| {
            format!(
                "{name}: {} instance of {} created (GUID {}, resources {:?}, visible {visible})",
                fmu_type.name(),
                M::MODEL_IDENTIFIER,
                M::GUID,
                resource_location
            )
        });
        Ok(instance)
    }

    /// An instance whose log is kept in memory (see [`Instance::take_log`]); the Rust
    /// counterpart of `fmi2Instantiate` for Co-Simulation. On failure, returns the log.
    pub fn new_with_memory_log(
        instance_name: &str,
        guid: &str,
        resource_location: Option<&str>,
        logging_on: bool,
    ) -> Result<Self, Vec<LogRecord>> {
        Self::with_memory_log(
            FmuType::CoSimulation,
            instance_name,
            guid,
            resource_location,
            logging_on,
        )
    }

    /// As [`Instance::new_with_memory_log`] for either interface type: the Rust counterpart of
    /// `fmi2Instantiate` with `fmuType`. On failure (also a type the model does not
    /// implement), returns the log.
    pub fn with_memory_log(
        fmu_type: FmuType,
        instance_name: &str,
        guid: &str,
        resource_location: Option<&str>,
        logging_on: bool,
    ) -> Result<Self, Vec<LogRecord>> {
        let logger = Logger::memory(instance_name, M::LOG_CATEGORIES, logging_on);
        Self::create(logger, fmu_type, guid, resource_location, false)
            .map_err(|mut l| l.take_records())
    }

    /// Whether `tag` is the tag of a live instance of `M` (for the boundary).
    pub(crate) fn is_live_tag(tag: u64) -> bool {
        tag == Tag::<M>::LIVE
    }

    /// Marks the instance as freed (for the boundary, just before it is dropped).
    pub(crate) fn mark_freed(&mut self) {
        self.trace(|| format!("{}: freeing the instance", m::FREE_INSTANCE.name));
        self.tag = 0;
    }

    /// Takes the messages of an instance made by [`Instance::new_with_memory_log`] (empty for
    /// an instance that logs through the importer's callback).
    pub fn take_log(&mut self) -> Vec<LogRecord> {
        self.logger.take_records()
    }

    /// Current state machine state.
    pub fn machine_state(&self) -> MachineState {
        self.machine
    }

    /// The interface type the instance was instantiated as.
    pub fn fmu_type(&self) -> FmuType {
        self.fmu_type
    }

    /// Current time in s: the communication point (Co-Simulation) or the last `fmi2SetTime`
    /// (Model Exchange).
    pub fn time(&self) -> f64 {
        self.clock.time
    }

    /// The model (e.g. for tests).
    pub fn model(&self) -> &M {
        &self.model
    }

    /// Whether the importer asked for a visible instance (`visible` of `fmi2Instantiate`).
    pub fn visible(&self) -> bool {
        self.visible
    }

    /// Number of FMU states handed out through the C API and not yet freed.
    pub fn live_fmu_states(&self) -> usize {
        self.states.len()
    }

    /// Strings of the last successful [`Instance::get_string`].
    pub fn last_strings(&self) -> &[CString] {
        &self.strings
    }

    // ---------------------------------------------------------------------------------------
    // Plumbing

    /// Sends a debug trace line (category `logAll`) if that is enabled; `message` is only
    /// formatted then.
    fn trace(&mut self, message: impl FnOnce() -> String) {
        if self.logger.is_enabled(Status::Ok, CAT_ALL) {
            let text = message();
            self.logger.log(Status::Ok, CAT_ALL, &text);
        }
    }

    /// Logs `func: message` as an error and returns `Err(Status::Error)`.
    pub(crate) fn fail<T>(&mut self, func: &str, message: impl std::fmt::Display) -> Op<T> {
        self.logger
            .log_status(Status::Error, &format!("{func}: {message}"));
        Err(Status::Error)
    }

    /// Logs `func: message` with `status` (for `Discard` answers) and returns `Err(status)`.
    fn answer<T>(&mut self, status: Status, func: &str, message: impl std::fmt::Display) -> Op<T> {
        self.logger
            .log_status(status, &format!("{func}: {message}"));
        Err(status)
    }

    /// Moves the state machine after a call that returned `status`.
    fn settle(&mut self, status: Status) {
        match status {
            Status::Fatal => self.machine = MachineState::Fatal,
            Status::Error if self.machine != MachineState::Fatal => {
                self.machine = MachineState::Error
            }
            _ => {}
        }
    }

    /// Runs the body of the FMI function `rule` if the state machine allows it, and settles
    /// the state machine afterwards.
    pub(crate) fn run<T>(&mut self, rule: FnRule, body: impl FnOnce(&mut Self) -> Op<T>) -> Op<T> {
        let allowed = rule.allowed(self.fmu_type);
        let result = if !rule.applies_to(self.fmu_type) {
            self.wrong_type(rule)
        } else if allowed.contains(self.machine) {
            body(self)
        } else {
            let why = format!(
                "not allowed in state {} (allowed in: {})",
                self.machine.name(),
                allowed.names()
            );
            self.fail(rule.name, why)
        };
        if let Err(status) = result {
            self.settle(status);
        }
        result
    }

    /// The error of a function of the other interface type.
    fn wrong_type<T>(&mut self, rule: FnRule) -> Op<T> {
        let other = match self.fmu_type {
            FmuType::ModelExchange => FmuType::CoSimulation,
            FmuType::CoSimulation => FmuType::ModelExchange,
        };
        self.fail(
            rule.name,
            format!(
                "a {} function, not available in a {} instance",
                other.name(),
                self.fmu_type.name()
            ),
        )
    }

    /// After a panic in `func`: marks the instance fatal and logs it.
    pub(crate) fn mark_fatal(&mut self, func: &str, panic_message: &str) {
        self.machine = MachineState::Fatal;
        self.logger.log_status(
            Status::Fatal,
            &format!(
                "{func}: panic in the FMU: {panic_message}; the instance is unusable and may \
                 only be freed"
            ),
        );
    }

    /// Logs a model failure of `func` and returns its status (`Discard` becomes `Error` unless
    /// `discard_ok`).
    fn model_failure(&mut self, func: &str, e: ModelError, discard_ok: bool) -> Status {
        let status = match e.status {
            ErrorStatus::Discard if !discard_ok => Status::Error,
            s => s.status(),
        };
        self.logger
            .log_status(status, &format!("{func}: {}", e.message));
        status
    }

    /// Checks that the two lengths of a call match (Rust API only: C passes one count).
    fn same_len(&mut self, func: &str, vrs: usize, values: usize) -> Op<()> {
        if vrs == values {
            Ok(())
        } else {
            self.fail(func, format!("{vrs} value references but {values} values"))
        }
    }

    /// The variable to read, or a logged error.
    fn readable(&mut self, func: &str, ty: VarType, vr: u32) -> Op<&'static VarInfo> {
        let found = self
            .index
            .find(ty, vr)
            .and_then(|v| checks::may_get(v, self.machine).map(|()| v));
        match found {
            Ok(v) => Ok(v),
            Err(e) => self.fail(func, e),
        }
    }

    /// The variable to set, or a logged error.
    fn settable(&mut self, func: &str, ty: VarType, vr: u32) -> Op<&'static VarInfo> {
        self.settable_to(func, ty, vr, None)
    }

    /// As [`Self::settable`], naming the refused `value` in the message when there is one.
    fn settable_to(
        &mut self,
        func: &str,
        ty: VarType,
        vr: u32,
        value: Option<&dyn std::fmt::Display>,
    ) -> Op<&'static VarInfo> {
        let found = self
            .index
            .find(ty, vr)
            .and_then(|v| checks::may_set(v, self.machine, self.fmu_type).map(|()| v));
        match (found, value) {
            (Ok(v), _) => Ok(v),
            (Err(e), Some(x)) => self.fail(func, format_args!("{e} (value {x} refused)")),
            (Err(e), None) => self.fail(func, e),
        }
    }

    /// Name of variable `vr` of type `ty` for messages, or `vr N` if there is none.
    pub(crate) fn var_name(&self, ty: VarType, vr: u32) -> String {
        match self.index.find(ty, vr) {
            Ok(v) => v.name.to_owned(),
            Err(_) => format!("vr {vr}"),
        }
    }

    /// The variable of an already validated `(ty, vr)`.
    fn known(&self, ty: VarType, vr: u32) -> &'static VarInfo {
        self.index
            .find(ty, vr)
            .expect("value reference validated before")
    }

    fn ctx_call<T>(&mut self, f: impl FnOnce(&mut M, &mut Ctx<'_>) -> T) -> T {
        let mut ctx = Ctx::new(&mut self.logger);
        f(&mut self.model, &mut ctx)
    }

    // ---------------------------------------------------------------------------------------
    // Common functions

    /// `fmi2SetDebugLogging`.
    pub fn set_debug_logging(&mut self, logging_on: bool, categories: &[&str]) -> Status {
        flatten(self.run(m::SET_DEBUG_LOGGING, |s| {
            s.op_set_debug_logging(logging_on, categories)
        }))
    }

    pub(crate) fn op_set_debug_logging(&mut self, on: bool, categories: &[&str]) -> Op<Status> {
        match self.logger.set_debug_logging(on, categories) {
            Ok(()) => {
                self.trace(|| {
                    format!(
                        "{}: logging {} for {}",
                        m::SET_DEBUG_LOGGING.name,
                        if on { "on" } else { "off" },
                        if categories.is_empty() {
                            "all categories".to_owned()
                        } else {
                            categories.join(", ")
                        }
                    )
                });
                Ok(Status::Ok)
            }
            Err(e) => self.fail(m::SET_DEBUG_LOGGING.name, e),
        }
    }

    /// `fmi2SetupExperiment`.
    pub fn setup_experiment(
        &mut self,
        tolerance: Option<f64>,
        start_time: f64,
        stop_time: Option<f64>,
    ) -> Status {
        flatten(self.run(m::SETUP_EXPERIMENT, |s| {
            s.op_setup_experiment(tolerance, start_time, stop_time)
        }))
    }

    fn op_setup_experiment(
        &mut self,
        tolerance: Option<f64>,
        start: f64,
        stop: Option<f64>,
    ) -> Op<Status> {
        let name = m::SETUP_EXPERIMENT.name;
        if !start.is_finite() {
            return self.fail(name, format!("startTime = {start} is not a finite number"));
        }
        if let Some(tol) = tolerance
            && !(tol.is_finite() && tol > 0.0)
        {
            return self.fail(
                name,
                format!("tolerance = {tol} is not a finite positive number"),
            );
        }
        if let Some(stop) = stop
            && !(stop.is_finite() && stop >= start)
        {
            return self.fail(
                name,
                format!("stopTime = {stop} is not a finite number >= startTime = {start}"),
            );
        }
        if let Err(e) = self.model.setup_experiment(tolerance, start, stop) {
            return self.fail(name, e);
        }
        self.clock = Clock {
            time: start,
            last_successful_time: start,
            start_time: start,
            stop_time: stop,
            tolerance,
            experiment_set: true,
            last_step: Status::Ok,
        };
        self.trace(|| {
            format!("{name}: tolerance {tolerance:?}, startTime {start}, stopTime {stop:?}")
        });
        Ok(Status::Ok)
    }

    /// `fmi2EnterInitializationMode`.
    pub fn enter_initialization_mode(&mut self) -> Status {
        flatten(self.run(m::ENTER_INITIALIZATION_MODE, |s| {
            let name = m::ENTER_INITIALIZATION_MODE.name;
            if !s.clock.experiment_set {
                s.trace(|| format!("{name}: fmi2SetupExperiment was not called; startTime = 0"));
            }
            match s.ctx_call(|model, ctx| model.enter_initialization(ctx)) {
                Ok(()) => {
                    s.machine = MachineState::InitializationMode;
                    s.trace(|| format!("{name}: state initializationMode"));
                    Ok(Status::Ok)
                }
                Err(e) => Err(s.model_failure(name, e, false)),
            }
        }))
    }

    /// `fmi2ExitInitializationMode`.
    pub fn exit_initialization_mode(&mut self) -> Status {
        flatten(self.run(m::EXIT_INITIALIZATION_MODE, |s| {
            let name = m::EXIT_INITIALIZATION_MODE.name;
            match s.ctx_call(|model, ctx| model.exit_initialization(ctx)) {
                Ok(()) => {
                    s.machine = match s.fmu_type {
                        FmuType::CoSimulation => MachineState::StepComplete,
                        FmuType::ModelExchange => MachineState::EventMode,
                    };
                    s.clock.last_successful_time = s.clock.time;
                    let (t, state) = (s.clock.time, s.machine.name());
                    s.trace(|| format!("{name}: state {state} at t = {t}"));
                    Ok(Status::Ok)
                }
                Err(e) => Err(s.model_failure(name, e, false)),
            }
        }))
    }

    /// `fmi2Terminate`.
    pub fn terminate(&mut self) -> Status {
        flatten(self.run(m::TERMINATE, |s| {
            s.model.terminate();
            s.machine = MachineState::Terminated;
            s.trace(|| format!("{}: state terminated", m::TERMINATE.name));
            Ok(Status::Ok)
        }))
    }

    /// `fmi2Reset`: back to `instantiated` with the start values (the model is instantiated
    /// anew with the same resource location); logging settings and handed-out FMU states are
    /// kept.
    pub fn reset(&mut self) -> Status {
        flatten(self.run(m::RESET, |s| {
            let name = m::RESET.name;
            match M::instantiate(s.resource_location.as_deref()) {
                Ok(mut model) => {
                    model.fmu_type(s.fmu_type);
                    s.model = model;
                    s.clock = Clock::default();
                    s.strings.clear();
                    s.machine = MachineState::Instantiated;
                    s.trace(|| format!("{name}: state instantiated"));
                    Ok(Status::Ok)
                }
                Err(e) => s.fail(name, e),
            }
        }))
    }

    // ---------------------------------------------------------------------------------------
    // Getters and setters

    /// Reads the variables `vrs` of type `ty` into `values`, each by `read` (for the getter
    /// `name`): every one must be readable, and the lengths must agree.
    fn read_into<T>(
        &mut self,
        name: &'static str,
        ty: VarType,
        vrs: &[u32],
        values: &mut [T],
        read: fn(&mut M, u32) -> Result<T, String>,
    ) -> Op<Status> {
        self.same_len(name, vrs.len(), values.len())?;
        for (&vr, out) in vrs.iter().zip(values.iter_mut()) {
            let info = self.readable(name, ty, vr)?;
            *out = match read(&mut self.model, vr) {
                Ok(v) => v,
                Err(e) => {
                    return self.fail(name, format_args!("{} cannot be read: {e}", info.name));
                }
            };
        }
        Ok(Status::Ok)
    }

    /// Sets the variables `vrs` of type `ty`, already checked, to `values`, each by `write`
    /// (for the setter `name`), and traces each.
    fn write_checked<T: Copy + std::fmt::Display>(
        &mut self,
        name: &'static str,
        ty: VarType,
        vrs: &[u32],
        values: &[T],
        write: fn(&mut M, u32, T) -> Result<(), String>,
    ) -> Op<Status> {
        for (&vr, &x) in vrs.iter().zip(values) {
            let v = self.known(ty, vr);
            self.trace(|| format!("{name}: {} = {x}", v.name));
            if let Err(e) = write(&mut self.model, vr, x) {
                return self.fail(name, format!("{} = {x}: {e}", v.name));
            }
        }
        Ok(Status::Ok)
    }

    /// `fmi2GetReal`.
    pub fn get_real(&mut self, vrs: &[u32], values: &mut [f64]) -> Status {
        flatten(self.run(m::GET_REAL, |s| s.op_get_real(vrs, values)))
    }

    pub(crate) fn op_get_real(&mut self, vrs: &[u32], values: &mut [f64]) -> Op<Status> {
        self.read_into(
            m::GET_REAL.name,
            VarType::Real,
            vrs,
            values,
            finite_real::<M>,
        )
    }

    /// `fmi2GetInteger`.
    pub fn get_integer(&mut self, vrs: &[u32], values: &mut [i32]) -> Status {
        flatten(self.run(m::GET_INTEGER, |s| s.op_get_integer(vrs, values)))
    }

    pub(crate) fn op_get_integer(&mut self, vrs: &[u32], values: &mut [i32]) -> Op<Status> {
        self.read_into(
            m::GET_INTEGER.name,
            VarType::Integer,
            vrs,
            values,
            M::get_integer,
        )
    }

    /// `fmi2GetBoolean`.
    pub fn get_boolean(&mut self, vrs: &[u32], values: &mut [bool]) -> Status {
        flatten(self.run(m::GET_BOOLEAN, |s| s.op_get_boolean(vrs, values)))
    }

    pub(crate) fn op_get_boolean(&mut self, vrs: &[u32], values: &mut [bool]) -> Op<Status> {
        self.read_into(
            m::GET_BOOLEAN.name,
            VarType::Boolean,
            vrs,
            values,
            M::get_boolean,
        )
    }

    /// `fmi2GetString`: the values are in [`Instance::last_strings`] afterwards.
    pub fn get_string(&mut self, vrs: &[u32]) -> Status {
        flatten(self.run(m::GET_STRING, |s| s.op_get_string(vrs)))
    }

    pub(crate) fn op_get_string(&mut self, vrs: &[u32]) -> Op<Status> {
        let name = m::GET_STRING.name;
        let mut strings = Vec::with_capacity(vrs.len());
        for &vr in vrs {
            let info = self.readable(name, VarType::String, vr)?;
            match self.model.get_string(vr) {
                Ok(v) => strings.push(c_string_lossy(&v)),
                Err(e) => {
                    return self.fail(name, format_args!("{} cannot be read: {e}", info.name));
                }
            }
        }
        self.strings = strings;
        Ok(Status::Ok)
    }

    /// `fmi2SetReal`: all values are checked (access rule, finite, `[min, max]`) before any is
    /// set.
    pub fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Status {
        flatten(self.run(m::SET_REAL, |s| s.op_set_real(vrs, values)))
    }

    pub(crate) fn op_set_real(&mut self, vrs: &[u32], values: &[f64]) -> Op<Status> {
        let name = m::SET_REAL.name;
        self.same_len(name, vrs.len(), values.len())?;
        let mut checked = Vec::with_capacity(values.len());
        for (&vr, &x) in vrs.iter().zip(values) {
            let v = self.settable_to(name, VarType::Real, vr, Some(&x))?;
            match checks::check_real(v, x) {
                Ok(value) => checked.push(value),
                Err(e) => return self.fail(name, e),
            }
        }
        for ((&vr, &given), x) in vrs.iter().zip(values).zip(checked) {
            let v = self.known(VarType::Real, vr);
            if x == given {
                self.trace(|| format!("{name}: {} = {x}", v.name));
            } else {
                self.trace(|| {
                    format!(
                        "{name}: {} = {given} taken as its bound {x} (rounding)",
                        v.name
                    )
                });
            }
            if let Err(e) = self.model.set_real(vr, x) {
                return self.fail(name, format!("{} = {x}: {e}", v.name));
            }
        }
        Ok(Status::Ok)
    }

    /// `fmi2SetInteger` (checked like [`Instance::set_real`]).
    pub fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> Status {
        flatten(self.run(m::SET_INTEGER, |s| s.op_set_integer(vrs, values)))
    }

    pub(crate) fn op_set_integer(&mut self, vrs: &[u32], values: &[i32]) -> Op<Status> {
        let name = m::SET_INTEGER.name;
        self.same_len(name, vrs.len(), values.len())?;
        for (&vr, &x) in vrs.iter().zip(values) {
            let v = self.settable_to(name, VarType::Integer, vr, Some(&x))?;
            if let Err(e) = checks::check_integer(v, x) {
                return self.fail(name, e);
            }
        }
        self.write_checked(name, VarType::Integer, vrs, values, M::set_integer)
    }

    /// `fmi2SetBoolean`.
    pub fn set_boolean(&mut self, vrs: &[u32], values: &[bool]) -> Status {
        flatten(self.run(m::SET_BOOLEAN, |s| s.op_set_boolean(vrs, values)))
    }

    pub(crate) fn op_set_boolean(&mut self, vrs: &[u32], values: &[bool]) -> Op<Status> {
        let name = m::SET_BOOLEAN.name;
        self.same_len(name, vrs.len(), values.len())?;
        for (&vr, x) in vrs.iter().zip(values) {
            self.settable_to(name, VarType::Boolean, vr, Some(x))?;
        }
        self.write_checked(name, VarType::Boolean, vrs, values, M::set_boolean)
    }

    /// `fmi2SetString`.
    pub fn set_string(&mut self, vrs: &[u32], values: &[&str]) -> Status {
        flatten(self.run(m::SET_STRING, |s| s.op_set_string(vrs, values)))
    }

    pub(crate) fn op_set_string(&mut self, vrs: &[u32], values: &[&str]) -> Op<Status> {
        let name = m::SET_STRING.name;
        self.same_len(name, vrs.len(), values.len())?;
        for &vr in vrs {
            self.settable(name, VarType::String, vr)?;
        }
        for (&vr, &x) in vrs.iter().zip(values) {
            let v = self.known(VarType::String, vr);
            self.trace(|| format!("{name}: {} = {x:?}", v.name));
            if let Err(e) = self.model.set_string(vr, x) {
                return self.fail(name, format!("{} = {x:?}: {e}", v.name));
            }
        }
        Ok(Status::Ok)
    }

    /// Checks `vrs` for the setters without setting anything (for the boundary, which must
    /// name the variable when a C value is unusable).
    pub(crate) fn check_settable(&mut self, func: &str, ty: VarType, vrs: &[u32]) -> Op<()> {
        for &vr in vrs {
            self.settable(func, ty, vr)?;
        }
        Ok(())
    }

    // ---------------------------------------------------------------------------------------
    // FMU states

    /// A copy of the current state.
    pub(crate) fn snapshot(&self) -> FmuState<M> {
        FmuState {
            model: self.model.clone(),
            clock: self.clock.clone(),
            machine: self.machine,
        }
    }

    /// `fmi2GetFMUstate`, returning the state by value.
    pub fn get_fmu_state(&mut self) -> Result<FmuState<M>, Status> {
        self.run(m::GET_FMU_STATE, |s| Ok(s.snapshot()))
    }

    /// `fmi2SetFMUstate`: restores model, clock and state machine state.
    pub fn set_fmu_state(&mut self, state: &FmuState<M>) -> Status {
        flatten(self.run(m::SET_FMU_STATE, |s| s.op_restore(state)))
    }

    pub(crate) fn op_restore(&mut self, state: &FmuState<M>) -> Op<Status> {
        self.same_type_state(m::SET_FMU_STATE.name, state.machine)?;
        self.model = state.model.clone();
        self.clock = state.clock.clone();
        self.machine = state.machine;
        self.trace(|| {
            format!(
                "{}: restored state {} at t = {}",
                m::SET_FMU_STATE.name,
                state.machine.name(),
                state.clock.time
            )
        });
        Ok(Status::Ok)
    }

    /// `fmi2SerializeFMUstate` (the byte format is described in [`crate::state_bytes`]).
    pub fn serialize_fmu_state(&mut self, state: &FmuState<M>) -> Result<Vec<u8>, Status> {
        self.run(m::SERIALIZE_FMU_STATE, |_| Ok(state_bytes::encode(state)))
    }

    /// `fmi2DeSerializeFMUstate`: refuses (`fmi2Error`, logged, nothing but the state machine
    /// changed) any bytes not made by [`Instance::serialize_fmu_state`] of this model.
    pub fn deserialize_fmu_state(&mut self, bytes: &[u8]) -> Result<FmuState<M>, Status> {
        self.run(m::DESERIALIZE_FMU_STATE, |s| s.op_deserialize(bytes))
    }

    /// Refuses a state taken in a state machine state that an instance of this type cannot
    /// be in (a `stepComplete` state in a Model Exchange instance, an `eventMode` state in a
    /// Co-Simulation instance).
    fn same_type_state(&mut self, func: &str, machine: MachineState) -> Op<()> {
        match self.foreign_type_state(machine) {
            None => Ok(()),
            Some(why) => self.fail(func, why),
        }
    }

    /// Why a state taken in `machine` cannot be restored into this instance, if it cannot.
    fn foreign_type_state(&self, machine: MachineState) -> Option<String> {
        (!machine.exists_for(self.fmu_type)).then(|| {
            format!(
                "the FMU state was taken in state {}, which a {} instance does not have",
                machine.name(),
                self.fmu_type.name()
            )
        })
    }

    /// Every refusal says `refused <n> bytes: <reason>`, a state of the other interface type
    /// too (its bytes are well formed, but the state cannot be restored here).
    pub(crate) fn op_deserialize(&mut self, bytes: &[u8]) -> Op<FmuState<M>> {
        let why = match state_bytes::decode(&self.model, bytes) {
            Ok(state) => match self.foreign_type_state(state.machine) {
                None => return Ok(state),
                Some(why) => why,
            },
            Err(e) => e.to_string(),
        };
        self.fail(
            m::DESERIALIZE_FMU_STATE.name,
            format!("refused {} bytes: {why}", bytes.len()),
        )
    }

    // ---------------------------------------------------------------------------------------
    // Derivatives

    /// `fmi2GetDirectionalDerivative`: the model's exact derivative when
    /// [`Fmi2Model::exact_directional_derivative`] gives one, else finite differences on clones
    /// of the model (see [`crate::directional`]). Unknowns: Real outputs, calculated parameters
    /// or locals. Knowns: Real inputs and tunable parameters, in `initializationMode` also
    /// fixed parameters; for the exact derivative also any continuous Real (the states).
    pub fn get_directional_derivative(
        &mut self,
        unknowns: &[u32],
        knowns: &[u32],
        dv_known: &[f64],
        dv_unknown: &mut [f64],
    ) -> Status {
        flatten(self.run(m::GET_DIRECTIONAL_DERIVATIVE, |s| {
            s.op_directional(unknowns, knowns, dv_known, dv_unknown)
        }))
    }

    pub(crate) fn op_directional(
        &mut self,
        unknowns: &[u32],
        knowns: &[u32],
        dv_known: &[f64],
        dv_unknown: &mut [f64],
    ) -> Op<Status> {
        let name = m::GET_DIRECTIONAL_DERIVATIVE.name;
        self.same_len(name, knowns.len(), dv_known.len())?;
        self.same_len(name, unknowns.len(), dv_unknown.len())?;
        if let Some(status) = self.exact_directional(unknowns, knowns, dv_known, dv_unknown)? {
            return Ok(status);
        }
        let mut u_vars = Vec::with_capacity(unknowns.len());
        for &vr in unknowns {
            let v = match self.index.find(VarType::Real, vr) {
                Ok(v) => v,
                Err(e) => return self.fail(name, format!("vUnknown_ref: {e}")),
            };
            if !matches!(
                v.causality,
                Causality::Output | Causality::CalculatedParameter | Causality::Local
            ) {
                return self.fail(
                    name,
                    format!(
                        "vUnknown_ref: {} is not an output, calculated parameter or local",
                        checks::describe(v)
                    ),
                );
            }
            u_vars.push(v);
        }
        let mut k_vars = Vec::with_capacity(knowns.len());
        let init = self.machine == MachineState::InitializationMode;
        for (&vr, &dv) in knowns.iter().zip(dv_known) {
            let v = match self.index.find(VarType::Real, vr) {
                Ok(v) => v,
                Err(e) => return self.fail(name, format!("vKnown_ref: {e}")),
            };
            let ok = match v.causality {
                Causality::Input => true,
                Causality::Parameter => v.variability == Variability::Tunable || init,
                _ => false,
            };
            if !ok {
                return self.fail(
                    name,
                    format!(
                        "vKnown_ref: {} is not an input or a tunable parameter (fixed \
                         parameters only in initializationMode)",
                        checks::describe(v)
                    ),
                );
            }
            if !dv.is_finite() {
                return self.fail(
                    name,
                    format!("dvKnown for {} = {dv} is not a finite number", v.name),
                );
            }
            k_vars.push(v);
        }
        match directional::directional_derivative(
            &self.model,
            &u_vars,
            &k_vars,
            dv_known,
            dv_unknown,
        ) {
            Ok(()) => Ok(Status::Ok),
            Err(e) => self.fail(name, e),
        }
    }

    /// The model's exact directional derivative, `None` if it has none (or the arguments are
    /// not all Real variables the exact path accepts: the finite-difference path then gives
    /// the precise message).
    fn exact_directional(
        &mut self,
        unknowns: &[u32],
        knowns: &[u32],
        dv_known: &[f64],
        dv_unknown: &mut [f64],
    ) -> Op<Option<Status>> {
        let name = m::GET_DIRECTIONAL_DERIVATIVE.name;
        let unknowns_ok = unknowns.iter().all(|&vr| {
            self.index.find(VarType::Real, vr).is_ok_and(|v| {
                matches!(
                    v.causality,
                    Causality::Output | Causality::CalculatedParameter | Causality::Local
                )
            })
        });
        let init = self.machine == MachineState::InitializationMode;
        // States are knowns of Model Exchange only; in Co-Simulation the knowns are inputs.
        let states_known = self.fmu_type == FmuType::ModelExchange;
        let knowns_ok = knowns.iter().all(|&vr| {
            self.index
                .find(VarType::Real, vr)
                .is_ok_and(|v| match v.causality {
                    Causality::Input => true,
                    Causality::Parameter => v.variability == Variability::Tunable || init,
                    _ => states_known && v.variability == Variability::Continuous,
                })
        });
        if !(unknowns_ok && knowns_ok && dv_known.iter().all(|x| x.is_finite())) {
            return Ok(None);
        }
        match self
            .model
            .exact_directional_derivative(unknowns, knowns, dv_known, dv_unknown)
        {
            None => Ok(None),
            Some(Err(e)) => self.fail(name, e),
            Some(Ok(())) => {
                for (&vr, &x) in unknowns.iter().zip(dv_unknown.iter()) {
                    if !x.is_finite() {
                        let var = self.var_name(VarType::Real, vr);
                        return self.fail(
                            name,
                            format!("the derivative of {var} is {x}, not a finite number"),
                        );
                    }
                }
                Ok(Some(Status::Ok))
            }
        }
    }

    /// `fmi2SetRealInputDerivatives`: forwards each `(vr, order, value)` to the model after
    /// checking that `vr` is a Real input, `order >= 1` and `value` finite.
    pub fn set_real_input_derivatives(
        &mut self,
        vrs: &[u32],
        orders: &[i32],
        values: &[f64],
    ) -> Status {
        flatten(self.run(m::SET_REAL_INPUT_DERIVATIVES, |s| {
            s.op_set_input_derivatives(vrs, orders, values)
        }))
    }

    pub(crate) fn op_set_input_derivatives(
        &mut self,
        vrs: &[u32],
        orders: &[i32],
        values: &[f64],
    ) -> Op<Status> {
        let name = m::SET_REAL_INPUT_DERIVATIVES.name;
        self.same_len(name, vrs.len(), orders.len())?;
        self.same_len(name, vrs.len(), values.len())?;
        for ((&vr, &order), &x) in vrs.iter().zip(orders).zip(values) {
            let v = self.derivative_var(name, vr, order, Causality::Input)?;
            if !x.is_finite() {
                return self.fail(
                    name,
                    format!(
                        "derivative of order {order} of {} = {x} is not a finite number",
                        v.name
                    ),
                );
            }
        }
        for ((&vr, &order), &x) in vrs.iter().zip(orders).zip(values) {
            let v = self.known(VarType::Real, vr);
            if let Err(e) = self.model.set_real_input_derivative(vr, order, x) {
                return self.fail(name, format!("{} (order {order}) = {x}: {e}", v.name));
            }
        }
        Ok(Status::Ok)
    }

    /// `fmi2GetRealOutputDerivatives`: asks the model for each `(vr, order)` after checking that
    /// `vr` is a Real output and `order >= 1`.
    pub fn get_real_output_derivatives(
        &mut self,
        vrs: &[u32],
        orders: &[i32],
        values: &mut [f64],
    ) -> Status {
        flatten(self.run(m::GET_REAL_OUTPUT_DERIVATIVES, |s| {
            s.op_get_output_derivatives(vrs, orders, values)
        }))
    }

    pub(crate) fn op_get_output_derivatives(
        &mut self,
        vrs: &[u32],
        orders: &[i32],
        values: &mut [f64],
    ) -> Op<Status> {
        let name = m::GET_REAL_OUTPUT_DERIVATIVES.name;
        self.same_len(name, vrs.len(), orders.len())?;
        self.same_len(name, vrs.len(), values.len())?;
        for (&vr, &order) in vrs.iter().zip(orders) {
            self.derivative_var(name, vr, order, Causality::Output)?;
        }
        for ((&vr, &order), out) in vrs.iter().zip(orders).zip(values.iter_mut()) {
            match self.model.get_real_output_derivative(vr, order) {
                Ok(x) => *out = x,
                Err(e) => {
                    let v = self.known(VarType::Real, vr);
                    return self.fail(name, format!("{} (order {order}): {e}", v.name));
                }
            }
        }
        Ok(Status::Ok)
    }

    fn derivative_var(
        &mut self,
        func: &str,
        vr: u32,
        order: i32,
        causality: Causality,
    ) -> Op<&'static VarInfo> {
        let v = match self.index.find(VarType::Real, vr) {
            Ok(v) => v,
            Err(e) => return self.fail(func, e),
        };
        if v.causality != causality {
            return self.fail(
                func,
                format!(
                    "{} is not a Real {}",
                    checks::describe(v),
                    causality.xml_name()
                ),
            );
        }
        if order < 1 {
            return self.fail(func, format!("order {order} for {} is not >= 1", v.name));
        }
        Ok(v)
    }

    // ---------------------------------------------------------------------------------------
    // Co-Simulation

    /// `fmi2DoStep` (see the module documentation for the time tolerance).
    /// `noSetFMUStatePriorToCurrentPoint` is accepted and ignored: every state stays
    /// restorable.
    pub fn do_step(&mut self, t: f64, h: f64, no_set_fmu_state_prior: bool) -> Status {
        flatten(self.run(m::DO_STEP, |s| s.op_do_step(t, h, no_set_fmu_state_prior)))
    }

    pub(crate) fn op_do_step(&mut self, t: f64, h: f64, no_set_prior: bool) -> Op<Status> {
        let name = m::DO_STEP.name;
        if !t.is_finite() {
            return self.fail(
                name,
                format!("currentCommunicationPoint = {t} is not a finite number"),
            );
        }
        if !(h.is_finite() && h > 0.0) {
            return self.fail(
                name,
                format!("communicationStepSize = {h} is not a finite positive number"),
            );
        }
        let now = self.clock.time;
        let tol = time_tolerance(now);
        if (t - now).abs() > tol {
            return self.fail(
                name,
                format!(
                    "currentCommunicationPoint = {t} does not match the time of the instance, \
                     {now} (tolerance {tol:e})"
                ),
            );
        }
        let end = t + h;
        if let Some(stop) = self.clock.stop_time
            && end > stop + time_tolerance(stop)
        {
            return self.fail(
                name,
                format!("the step from {t} by {h} ends at {end}, after stopTime = {stop}"),
            );
        }
        self.trace(|| {
            format!("{name}: t = {t}, h = {h}, noSetFMUStatePriorToCurrentPoint = {no_set_prior}")
        });
        match self.ctx_call(|model, ctx| model.do_step(t, h, ctx)) {
            Ok(()) => {
                self.clock.time = end;
                self.clock.last_successful_time = end;
                self.clock.last_step = Status::Ok;
                Ok(Status::Ok)
            }
            Err(e) => {
                let status = self.model_failure(name, e, true);
                if status == Status::Discard {
                    self.clock.time = t;
                    self.clock.last_successful_time = t;
                    self.clock.last_step = Status::Discard;
                    self.machine = MachineState::StepFailed;
                    Ok(Status::Discard)
                } else {
                    Err(status)
                }
            }
        }
    }

    /// `fmi2CancelStep`: always `fmi2Error`, as no step is ever in progress (steps are
    /// synchronous).
    pub fn cancel_step(&mut self) -> Status {
        let result: Op<Status> = if !m::CANCEL_STEP.applies_to(self.fmu_type) {
            self.wrong_type(m::CANCEL_STEP)
        } else if self.machine == MachineState::Fatal {
            self.fail(m::CANCEL_STEP.name, "not allowed in state fatal")
        } else {
            self.fail(
                m::CANCEL_STEP.name,
                "there is no asynchronous step to cancel: fmi2DoStep always completes before \
                 it returns",
            )
        };
        if let Err(s) = result {
            self.settle(s);
        }
        flatten(result)
    }

    /// `fmi2GetStatus`: for `fmi2DoStepStatus` the status of the last completed
    /// `fmi2DoStep` (`fmi2OK`, or `fmi2Discard` in `stepFailed`); `fmi2Discard` for other kinds
    /// (there is never a pending step).
    pub fn get_status(&mut self, kind: sys::fmi2StatusKind) -> Result<Status, Status> {
        self.run(m::GET_STATUS, |s| s.op_get_status(kind))
    }

    pub(crate) fn op_get_status(&mut self, kind: sys::fmi2StatusKind) -> Op<Status> {
        match kind {
            sys::fmi2StatusKind_fmi2DoStepStatus => Ok(self.clock.last_step),
            _ => self.status_not_available(m::GET_STATUS.name, kind),
        }
    }

    /// `fmi2GetRealStatus`: `fmi2LastSuccessfulTime`; `fmi2Discard` for other kinds.
    pub fn get_real_status(&mut self, kind: sys::fmi2StatusKind) -> Result<f64, Status> {
        self.run(m::GET_REAL_STATUS, |s| s.op_get_real_status(kind))
    }

    pub(crate) fn op_get_real_status(&mut self, kind: sys::fmi2StatusKind) -> Op<f64> {
        match kind {
            sys::fmi2StatusKind_fmi2LastSuccessfulTime => Ok(self.clock.last_successful_time),
            _ => self.status_not_available(m::GET_REAL_STATUS.name, kind),
        }
    }

    /// `fmi2GetIntegerStatus`: FMI 2.0 defines no Integer status, always `fmi2Discard`.
    pub fn get_integer_status(&mut self, kind: sys::fmi2StatusKind) -> Result<i32, Status> {
        self.run(m::GET_INTEGER_STATUS, |s| s.op_get_integer_status(kind))
    }

    pub(crate) fn op_get_integer_status(&mut self, kind: sys::fmi2StatusKind) -> Op<i32> {
        self.status_not_available(m::GET_INTEGER_STATUS.name, kind)
    }

    /// `fmi2GetBooleanStatus`: `fmi2Terminated` is always false (the model never asks to end
    /// the simulation); `fmi2Discard` for other kinds.
    pub fn get_boolean_status(&mut self, kind: sys::fmi2StatusKind) -> Result<bool, Status> {
        self.run(m::GET_BOOLEAN_STATUS, |s| s.op_get_boolean_status(kind))
    }

    pub(crate) fn op_get_boolean_status(&mut self, kind: sys::fmi2StatusKind) -> Op<bool> {
        match kind {
            sys::fmi2StatusKind_fmi2Terminated => Ok(false),
            _ => self.status_not_available(m::GET_BOOLEAN_STATUS.name, kind),
        }
    }

    /// `fmi2GetStringStatus`: `fmi2PendingStatus` only exists while a step is pending, which
    /// never happens: always `fmi2Discard`.
    pub fn get_string_status(&mut self, kind: sys::fmi2StatusKind) -> Result<(), Status> {
        self.run(m::GET_STRING_STATUS, |s| s.op_get_string_status(kind))
    }

    pub(crate) fn op_get_string_status(&mut self, kind: sys::fmi2StatusKind) -> Op<()> {
        self.status_not_available(m::GET_STRING_STATUS.name, kind)
    }

    // ---------------------------------------------------------------------------------------
    // Model Exchange

    /// Checks that an array argument has the length the model declares.
    fn count(&mut self, func: &str, what: &str, given: usize, declared: usize) -> Op<()> {
        if given == declared {
            Ok(())
        } else {
            let kind = if what == "ni" {
                "numberOfEventIndicators"
            } else {
                "numberOfContinuousStates"
            };
            self.fail(
                func,
                format!(
                    "{what} = {given}, but {} has {kind} = {declared}",
                    M::MODEL_IDENTIFIER
                ),
            )
        }
    }

    /// Refuses a value the model returned in `values[i]` (named `what[i]`) unless `ok`.
    fn returned(
        &mut self,
        func: &str,
        what: &str,
        values: &[f64],
        ok: impl Fn(f64) -> bool,
        expected: &str,
    ) -> Op<()> {
        match values.iter().position(|&x| !ok(x)) {
            None => Ok(()),
            Some(i) => {
                let x = values[i];
                self.fail(
                    func,
                    format!("the model returned {what}[{i}] = {x}, which is not {expected}"),
                )
            }
        }
    }

    /// `fmi2SetTime`: see the module documentation for the rules on time.
    pub fn set_time(&mut self, t: f64) -> Status {
        flatten(self.run(m::SET_TIME, |s| s.op_set_time(t)))
    }

    pub(crate) fn op_set_time(&mut self, t: f64) -> Op<Status> {
        let name = m::SET_TIME.name;
        if !t.is_finite() {
            return self.fail(name, format!("time = {t} is not a finite number"));
        }
        let last = self.clock.last_successful_time;
        let tol = time_tolerance(last);
        if t < last - tol {
            return self.fail(
                name,
                format!(
                    "time = {t} goes backwards: before the last completed integrator step or \
                     event at {last} (tolerance {tol:e})"
                ),
            );
        }
        self.trace(|| format!("{name}: time = {t}"));
        match self.model.set_time(t) {
            Ok(()) => {
                self.clock.time = t;
                Ok(Status::Ok)
            }
            Err(e) => Err(self.model_failure(name, e, false)),
        }
    }

    /// `fmi2SetContinuousStates`: `x.len()` must be `N_STATES`, every value finite.
    pub fn set_continuous_states(&mut self, x: &[f64]) -> Status {
        flatten(self.run(m::SET_CONTINUOUS_STATES, |s| s.op_set_continuous_states(x)))
    }

    pub(crate) fn op_set_continuous_states(&mut self, x: &[f64]) -> Op<Status> {
        let name = m::SET_CONTINUOUS_STATES.name;
        self.count(name, "nx", x.len(), M::N_STATES)?;
        if let Some(i) = x.iter().position(|v| !v.is_finite()) {
            let v = x[i];
            return self.fail(name, format!("x[{i}] = {v} is not a finite number"));
        }
        self.trace(|| format!("{name}: x = {x:?}"));
        match self.model.set_continuous_states(x) {
            Ok(()) => Ok(Status::Ok),
            Err(e) => Err(self.model_failure(name, e, true)),
        }
    }

    /// `fmi2GetContinuousStates`: `x.len()` must be `N_STATES`.
    pub fn get_continuous_states(&mut self, x: &mut [f64]) -> Status {
        flatten(self.run(m::GET_CONTINUOUS_STATES, |s| s.op_get_continuous_states(x)))
    }

    pub(crate) fn op_get_continuous_states(&mut self, x: &mut [f64]) -> Op<Status> {
        let name = m::GET_CONTINUOUS_STATES.name;
        let get = M::get_continuous_states;
        self.finite_from_model(name, ("nx", M::N_STATES), "x", x, get)
    }

    /// `fmi2GetDerivatives`: `dx.len()` must be `N_STATES`; non-finite derivatives are refused.
    pub fn get_derivatives(&mut self, dx: &mut [f64]) -> Status {
        flatten(self.run(m::GET_DERIVATIVES, |s| s.op_get_derivatives(dx)))
    }

    pub(crate) fn op_get_derivatives(&mut self, dx: &mut [f64]) -> Op<Status> {
        let name = m::GET_DERIVATIVES.name;
        let get = M::get_derivatives;
        self.finite_from_model(name, ("nx", M::N_STATES), "derivatives", dx, get)
    }

    /// `fmi2GetEventIndicators`: `z.len()` must be `N_EVENT_INDICATORS`.
    pub fn get_event_indicators(&mut self, z: &mut [f64]) -> Status {
        flatten(self.run(m::GET_EVENT_INDICATORS, |s| s.op_get_event_indicators(z)))
    }

    pub(crate) fn op_get_event_indicators(&mut self, z: &mut [f64]) -> Op<Status> {
        let name = m::GET_EVENT_INDICATORS.name;
        let get = M::get_event_indicators;
        self.finite_from_model(
            name,
            ("ni", M::N_EVENT_INDICATORS),
            "eventIndicators",
            z,
            get,
        )
    }

    /// The array `out` (`what`) filled by the model's `get` for `name`: its length must be
    /// `len = (the C length argument, its declared value)`, a model error may discard, and
    /// every element must be a finite number. (The nominals differ: positive, and no discard.)
    fn finite_from_model(
        &mut self,
        name: &'static str,
        len: (&str, usize),
        what: &str,
        out: &mut [f64],
        get: fn(&mut M, &mut [f64]) -> Result<(), ModelError>,
    ) -> Op<Status> {
        self.count(name, len.0, out.len(), len.1)?;
        if let Err(e) = get(&mut self.model, out) {
            return Err(self.model_failure(name, e, true));
        }
        self.returned(name, what, out, f64::is_finite, "a finite number")?;
        Ok(Status::Ok)
    }

    /// `fmi2GetNominalsOfContinuousStates`: `n.len()` must be `N_STATES`.
    pub fn get_nominals_of_continuous_states(&mut self, n: &mut [f64]) -> Status {
        flatten(self.run(m::GET_NOMINALS_OF_CONTINUOUS_STATES, |s| {
            s.op_get_nominals(n)
        }))
    }

    pub(crate) fn op_get_nominals(&mut self, n: &mut [f64]) -> Op<Status> {
        let name = m::GET_NOMINALS_OF_CONTINUOUS_STATES.name;
        self.count(name, "nx", n.len(), M::N_STATES)?;
        if let Err(e) = self.model.get_nominals_of_continuous_states(n) {
            return Err(self.model_failure(name, e, false));
        }
        self.returned(
            name,
            "x_nominal",
            n,
            |x| x.is_finite() && x > 0.0,
            "a finite positive number",
        )?;
        Ok(Status::Ok)
    }

    /// `fmi2EnterEventMode`: to `eventMode`.
    pub fn enter_event_mode(&mut self) -> Status {
        flatten(self.run(m::ENTER_EVENT_MODE, |s| s.op_enter_event_mode()))
    }

    pub(crate) fn op_enter_event_mode(&mut self) -> Op<Status> {
        let name = m::ENTER_EVENT_MODE.name;
        match self.ctx_call(|model, ctx| model.enter_event_mode(ctx)) {
            Ok(()) => {
                self.machine = MachineState::EventMode;
                self.clock.last_successful_time = self.clock.time;
                let t = self.clock.time;
                self.trace(|| format!("{name}: state eventMode at t = {t}"));
                Ok(Status::Ok)
            }
            Err(e) => Err(self.model_failure(name, e, false)),
        }
    }

    /// `fmi2NewDiscreteStates`: one step of the event iteration.
    pub fn new_discrete_states(&mut self) -> Result<EventInfo, Status> {
        self.run(m::NEW_DISCRETE_STATES, |s| s.op_new_discrete_states())
    }

    pub(crate) fn op_new_discrete_states(&mut self) -> Op<EventInfo> {
        let name = m::NEW_DISCRETE_STATES.name;
        let info = match self.ctx_call(|model, ctx| model.new_discrete_states(ctx)) {
            Ok(info) => info,
            Err(e) => return Err(self.model_failure(name, e, false)),
        };
        if let Some(next) = info.next_event_time {
            let now = self.clock.time;
            if !(next.is_finite() && next >= now - time_tolerance(now)) {
                return self.fail(
                    name,
                    format!(
                        "the model returned nextEventTime = {next}, which is not a finite time \
                         at or after the current time {now}"
                    ),
                );
            }
        }
        self.trace(|| format!("{name}: {info:?}"));
        Ok(info)
    }

    /// `fmi2EnterContinuousTimeMode`: to `continuousTimeMode`.
    pub fn enter_continuous_time_mode(&mut self) -> Status {
        flatten(self.run(m::ENTER_CONTINUOUS_TIME_MODE, |s| {
            let name = m::ENTER_CONTINUOUS_TIME_MODE.name;
            match s.ctx_call(|model, ctx| model.enter_continuous_time_mode(ctx)) {
                Ok(()) => {
                    s.machine = MachineState::ContinuousTimeMode;
                    s.clock.last_successful_time = s.clock.time;
                    let t = s.clock.time;
                    s.trace(|| format!("{name}: state continuousTimeMode at t = {t}"));
                    Ok(Status::Ok)
                }
                Err(e) => Err(s.model_failure(name, e, false)),
            }
        }))
    }

    /// `fmi2CompletedIntegratorStep`: `Ok(enterEventMode)`; `terminateSimulation` is always
    /// false (an `Err` says the simulation cannot go on). `noSetFMUStatePriorToCurrentPoint` is
    /// passed to the model; every state stays restorable.
    pub fn completed_integrator_step(
        &mut self,
        no_set_fmu_state_prior: bool,
    ) -> Result<bool, Status> {
        self.run(m::COMPLETED_INTEGRATOR_STEP, |s| {
            s.op_completed_integrator_step(no_set_fmu_state_prior)
        })
    }

    pub(crate) fn op_completed_integrator_step(&mut self, no_set_prior: bool) -> Op<bool> {
        let name = m::COMPLETED_INTEGRATOR_STEP.name;
        match self.ctx_call(|model, ctx| model.completed_integrator_step(no_set_prior, ctx)) {
            Ok(enter_event_mode) => {
                self.clock.last_successful_time = self.clock.time;
                let t = self.clock.time;
                self.trace(|| format!("{name}: t = {t}, enterEventMode = {enter_event_mode}"));
                Ok(enter_event_mode)
            }
            Err(e) => Err(self.model_failure(name, e, false)),
        }
    }

    fn status_not_available<T>(&mut self, func: &str, kind: sys::fmi2StatusKind) -> Op<T> {
        let kind_name = match kind {
            sys::fmi2StatusKind_fmi2DoStepStatus => "fmi2DoStepStatus",
            sys::fmi2StatusKind_fmi2PendingStatus => "fmi2PendingStatus",
            sys::fmi2StatusKind_fmi2LastSuccessfulTime => "fmi2LastSuccessfulTime",
            sys::fmi2StatusKind_fmi2Terminated => "fmi2Terminated",
            _ => "an unknown status kind",
        };
        self.answer(
            Status::Discard,
            func,
            format!(
                "{kind_name} ({kind}) is not available from this function (no step is ever pending)"
            ),
        )
    }
}

/// The status of an operation that returns only a status.
fn flatten(result: Op<Status>) -> Status {
    result.unwrap_or_else(|s| s)
}

/// Reads the Real `vr` of `model`, refusing a value that is not finite: one the equations
/// overflowed to (e.g. from states an importer set far outside the model's range) is not handed
/// out as a result.
fn finite_real<M: Fmi2Model>(model: &mut M, vr: u32) -> Result<f64, String> {
    let v = model.get_real(vr)?;
    if v.is_finite() {
        Ok(v)
    } else {
        Err(format!("its value {v} is not a finite number"))
    }
}
