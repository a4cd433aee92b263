//! The trait an FMU's model implements; the layer does everything else.

use crate::logging::Ctx;
use crate::status::Status;
use crate::variables::VarInfo;

/// Which interface the importer instantiated (`fmuType` of `fmi2Instantiate`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FmuType {
    /// `fmi2ModelExchange`: the importer integrates the continuous states itself.
    ModelExchange,
    /// `fmi2CoSimulation`: the FMU advances itself with `fmi2DoStep`.
    CoSimulation,
}

impl FmuType {
    /// The name of the interface in messages, e.g. `Model Exchange`.
    pub const fn name(self) -> &'static str {
        match self {
            FmuType::ModelExchange => "Model Exchange",
            FmuType::CoSimulation => "Co-Simulation",
        }
    }

    /// The C enumerator name, e.g. `fmi2ModelExchange`.
    pub const fn c_name(self) -> &'static str {
        match self {
            FmuType::ModelExchange => "fmi2ModelExchange",
            FmuType::CoSimulation => "fmi2CoSimulation",
        }
    }
}

/// What `fmi2NewDiscreteStates` reports: `fmi2EventInfo` without the C Boolean/Real plumbing
/// (`next_event_time` is `nextEventTimeDefined` and `nextEventTime` in one).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct EventInfo {
    /// `newDiscreteStatesNeeded`: the event iteration has not converged; the importer calls
    /// `fmi2NewDiscreteStates` again (after updating inputs).
    pub new_discrete_states_needed: bool,
    /// `terminateSimulation`: the model asks to end the simulation (the reason is logged by
    /// the model).
    pub terminate_simulation: bool,
    /// `nominalsOfContinuousStatesChanged`: `fmi2GetNominalsOfContinuousStates` gives new
    /// values.
    pub nominals_of_continuous_states_changed: bool,
    /// `valuesOfContinuousStatesChanged`: the discrete update changed the continuous states
    /// (e.g. an impact); the importer reads them again with `fmi2GetContinuousStates`. Must be
    /// false when no state changed, else the importer may loop.
    pub values_of_continuous_states_changed: bool,
    /// The next time event, in s (`nextEventTimeDefined = fmi2True`), or `None`. The layer
    /// refuses a time that is not finite or before the current time.
    pub next_event_time: Option<f64>,
}

/// How bad a failure of the model is, for [`ModelError`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ErrorStatus {
    /// `fmi2Discard`: the step was not done, the model is exactly as before the call (it may be
    /// retried, e.g. with a smaller step after restoring an FMU state). Only meaningful from
    /// [`Fmi2Model::do_step`] and, in Model Exchange, from [`Fmi2Model::set_continuous_states`],
    /// [`Fmi2Model::get_derivatives`], [`Fmi2Model::get_event_indicators`] and
    /// [`Fmi2Model::get_continuous_states`] (the importer may retry with a smaller step); from
    /// the other functions it is treated as `Error`.
    Discard,
    /// `fmi2Error`: the instance cannot go on (it may be reset, restored or freed).
    Error,
    /// `fmi2Fatal`: the model is corrupted; the instance may only be freed.
    Fatal,
}

impl ErrorStatus {
    /// The matching [`Status`].
    pub const fn status(self) -> Status {
        match self {
            ErrorStatus::Discard => Status::Discard,
            ErrorStatus::Error => Status::Error,
            ErrorStatus::Fatal => Status::Fatal,
        }
    }
}

/// A failure reported by the model: a status and a message that the layer logs (prefixed with
/// the FMI function name) before returning the status to the importer.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ModelError {
    /// How bad it is.
    pub status: ErrorStatus,
    /// What happened, for the log (e.g. `Newton iteration did not converge at t = 1.5`).
    pub message: String,
}

impl ModelError {
    /// A discarded step (the model guarantees that its state is as before the step).
    pub fn discard(message: impl Into<String>) -> Self {
        ModelError {
            status: ErrorStatus::Discard,
            message: message.into(),
        }
    }

    /// An error: the instance goes to the `error` state.
    pub fn error(message: impl Into<String>) -> Self {
        ModelError {
            status: ErrorStatus::Error,
            message: message.into(),
        }
    }

    /// A fatal error: the instance goes to the `fatal` state.
    pub fn fatal(message: impl Into<String>) -> Self {
        ModelError {
            status: ErrorStatus::Fatal,
            message: message.into(),
        }
    }
}

impl std::fmt::Display for ModelError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}: {}", self.status.status(), self.message)
    }
}

impl std::error::Error for ModelError {}

