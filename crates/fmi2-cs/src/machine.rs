//! The FMI 2.0 Co-Simulation state machine: states, and in which states each function may be
//! called (the state table of section 4.2.4 of the FMI 2.0 standard).
//!
//! `stepInProgress` and `stepCanceled` do not exist here: every `fmi2DoStep` runs
//! synchronously, so no step is ever in progress when a function is called and there is
//! nothing `fmi2CancelStep` could cancel.

/// State of an instance.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum MachineState {
    /// After `fmi2Instantiate` or `fmi2Reset`: parameters and inputs may be set.
    Instantiated,
    /// Between `fmi2EnterInitializationMode` and `fmi2ExitInitializationMode`.
    InitializationMode,
    /// Ready for `fmi2DoStep` (after initialization or a successful step).
    StepComplete,
    /// After a step returned `fmi2Discard`: values may be read, the state restored, or the
    /// instance terminated, reset or freed.
    StepFailed,
    /// After `fmi2Terminate`.
    Terminated,
    /// After any call returned `fmi2Error`: only reading values, restoring an FMU state,
    /// `fmi2Reset` and `fmi2FreeInstance` remain.
    Error,
    /// After any call returned `fmi2Fatal` (or a panic): only `fmi2FreeInstance` remains.
    Fatal,
}

impl MachineState {
    /// The name the standard uses, e.g. `stepComplete`.
    pub const fn name(self) -> &'static str {
        match self {
            MachineState::Instantiated => "instantiated",
            MachineState::InitializationMode => "initializationMode",
            MachineState::StepComplete => "stepComplete",
            MachineState::StepFailed => "stepFailed",
            MachineState::Terminated => "terminated",
            MachineState::Error => "error",
            MachineState::Fatal => "fatal",
        }
    }

    /// All states, in the order of their codes.
    pub const ALL: [MachineState; 7] = [
        MachineState::Instantiated,
        MachineState::InitializationMode,
        MachineState::StepComplete,
        MachineState::StepFailed,
        MachineState::Terminated,
        MachineState::Error,
        MachineState::Fatal,
    ];

    /// Code of the state in serialized FMU states.
    pub(crate) const fn code(self) -> u8 {
        self as u8
    }

    /// State of a code, `None` if there is no such code.
    pub(crate) fn from_code(code: u8) -> Option<MachineState> {
        MachineState::ALL.get(code as usize).copied()
    }

    const fn bit(self) -> u8 {
        1 << (self as u8)
    }
}

/// A set of states.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct States(u8);

impl States {
    const fn of(states: &[MachineState]) -> States {
        let mut bits = 0;
        let mut i = 0;
        while i < states.len() {
            bits |= states[i].bit();
            i += 1;
        }
        States(bits)
    }

    /// Whether `state` is in the set.
    pub(crate) const fn contains(self, state: MachineState) -> bool {
        self.0 & state.bit() != 0
    }

    /// Names of the states in the set, e.g. `instantiated, initializationMode`.
    pub(crate) fn names(self) -> String {
        let names: Vec<&str> = MachineState::ALL
            .iter()
            .filter(|s| self.contains(**s))
            .map(|s| s.name())
            .collect();
        if names.is_empty() {
            "none".to_owned()
        } else {
            names.join(", ")
        }
    }
}

/// An FMI function: its C name and the states in which it may be called.
#[derive(Debug, Clone, Copy)]
pub(crate) struct FnRule {
    /// C name, e.g. `fmi2DoStep`; prefixes every message of the call.
    pub(crate) name: &'static str,
    /// States in which the call is allowed.
    pub(crate) allowed: States,
}

use MachineState::{
    Error as Err_, Fatal, InitializationMode as Init, Instantiated as Inst, StepComplete as Done,
    StepFailed as Failed, Terminated as Term,
};

const ALL_BUT_FATAL: States = States::of(&[Inst, Init, Done, Failed, Term, Err_]);
const EVERY: States = States::of(&[Inst, Init, Done, Failed, Term, Err_, Fatal]);
const READABLE: States = States::of(&[Inst, Init, Done, Failed, Term, Err_]);
const SETTABLE: States = States::of(&[Inst, Init, Done]);
const STATUS: States = States::of(&[Done, Failed, Term]);

const fn rule(name: &'static str, allowed: States) -> FnRule {
    FnRule { name, allowed }
}

/// `fmi2Instantiate` (no instance yet; used for message prefixes only).
pub(crate) const INSTANTIATE: FnRule = rule("fmi2Instantiate", States::of(&[]));
/// `fmi2FreeInstance`: in every state, also `fatal` (freeing is always safe here).
pub(crate) const FREE_INSTANCE: FnRule = rule("fmi2FreeInstance", EVERY);
/// `fmi2SetDebugLogging`.
pub(crate) const SET_DEBUG_LOGGING: FnRule = rule("fmi2SetDebugLogging", ALL_BUT_FATAL);
/// `fmi2SetupExperiment`.
pub(crate) const SETUP_EXPERIMENT: FnRule = rule("fmi2SetupExperiment", States::of(&[Inst]));
/// `fmi2EnterInitializationMode`.
pub(crate) const ENTER_INITIALIZATION_MODE: FnRule =
    rule("fmi2EnterInitializationMode", States::of(&[Inst]));
/// `fmi2ExitInitializationMode`.
pub(crate) const EXIT_INITIALIZATION_MODE: FnRule =
    rule("fmi2ExitInitializationMode", States::of(&[Init]));
