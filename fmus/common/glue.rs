//! The FMI glue shared by the test-rig FMUs (piston pump, accumulator node, needle valve).
//!
//! [`RigFmu`] implements [`fmi2_cs::Fmi2Model`] once for any [`RigModel`]. Each FMU crate
//! includes this file as a module (`#[path = "../../common/glue.rs"]`), implements
//! [`RigModel`] for its pure model in a few lines (value-reference access through the code
//! that `fmi2-build` generates from its `modelDescription.xml`) and exports
//! `fmi2_cs::export_fmi2!(glue::RigFmu<Model>)`.
//!
//! Behaviour common to the three FMUs:
//!
//! * **Inputs over a step.** An input is held over a communication step, or follows a ramp
//!   when the importer gives its first time derivative with `fmi2SetRealInputDerivatives`
//!   (order 1 only; `canInterpolateInputs="true"`). Setting an input's value cancels its
//!   derivative. After a step every ramped input holds its end-of-step value and keeps its
//!   derivative, so the ramp continues unless the importer sets the input again (the PC
//!   valve FMU behaves the same way).
//! * **Outputs** (and calculated parameters) are recomputed from the state and the current
//!   inputs whenever they are read, so direct feedthrough acts at once. Before
//!   `fmi2ExitInitializationMode` they come from a provisional start from the values set so
//!   far; if that is impossible (invalid parameters) the read fails rather than report
//!   made-up values.
//! * **Failed steps.** The model advances a copy of itself; a step that cannot be computed
//!   returns `fmi2Discard` and leaves the instance exactly as before the call.
//! * **FMU state** is the model's plain data (JSON through serde), so a restored or
//!   deserialized state continues bit for bit.

#![forbid(unsafe_code)]

use fmi2_cs::{Causality, Ctx, Fmi2Model, ModelError, VarInfo};
use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};

/// Most inputs of one model that accept a first derivative.
pub const MAX_RAMPED: usize = 4;

/// The pure model behind one rig FMU, and the facts of its model description.
///
/// The model holds only its state; parameters and inputs live in [`RigModel::Vars`] (the
/// struct that `fmi2-build` generates accessors for) and are passed in.
pub trait RigModel: Clone + Send + Serialize + DeserializeOwned + 'static {
    /// All variables of the FMU: parameters, inputs, outputs.
    type Vars: Copy + Send + Serialize + DeserializeOwned + 'static;

    /// `modelIdentifier` (generated).
    const MODEL_IDENTIFIER: &'static str;
    /// `guid` (generated).
    const GUID: &'static str;
    /// The variable table (generated).
    const VARIABLES: &'static [VarInfo];
    /// `<LogCategories>` (generated).
    const LOG_CATEGORIES: &'static [&'static str];
    /// Value references of the inputs that accept a first derivative; the rates passed to
    /// [`RigModel::advance`] are in this order. At most [`MAX_RAMPED`].
    const RAMPED: &'static [u32];

    /// Every variable at its start value.
    fn start_values() -> Self::Vars;
    /// The Real variable `vr`, if there is one.
    fn get_real(vars: &Self::Vars, vr: u32) -> Option<f64>;
    /// Sets the Real variable `vr`; `false` if there is none.
    fn set_real(vars: &mut Self::Vars, vr: u32, value: f64) -> bool;
    /// The Boolean variable `vr`, if there is one.
    fn get_boolean(_vars: &Self::Vars, _vr: u32) -> Option<bool> {
        None
    }
    /// Sets the Boolean variable `vr`; `false` if there is none.
    fn set_boolean(_vars: &mut Self::Vars, _vr: u32, _value: bool) -> bool {
        false
    }
    /// Takes the importer's tolerance from `fmi2SetupExperiment` (default: not used).
    fn set_tolerance(_vars: &mut Self::Vars, _tolerance: f64) -> Result<(), String> {
        Ok(())
    }

    /// The initial state for the parameters and inputs in `vars`.
    fn start(vars: &Self::Vars) -> Result<Self, String>;
    /// Writes the outputs (and calculated parameters) for the current state and the inputs in
    /// `vars`.
    fn refresh(&self, vars: &mut Self::Vars) -> Result<(), String>;
    /// Advances the state by `h_s` seconds: the inputs start at their values in `vars` and
    /// change at `rates` (the first derivatives, in [`RigModel::RAMPED`] order, input unit
    /// per second). May leave `self` in any state on `Err` (the glue advances a copy).
    fn advance(&mut self, vars: &Self::Vars, rates: &[f64], h_s: f64) -> Result<(), String>;
    /// First time derivative of the output `vr` now (`fmi2GetRealOutputDerivatives`, order
    /// 1), with the inputs changing at `rates`; `None` if the model does not provide it.
    fn output_rate(&self, _vars: &Self::Vars, _rates: &[f64], _vr: u32) -> Option<f64> {
        None
    }
}

