//! The trait an FMU's model implements; the layer does everything else.

use crate::logging::Ctx;
use crate::status::Status;
use crate::variables::VarInfo;

/// How bad a failure of the model is, for [`ModelError`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ErrorStatus {
    /// `fmi2Discard`: the step was not done, the model is exactly as before the call (it may be
    /// retried, e.g. with a smaller step after restoring an FMU state). Only meaningful from
    /// [`Fmi2Model::do_step`]; from the initialization functions it is treated as `Error`.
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

/// A Co-Simulation model behind the generic FMI 2.0 layer.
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
    /// finite and not before `start_time`).
    fn setup_experiment(
        &mut self,
        tolerance: Option<f64>,
        start_time: f64,
        stop_time: Option<f64>,
    ) -> Result<(), String>;

    /// Called by `fmi2EnterInitializationMode`, after which all variables may be read.
    fn enter_initialization(&mut self, ctx: &mut Ctx<'_>) -> Result<(), ModelError>;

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
}