/// `fmi2Terminate`.
pub(crate) const TERMINATE: FnRule = rule("fmi2Terminate", States::of(&[Done, Failed]));
/// `fmi2Reset`.
pub(crate) const RESET: FnRule = rule("fmi2Reset", ALL_BUT_FATAL);
/// `fmi2GetReal` (variable rules in `checks`).
pub(crate) const GET_REAL: FnRule = rule("fmi2GetReal", READABLE);
/// `fmi2GetInteger`.
pub(crate) const GET_INTEGER: FnRule = rule("fmi2GetInteger", READABLE);
/// `fmi2GetBoolean`.
pub(crate) const GET_BOOLEAN: FnRule = rule("fmi2GetBoolean", READABLE);
/// `fmi2GetString`.
pub(crate) const GET_STRING: FnRule = rule("fmi2GetString", READABLE);
/// `fmi2SetReal` (variable rules in `checks`).
pub(crate) const SET_REAL: FnRule = rule("fmi2SetReal", SETTABLE);
/// `fmi2SetInteger`.
pub(crate) const SET_INTEGER: FnRule = rule("fmi2SetInteger", SETTABLE);
/// `fmi2SetBoolean`.
pub(crate) const SET_BOOLEAN: FnRule = rule("fmi2SetBoolean", SETTABLE);
/// `fmi2SetString`.
pub(crate) const SET_STRING: FnRule = rule("fmi2SetString", SETTABLE);
/// `fmi2GetFMUstate`.
pub(crate) const GET_FMU_STATE: FnRule = rule("fmi2GetFMUstate", ALL_BUT_FATAL);
/// `fmi2SetFMUstate`.
pub(crate) const SET_FMU_STATE: FnRule = rule("fmi2SetFMUstate", ALL_BUT_FATAL);
/// `fmi2FreeFMUstate`: in every state, also `fatal` (freeing memory is always safe).
pub(crate) const FREE_FMU_STATE: FnRule = rule("fmi2FreeFMUstate", EVERY);
/// `fmi2SerializedFMUstateSize`.
pub(crate) const SERIALIZED_FMU_STATE_SIZE: FnRule =
    rule("fmi2SerializedFMUstateSize", ALL_BUT_FATAL);
/// `fmi2SerializeFMUstate`.
pub(crate) const SERIALIZE_FMU_STATE: FnRule = rule("fmi2SerializeFMUstate", ALL_BUT_FATAL);
/// `fmi2DeSerializeFMUstate`.
pub(crate) const DESERIALIZE_FMU_STATE: FnRule = rule("fmi2DeSerializeFMUstate", ALL_BUT_FATAL);
/// `fmi2GetDirectionalDerivative`: the standard's states less `error` (an errored model's
/// values are not worth differentiating).
pub(crate) const GET_DIRECTIONAL_DERIVATIVE: FnRule = rule(
    "fmi2GetDirectionalDerivative",
    States::of(&[Init, Done, Failed, Term]),
);
/// `fmi2SetRealInputDerivatives`.
pub(crate) const SET_REAL_INPUT_DERIVATIVES: FnRule = rule("fmi2SetRealInputDerivatives", SETTABLE);
/// `fmi2GetRealOutputDerivatives`.
pub(crate) const GET_REAL_OUTPUT_DERIVATIVES: FnRule = rule(
    "fmi2GetRealOutputDerivatives",
    States::of(&[Done, Failed, Term, Err_]),
);
/// `fmi2DoStep`.
pub(crate) const DO_STEP: FnRule = rule("fmi2DoStep", States::of(&[Done]));
/// `fmi2CancelStep`: never allowed, there is never a step in progress.
pub(crate) const CANCEL_STEP: FnRule = rule("fmi2CancelStep", States::of(&[]));
/// `fmi2GetStatus`.
pub(crate) const GET_STATUS: FnRule = rule("fmi2GetStatus", STATUS);
/// `fmi2GetRealStatus`.
pub(crate) const GET_REAL_STATUS: FnRule = rule("fmi2GetRealStatus", STATUS);
/// `fmi2GetIntegerStatus`.
pub(crate) const GET_INTEGER_STATUS: FnRule = rule("fmi2GetIntegerStatus", STATUS);
/// `fmi2GetBooleanStatus`.
pub(crate) const GET_BOOLEAN_STATUS: FnRule = rule("fmi2GetBooleanStatus", STATUS);
/// `fmi2GetStringStatus`.
pub(crate) const GET_STRING_STATUS: FnRule = rule("fmi2GetStringStatus", STATUS);

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn codes_roundtrip() {
        for s in MachineState::ALL {
            assert_eq!(MachineState::from_code(s.code()), Some(s));
        }
        assert_eq!(MachineState::from_code(7), None);
    }

    #[test]
    fn table_spot_checks() {
        assert!(DO_STEP.allowed.contains(MachineState::StepComplete));
        assert!(!DO_STEP.allowed.contains(MachineState::StepFailed));
        assert!(!SET_REAL.allowed.contains(MachineState::Terminated));
        assert!(RESET.allowed.contains(MachineState::Error));
        assert!(!RESET.allowed.contains(MachineState::Fatal));
        assert!(FREE_INSTANCE.allowed.contains(MachineState::Fatal));
        assert_eq!(CANCEL_STEP.allowed.names(), "none");
        assert_eq!(TERMINATE.allowed.names(), "stepComplete, stepFailed");
    }
}
