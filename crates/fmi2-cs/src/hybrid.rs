//! Every FMU of the workspace through one implementation: [`Fmi2Model`] for a
//! [`Simulation`] of any [`HybridModel`]. Model Exchange forwards to the simulation's
//! operations; Co-Simulation is its step on `stiff-ode`. An FMU crate exports
//! `fmi2_cs::export_fmi2!(hybrid_model::Simulation<Model, N>)` and contains only its model.

use hybrid_model::{HybridModel, Simulation, StepError};

use crate::logging::Ctx;
use crate::model::{EventInfo, Fmi2Model, ModelError};
use crate::status::Status;
use crate::variables::VarInfo;

/// Log category for mode switches, if the model declares it.
const LOG_EVENTS: &str = "logEvents";
/// Log category for integrator statistics, if the model declares it.
const LOG_SOLVER: &str = "logSolver";

fn declares<M: HybridModel<N>, const N: usize>(category: &str) -> bool {
    M::DESCRIPTION.log_categories.contains(&category)
}

/// Logs the mode switches of the last step or event update.
fn log_switches<M: HybridModel<N>, const N: usize>(sim: &Simulation<M, N>, ctx: &mut Ctx<'_>) {
    if !declares::<M, N>(LOG_EVENTS) || !ctx.log_enabled(Status::Ok, LOG_EVENTS) {
        return;
    }
    let switches = sim.last_switches();
    for s in switches.iter() {
        ctx.log(
            Status::Ok,
            LOG_EVENTS,
            &format!("t = {} s: {:?} -> {:?}", s.t, s.from, s.to),
        );
    }
    if switches.count() > hybrid_model::MAX_LOGGED_SWITCHES {
        ctx.log(
            Status::Ok,
            LOG_EVENTS,
            &format!(
                "{} mode switches (the first {} logged)",
                switches.count(),
                hybrid_model::MAX_LOGGED_SWITCHES
            ),
        );
    }
}

fn error(e: String) -> ModelError {
    ModelError::error(e)
}