/// A Co-Simulation and/or Model Exchange model behind the generic FMI 2.0 layer.
///
/// The layer checks everything before it calls the model: the FMI state machine, NULL pointers,
/// that a value reference exists and has the right base type, that the causality and
/// variability allow the call in the current state, that a Real is finite and that a Real or
/// Integer is inside the declared `[min, max]`. The model only computes.
///
/// An FMU crate implements this trait and invokes [`export_fmi2!`](crate::export_fmi2) once.
///
/// `Clone` is used for FMU states (`fmi2GetFMUstate` stores a clone) and for directional
/// derivatives (which perturb a clone); a clone must therefore carry the complete state, so
/// that a restored clone continues bit for bit as the original would. `Send` lets an importer
/// move an instance between threads; there must be no state shared between instances.
///
/// A panic in any method is caught by the layer: the call returns `fmi2Fatal` and the instance
/// is marked fatal (FMU crates must keep the default `panic = "unwind"`).
///
/// # Model Exchange
///
/// A model that sets [`Fmi2Model::MODEL_EXCHANGE`] implements the methods from
/// [`Fmi2Model::set_time`] on. The layer enforces the Model Exchange state machine and checks
/// the arguments before calling them: array lengths equal [`Fmi2Model::N_STATES`] or
/// [`Fmi2Model::N_EVENT_INDICATORS`], state values finite, time finite and not before the last
/// completed integrator step or event. Their defaults refuse (`fmi2Error`), which is right for
/// a Co-Simulation-only model: the layer never calls them on a Co-Simulation instance.
pub trait Fmi2Model: Clone + Send + 'static {
    /// `modelIdentifier` of the model description (also the name of the shared library).
    const MODEL_IDENTIFIER: &'static str;

    /// `guid` of the model description; `fmi2Instantiate` refuses any other GUID.
    const GUID: &'static str;

    /// All scalar variables of the model description, ideally sorted by value reference.
    ///
    /// Unsorted or sparse value references are handled (the layer builds its own index per
    /// base type). Several entries with the same base type and value reference are aliases: the
    /// first one decides the access rules and names the variable in messages.
    /// `fmi2Instantiate` refuses a table with `min > max`, a NaN bound or a Real `nominal` that
    /// is not finite and positive (the log says which variable).
    const VARIABLES: &'static [VarInfo];

    /// Log categories of the model, as declared in `<LogCategories>` of the model description.
    ///
    /// The layer always knows `logStatusWarning`, `logStatusError`, `logStatusFatal` and
    /// `logAll` (see [`crate::logging::STANDARD_CATEGORIES`]); listing them here again is
    /// allowed. The XML must declare the union of both lists
    /// ([`crate::logging::all_categories`]).
    const LOG_CATEGORIES: &'static [&'static str];

    /// Creates a model with the start values of all variables (called by `fmi2Instantiate` and
    /// again by `fmi2Reset`).
    ///
    /// `resource_location` is the importer's `fmuResourceLocation` as given: `None` when the
    /// importer passed NULL, otherwise usually a `file:` URI (`file:///C:/x/resources`,
    /// `file:/home/x/resources`). [`crate::resource_path`] turns it into a path. An `Err` makes
    /// `fmi2Instantiate` return NULL (and `fmi2Reset` return `fmi2Error`) with the message
    /// logged.
    fn instantiate(resource_location: Option<&str>) -> Result<Self, String>;

    /// Value of the Real variable `vr` (already checked to be a declared Real that may be read
    /// in the current state). `&mut self` allows refreshing outputs lazily after inputs were
    /// set. An `Err` (e.g. outputs that cannot be computed from the parameters set so far)
    /// makes the call return `fmi2Error` with the message logged: never a made-up value.
    fn get_real(&mut self, vr: u32) -> Result<f64, String>;

    /// Sets the Real variable `vr`; `value` is already checked to be finite and within the
    /// declared `[min, max]`, and the state machine allows setting this variable now. An `Err`
    /// makes the call return `fmi2Error` with the message logged.
    fn set_real(&mut self, vr: u32, value: f64) -> Result<(), String>;

    /// Value of the Integer variable `vr` (checked like [`Fmi2Model::get_real`]).
    ///
    /// The default refuses (the call returns `fmi2Error`): a model that declares Integer
    /// variables must implement it.
    fn get_integer(&mut self, vr: u32) -> Result<i32, String> {
        Err(format!(
            "the model declares Integer variable {vr} but does not implement get_integer"
        ))
    }

    /// Sets the Integer variable `vr` (checked to be within `[min, max]`). The default refuses.
    fn set_integer(&mut self, vr: u32, value: i32) -> Result<(), String> {
        Err(format!(
            "the model does not implement set_integer (vr {vr}, value {value})"
        ))
    }

    /// Value of the Boolean variable `vr`. The default refuses, like
    /// [`Fmi2Model::get_integer`].
    fn get_boolean(&mut self, vr: u32) -> Result<bool, String> {
        Err(format!(
            "the model declares Boolean variable {vr} but does not implement get_boolean"
        ))
    }

    /// Sets the Boolean variable `vr`. The default refuses.
    fn set_boolean(&mut self, vr: u32, value: bool) -> Result<(), String> {
        Err(format!(
            "the model does not implement set_boolean (vr {vr}, value {value})"
        ))
    }

    /// Value of the String variable `vr`. The default refuses, like
    /// [`Fmi2Model::get_integer`]. A NUL character inside the string is replaced by U+FFFD
    /// when it is handed to C.
    fn get_string(&mut self, vr: u32) -> Result<String, String> {
        Err(format!(
            "the model declares String variable {vr} but does not implement get_string"
        ))
    }

    /// Sets the String variable `vr` (the layer checked that the C string is non-NULL and
    /// UTF-8). The default refuses.
    fn set_string(&mut self, vr: u32, value: &str) -> Result<(), String> {
        Err(format!(
            "the model does not implement set_string (vr {vr}, value {value:?})"
        ))
    }

    /// Called by `fmi2SetupExperiment` (state `instantiated`). `tolerance` is `Some` when the
    /// importer defined one (checked finite and positive), `stop_time` likewise (checked
    /// finite and not before `start_time`). By default the model takes no note of them.
    fn setup_experiment(
        &mut self,
        _tolerance: Option<f64>,
        _start_time: f64,
        _stop_time: Option<f64>,
    ) -> Result<(), String> {
        Ok(())
    }

    /// Called by `fmi2EnterInitializationMode`, after which all variables may be read. By
    /// default nothing happens.
    fn enter_initialization(&mut self, _ctx: &mut Ctx<'_>) -> Result<(), ModelError> {
        Ok(())
    }

    /// Called by `fmi2ExitInitializationMode`: e.g. computes the initial (steady) state from
    /// the parameters and inputs set so far.
    fn exit_initialization(&mut self, ctx: &mut Ctx<'_>) -> Result<(), ModelError>;

    /// Advances the model from `t` to `t + h` (called by `fmi2DoStep`; `t` is the importer's
    /// `currentCommunicationPoint`, checked to match the instance time, `h` is finite and
    /// positive).
    ///
    /// On `Err` with [`ErrorStatus::Discard`] the model guarantees that its state is exactly as
    /// before the call; the instance then goes to `stepFailed` at time `t`.
    fn do_step(&mut self, t: f64, h: f64, ctx: &mut Ctx<'_>) -> Result<(), ModelError>;

    /// `fmi2SetRealInputDerivatives`: the `order`-th time derivative (`order >= 1`) of the Real
    /// input `vr` (checked to be an input, `value` finite). The default refuses, which is right
    /// for `canInterpolateInputs="false"`.
    fn set_real_input_derivative(&mut self, vr: u32, order: i32, value: f64) -> Result<(), String> {
        Err(format!(
            "the model does not interpolate inputs (vr {vr}, order {order}, value {value})"
        ))
    }

    /// `fmi2GetRealOutputDerivatives`: the `order`-th time derivative (`order >= 1`) of the
    /// Real output `vr` at the current time. The default refuses, which is right for
    /// `maxOutputDerivativeOrder="0"`.
    fn get_real_output_derivative(&mut self, vr: u32, order: i32) -> Result<f64, String> {
        Err(format!(
            "the model provides no output derivatives (vr {vr}, order {order})"
        ))
    }

    /// The model's part of a serialized FMU state (the layer adds header, time, state machine
    /// and integrity check around it). Must contain everything that
    /// [`Fmi2Model::deserialize_state`] needs to continue bit for bit.
    fn serialize_state(&self) -> Vec<u8>;

    /// Rebuilds a model from bytes made by [`Fmi2Model::serialize_state`] (already checked by
    /// the layer for integrity, model identifier, GUID and format version). `self` is the
    /// current instance, for configuration that is not serialized. An `Err` makes
    /// `fmi2DeSerializeFMUstate` return `fmi2Error`, nothing changed.
    fn deserialize_state(&self, bytes: &[u8]) -> Result<Self, String>;

    /// Called by `fmi2Terminate`.
    fn terminate(&mut self) {}

    // ---------------------------------------------------------------------------------------
    // Model Exchange

    /// Whether `fmi2Instantiate` accepts `fmi2ModelExchange` (the model description must then
    /// have a `<ModelExchange>` element).
    const MODEL_EXCHANGE: bool = false;

    /// Whether `fmi2Instantiate` accepts `fmi2CoSimulation` (the model description must then
    /// have a `<CoSimulation>` element).
    const CO_SIMULATION: bool = true;

    /// Number of continuous states `nx` (`numberOfContinuousStates` is the length of
    /// `<Derivatives>` in the model description).
    const N_STATES: usize = 0;

    /// Number of event indicators `nz` (`numberOfEventIndicators` of the model description).
    const N_EVENT_INDICATORS: usize = 0;

    /// Called once right after [`Fmi2Model::instantiate`] (by `fmi2Instantiate`, and by
    /// `fmi2Reset` after it instantiated anew) with the interface the importer chose.
    fn fmu_type(&mut self, _ty: FmuType) {}

    /// `fmi2SetTime`: the independent variable, in s (checked finite and not before the last
    /// completed integrator step or event).
    fn set_time(&mut self, _t: f64) -> Result<(), ModelError> {
        Err(not_model_exchange("set_time"))
    }

    /// `fmi2SetContinuousStates`: `x.len() == N_STATES`, every value finite (checked by the
    /// layer), only in continuousTimeMode.
    fn set_continuous_states(&mut self, _x: &[f64]) -> Result<(), ModelError> {
        Err(not_model_exchange("set_continuous_states"))
    }

    /// `fmi2GetContinuousStates`: writes the `N_STATES` state values into `x`.
    fn get_continuous_states(&mut self, _x: &mut [f64]) -> Result<(), ModelError> {
        Err(not_model_exchange("get_continuous_states"))
    }

    /// `fmi2GetDerivatives`: writes the `N_STATES` state derivatives at the current time,
    /// states and inputs into `dx` (the layer refuses non-finite values).
    fn get_derivatives(&mut self, _dx: &mut [f64]) -> Result<(), ModelError> {
        Err(not_model_exchange("get_derivatives"))
    }

    /// `fmi2GetEventIndicators`: writes the `N_EVENT_INDICATORS` event indicators into `z`
    /// (an event is a sign change of one of them; the layer refuses non-finite values).
    fn get_event_indicators(&mut self, _z: &mut [f64]) -> Result<(), ModelError> {
        Err(not_model_exchange("get_event_indicators"))
    }

    /// `fmi2GetNominalsOfContinuousStates`: writes the `N_STATES` nominal magnitudes of the
    /// states, in their units (importers scale absolute tolerances with them; the layer
    /// refuses values that are not finite and positive).
    fn get_nominals_of_continuous_states(&mut self, _n: &mut [f64]) -> Result<(), ModelError> {
        Err(not_model_exchange("get_nominals_of_continuous_states"))
    }

    /// `fmi2EnterEventMode` (from continuousTimeMode, or again in eventMode).
    fn enter_event_mode(&mut self, _ctx: &mut Ctx<'_>) -> Result<(), ModelError> {
        Err(not_model_exchange("enter_event_mode"))
    }

    /// `fmi2NewDiscreteStates`: one step of the event iteration in eventMode (also the first
    /// one after `fmi2ExitInitializationMode`).
    fn new_discrete_states(&mut self, _ctx: &mut Ctx<'_>) -> Result<EventInfo, ModelError> {
        Err(not_model_exchange("new_discrete_states"))
    }

    /// `fmi2EnterContinuousTimeMode`: the event iteration has converged.
    fn enter_continuous_time_mode(&mut self, _ctx: &mut Ctx<'_>) -> Result<(), ModelError> {
        Err(not_model_exchange("enter_continuous_time_mode"))
    }

    /// `fmi2CompletedIntegratorStep`: returns `enterEventMode` (a step event: the importer must
    /// call `fmi2EnterEventMode` now). `terminateSimulation` is false unless `Err`.
    /// `no_set_fmu_state_prior` is the importer's `noSetFMUStatePriorToCurrentPoint`.
    fn completed_integrator_step(
        &mut self,
        _no_set_fmu_state_prior: bool,
        _ctx: &mut Ctx<'_>,
    ) -> Result<bool, ModelError> {
        Err(not_model_exchange("completed_integrator_step"))
    }

    /// An exact `fmi2GetDirectionalDerivative` if the model has one: `dv_unknown = J *
    /// dv_known` with `J[i][j] = d unknowns[i] / d knowns[j]` (value references of Real
    /// variables; in Model Exchange the knowns may be states and the unknowns derivatives).
    /// `None` makes the layer use finite differences (see [`crate::directional`]); `Some(Err)`
    /// makes the call return `fmi2Error` with the message logged.
    fn exact_directional_derivative(
        &mut self,
        _unknowns: &[u32],
        _knowns: &[u32],
        _dv_known: &[f64],
        _dv_unknown: &mut [f64],
    ) -> Option<Result<(), String>> {
        None
    }
}

/// The error of the default Model Exchange methods.
fn not_model_exchange(method: &str) -> ModelError {
    ModelError::error(format!(
        "the model does not implement Model Exchange (Fmi2Model::{method})"
    ))
}