/// One FMU instance of a rig model.
#[derive(Clone)]
pub struct RigFmu<M: RigModel> {
    /// Parameters, inputs and the last computed outputs.
    vars: M::Vars,
    /// The simulation, from `fmi2ExitInitializationMode` on.
    sim: Option<M>,
    /// First derivatives of the inputs in [`RigModel::RAMPED`] order.
    rates: [f64; MAX_RAMPED],
}

/// What goes into serialized FMU state bytes (`V`, `M` owned to read, borrowed to write).
#[derive(Serialize, Deserialize)]
struct Saved<V, M> {
    vars: V,
    sim: Option<M>,
    rates: [f64; MAX_RAMPED],
}

impl<M: RigModel> RigFmu<M> {
    /// Index of `vr` in the ramped inputs.
    fn ramp_index(vr: u32) -> Option<usize> {
        M::RAMPED.iter().position(|&r| r == vr)
    }

    /// Whether reading `vr` needs fresh outputs (outputs and calculated parameters).
    fn is_computed(vr: u32) -> bool {
        M::VARIABLES.iter().any(|v| {
            v.vr == vr
                && matches!(
                    v.causality,
                    Causality::Output | Causality::CalculatedParameter
                )
        })
    }

    /// Recomputes the outputs from the simulation, or from a provisional start before it
    /// exists.
    fn refresh(&mut self) -> Result<(), String> {
        match &self.sim {
            Some(sim) => sim.refresh(&mut self.vars),
            None => M::start(&self.vars)?.refresh(&mut self.vars),
        }
    }

    fn unknown(vr: u32, what: &str) -> String {
        format!(
            "value reference {vr} is not a {what} of {}",
            M::MODEL_IDENTIFIER
        )
    }
}