impl<M: HybridModel<N>, const N: usize> Fmi2Model for Simulation<M, N> {
    const MODEL_IDENTIFIER: &'static str = M::DESCRIPTION.model_identifier;
    const GUID: &'static str = M::DESCRIPTION.guid;
    const VARIABLES: &'static [VarInfo] = M::DESCRIPTION.variables;
    const LOG_CATEGORIES: &'static [&'static str] = M::DESCRIPTION.log_categories;
    const MODEL_EXCHANGE: bool = M::DESCRIPTION.model_exchange;
    const CO_SIMULATION: bool = M::DESCRIPTION.co_simulation;
    const N_STATES: usize = N + M::N_QUAD;
    const N_EVENT_INDICATORS: usize = M::DESCRIPTION.event_indicators;

    fn instantiate(_resource_location: Option<&str>) -> Result<Self, String> {
        Ok(Simulation::new())
    }

    fn get_real(&mut self, vr: u32) -> Result<f64, String> {
        Simulation::get_real(self, vr)
    }

    fn set_real(&mut self, vr: u32, value: f64) -> Result<(), String> {
        Simulation::set_real(self, vr, value)
    }

    fn get_integer(&mut self, vr: u32) -> Result<i32, String> {
        Simulation::get_integer(self, vr)
    }

    fn set_integer(&mut self, vr: u32, value: i32) -> Result<(), String> {
        Simulation::set_integer(self, vr, value)
    }

    fn get_boolean(&mut self, vr: u32) -> Result<bool, String> {
        Simulation::get_boolean(self, vr)
    }

    fn set_boolean(&mut self, vr: u32, value: bool) -> Result<(), String> {
        Simulation::set_boolean(self, vr, value)
    }

    fn setup_experiment(
        &mut self,
        tolerance: Option<f64>,
        start_time: f64,
        _stop_time: Option<f64>,
    ) -> Result<(), String> {
        if let Some(tol) = tolerance {
            self.set_tolerance(tol)?;
        }
        self.set_start_time(start_time);
        Ok(())
    }

    fn exit_initialization(&mut self, ctx: &mut Ctx<'_>) -> Result<(), ModelError> {
        self.initialize().map_err(error)?;
        if declares::<M, N>(LOG_EVENTS) && ctx.log_enabled(Status::Ok, LOG_EVENTS) {
            ctx.log(
                Status::Ok,
                LOG_EVENTS,
                &format!(
                    "initialized at t = {} s: mode {:?}, states {:?}",
                    self.time(),
                    self.model().mode(),
                    self.states()
                ),
            );
        }
        Ok(())
    }

    fn do_step(&mut self, t: f64, h: f64, ctx: &mut Ctx<'_>) -> Result<(), ModelError> {
        let before = self.stats();
        match Simulation::do_step(self, h) {
            Ok(()) => {
                log_switches(self, ctx);
                if declares::<M, N>(LOG_SOLVER) && ctx.log_enabled(Status::Ok, LOG_SOLVER) {
                    let s = self.stats();
                    ctx.log(
                        Status::Ok,
                        LOG_SOLVER,
                        &format!(
                            "step t = {t} s, h = {h} s: {} steps ({} rejected), {} rhs, {} jacobians",
                            s.steps - before.steps,
                            s.rejected - before.rejected,
                            s.rhs_evals - before.rhs_evals,
                            s.jac_evals - before.jac_evals
                        ),
                    );
                }
                Ok(())
            }
            Err(e) => {
                if matches!(e, StepError::Failed(_)) && declares::<M, N>(LOG_SOLVER) {
                    ctx.log(
                        Status::Discard,
                        LOG_SOLVER,
                        &format!("step t = {t} s, h = {h} s: {e}"),
                    );
                }
                Err(ModelError::discard(format!(
                    "step from t = {t} s with h = {h} s: {e}; the state is as before the step"
                )))
            }
        }
    }

    fn set_real_input_derivative(&mut self, vr: u32, order: i32, value: f64) -> Result<(), String> {
        let order = usize::try_from(order).map_err(|_| format!("order {order} is negative"))?;
        self.set_input_rate(vr, order, value)
    }

    fn get_real_output_derivative(&mut self, vr: u32, order: i32) -> Result<f64, String> {
        self.output_derivative(vr, order)
    }

    fn serialize_state(&self) -> Vec<u8> {
        self.serialize()
    }

    fn deserialize_state(&self, bytes: &[u8]) -> Result<Self, String> {
        Simulation::deserialize(bytes)
    }

    fn set_time(&mut self, t: f64) -> Result<(), ModelError> {
        Simulation::set_time(self, t).map_err(error)
    }

    fn set_continuous_states(&mut self, x: &[f64]) -> Result<(), ModelError> {
        Simulation::set_continuous_states(self, x).map_err(error)
    }

    fn get_continuous_states(&mut self, x: &mut [f64]) -> Result<(), ModelError> {
        self.continuous_states(x);
        Ok(())
    }

    fn get_derivatives(&mut self, dx: &mut [f64]) -> Result<(), ModelError> {
        self.derivatives(dx);
        Ok(())
    }

    fn get_event_indicators(&mut self, z: &mut [f64]) -> Result<(), ModelError> {
        self.event_indicators(z);
        Ok(())
    }

    fn get_nominals_of_continuous_states(&mut self, n: &mut [f64]) -> Result<(), ModelError> {
        self.nominals(n);
        Ok(())
    }

    fn enter_event_mode(&mut self, _ctx: &mut Ctx<'_>) -> Result<(), ModelError> {
        Ok(())
    }

    fn new_discrete_states(&mut self, ctx: &mut Ctx<'_>) -> Result<EventInfo, ModelError> {
        let u = self.event_update().map_err(error)?;
        log_switches(self, ctx);
        Ok(EventInfo {
            new_discrete_states_needed: false,
            terminate_simulation: false,
            nominals_of_continuous_states_changed: false,
            values_of_continuous_states_changed: u.states_changed,
            next_event_time: u.next_time_event,
        })
    }

    fn enter_continuous_time_mode(&mut self, _ctx: &mut Ctx<'_>) -> Result<(), ModelError> {
        self.accept();
        Ok(())
    }

    fn completed_integrator_step(
        &mut self,
        _no_set_fmu_state_prior: bool,
        _ctx: &mut Ctx<'_>,
    ) -> Result<bool, ModelError> {
        self.accept();
        Ok(false)
    }

    fn exact_directional_derivative(
        &mut self,
        unknowns: &[u32],
        knowns: &[u32],
        dv_known: &[f64],
        dv_unknown: &mut [f64],
    ) -> Option<Result<(), String>> {
        // States and inputs are differentiated here, at the current point; anything else
        // (parameters, whose change re-initializes, and variables that are no knowns) goes
        // to the layer's finite differences, which also word the refusals.
        let differentiable = knowns
            .iter()
            .all(|&k| Self::is_state(k) || M::INPUTS.contains(&k));
        differentiable.then(|| self.directional_derivative(unknowns, knowns, dv_known, dv_unknown))
    }
}