impl<M: RigModel> Fmi2Model for RigFmu<M> {
    const MODEL_IDENTIFIER: &'static str = M::MODEL_IDENTIFIER;
    const GUID: &'static str = M::GUID;
    const VARIABLES: &'static [VarInfo] = M::VARIABLES;
    const LOG_CATEGORIES: &'static [&'static str] = M::LOG_CATEGORIES;

    fn instantiate(_resource_location: Option<&str>) -> Result<Self, String> {
        if M::RAMPED.len() > MAX_RAMPED {
            return Err(format!(
                "{} declares {} ramped inputs, more than {MAX_RAMPED}",
                M::MODEL_IDENTIFIER,
                M::RAMPED.len()
            ));
        }
        Ok(Self {
            vars: M::start_values(),
            sim: None,
            rates: [0.0; MAX_RAMPED],
        })
    }

    fn get_real(&mut self, vr: u32) -> Result<f64, String> {
        if Self::is_computed(vr) {
            self.refresh()?;
        }
        M::get_real(&self.vars, vr).ok_or_else(|| Self::unknown(vr, "Real"))
    }

    fn set_real(&mut self, vr: u32, value: f64) -> Result<(), String> {
        if !M::set_real(&mut self.vars, vr, value) {
            return Err(Self::unknown(vr, "settable Real"));
        }
        if let Some(i) = Self::ramp_index(vr) {
            self.rates[i] = 0.0;
        }
        Ok(())
    }

    fn get_boolean(&mut self, vr: u32) -> Result<bool, String> {
        M::get_boolean(&self.vars, vr).ok_or_else(|| Self::unknown(vr, "Boolean"))
    }

    fn set_boolean(&mut self, vr: u32, value: bool) -> Result<(), String> {
        if M::set_boolean(&mut self.vars, vr, value) {
            Ok(())
        } else {
            Err(Self::unknown(vr, "settable Boolean"))
        }
    }

    fn setup_experiment(
        &mut self,
        tolerance: Option<f64>,
        _start_time: f64,
        _stop_time: Option<f64>,
    ) -> Result<(), String> {
        match tolerance {
            Some(tol) => M::set_tolerance(&mut self.vars, tol),
            None => Ok(()),
        }
    }

    fn enter_initialization(&mut self, _ctx: &mut Ctx<'_>) -> Result<(), ModelError> {
        Ok(())
    }

    fn exit_initialization(&mut self, _ctx: &mut Ctx<'_>) -> Result<(), ModelError> {
        let sim = M::start(&self.vars).map_err(ModelError::error)?;
        sim.refresh(&mut self.vars).map_err(ModelError::error)?;
        self.sim = Some(sim);
        Ok(())
    }

    fn do_step(&mut self, t: f64, h: f64, _ctx: &mut Ctx<'_>) -> Result<(), ModelError> {
        let sim = self
            .sim
            .as_ref()
            .ok_or_else(|| ModelError::error("the model is not initialized"))?;
        let n = M::RAMPED.len();
        let mut next = sim.clone();
        next.advance(&self.vars, &self.rates[..n], h).map_err(|e| {
            ModelError::discard(format!(
                "step from t = {t} s with h = {h} s: {e}; the state is as before the step"
            ))
        })?;
        // The ramped inputs move to their end-of-step values (their rates stay).
        let mut vars = self.vars;
        for (&vr, &rate) in M::RAMPED.iter().zip(&self.rates) {
            if rate != 0.0 {
                let value = M::get_real(&vars, vr).unwrap_or_default() + rate * h;
                M::set_real(&mut vars, vr, value);
            }
        }
        next.refresh(&mut vars).map_err(|e| {
            ModelError::discard(format!(
                "outputs after the step from t = {t} s with h = {h} s: {e}; the state is as before the step"
            ))
        })?;
        self.vars = vars;
        self.sim = Some(next);
        Ok(())
    }

    fn set_real_input_derivative(&mut self, vr: u32, order: i32, value: f64) -> Result<(), String> {
        let i = Self::ramp_index(vr).ok_or_else(|| {
            format!("value reference {vr} is not an input that accepts a derivative")
        })?;
        if order != 1 {
            return Err(format!(
                "input derivative order {order} is not supported (only 1: inputs are ramps)"
            ));
        }
        self.rates[i] = value;
        Ok(())
    }

    fn get_real_output_derivative(&mut self, vr: u32, order: i32) -> Result<f64, String> {
        if order != 1 {
            return Err(format!(
                "output derivative order {order} is not provided (only 1)"
            ));
        }
        let sim = self
            .sim
            .as_ref()
            .ok_or("output derivatives need an initialized model")?;
        sim.output_rate(&self.vars, &self.rates[..M::RAMPED.len()], vr)
            .ok_or_else(|| format!("no derivative of value reference {vr} is provided"))
    }

    fn serialize_state(&self) -> Vec<u8> {
        let saved = Saved {
            vars: &self.vars,
            sim: self.sim.as_ref(),
            rates: self.rates,
        };
        serde_json::to_vec(&saved).expect("plain data serializes")
    }

    fn deserialize_state(&self, bytes: &[u8]) -> Result<Self, String> {
        let s: Saved<M::Vars, M> = serde_json::from_slice(bytes)
            .map_err(|e| format!("{} state bytes: {e}", M::MODEL_IDENTIFIER))?;
        Ok(Self {
            vars: s.vars,
            sim: s.sim,
            rates: s.rates,
        })
    }
}
