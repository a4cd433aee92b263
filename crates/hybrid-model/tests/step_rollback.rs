//! A Co-Simulation step that fails leaves the simulation exactly as before: its serialized
//! bytes (model, time, states, the integrator's warm state) and its counters, and the next
//! step is bit-identical to that of a twin that never tried. Covered: a step refused at its
//! end after one integration (Radau undoes its own last call) and after several (a time
//! event inside the step: the rollback copy of the whole warm state), with the model's
//! default rollback copy (the whole model).

use hybrid_model::model::{At, Description, HybridModel, ModelResult, SolverChoice, StateVar};
use hybrid_model::{Causality, Simulation, VarInfo, VarType, Variability};
use serde::{Deserialize, Serialize};

const Y: u32 = 0;
const DER_Y: u32 = 1;
const U: u32 = 2;
const TICKS: u32 = 3;

/// The largest input at a step's end that [`Leak::check`] accepts.
const U_END_MAX: f64 = 10.0;
/// Period of the time events, s.
const TICK_S: f64 = 0.25;

static VARIABLES: [VarInfo; 4] = [
    VarInfo::new(
        "y",
        Y,
        VarType::Real,
        Causality::Output,
        Variability::Continuous,
    ),
    VarInfo::new(
        "der(y)",
        DER_Y,
        VarType::Real,
        Causality::Local,
        Variability::Continuous,
    ),
    VarInfo::new(
        "u",
        U,
        VarType::Real,
        Causality::Input,
        Variability::Continuous,
    ),
    VarInfo::new(
        "ticks",
        TICKS,
        VarType::Real,
        Causality::Output,
        Variability::Discrete,
    ),
];

static DESCRIPTION: Description = Description {
    model_identifier: "Leak",
    guid: "{00000000-0000-0000-0000-00000000leak}",
    variables: &VARIABLES,
    log_categories: &[],
    states: &[StateVar {
        state: Y,
        derivative: DER_Y,
    }],
    event_indicators: 0,
    model_exchange: false,
    co_simulation: true,
};

/// `y' = -3 y + u`; every [`TICK_S`] a time event halves `y` and counts a tick (a discrete
/// change of the model); a step whose input ends above [`U_END_MAX`] is refused at its end.
#[derive(Clone, Debug, Serialize, Deserialize)]
struct Leak {
    u: f64,
    ticks: f64,
}

impl HybridModel<1> for Leak {
    const DESCRIPTION: &'static Description = &DESCRIPTION;
    const INPUTS: &'static [u32] = &[U];
    type Mode = u64;

    fn new() -> Self {
        Leak { u: 1.0, ticks: 0.0 }
    }
    fn get_real(&self, vr: u32) -> Option<f64> {
        match vr {
            U => Some(self.u),
            TICKS => Some(self.ticks),
            _ => None,
        }
    }
    fn set_real(&mut self, vr: u32, value: f64) -> ModelResult<()> {
        match vr {
            U => {
                self.u = value;
                Ok(())
            }
            _ => Err(format!("{vr} is not settable")),
        }
    }
    fn initialize(&mut self, _t0_s: f64, _u: &[f64]) -> ModelResult<[f64; 1]> {
        Ok([1.0])
    }
    fn nominals(&self) -> [f64; 1] {
        [1.0]
    }
    fn derivatives(&self, at: &At<'_, 1>, dy: &mut [f64; 1], _dq: &mut [f64]) {
        dy[0] = -3.0 * at.y[0] + at.u[0];
    }
    fn update(
        &mut self,
        t_s: f64,
        _u: &[f64],
        y: &mut [f64; 1],
        _fired: &[bool],
    ) -> ModelResult<bool> {
        let due = (t_s / TICK_S).round();
        if due > self.ticks && (t_s - due * TICK_S).abs() < 1e-9 {
            self.ticks = due;
            y[0] *= 0.5;
            return Ok(true);
        }
        Ok(false)
    }
    fn next_time_event(&self, t_s: f64) -> Option<f64> {
        Some(((t_s / TICK_S).floor() + 1.0) * TICK_S)
    }
    fn mode(&self) -> u64 {
        self.ticks.to_bits()
    }
    fn mode_code(&self) -> f64 {
        self.ticks
    }
    fn outputs(&self, at: &At<'_, 1>, emit: &mut impl FnMut(u32, f64)) {
        emit(Y, at.y[0]);
        emit(TICKS, self.ticks);
    }
    fn solver(&self) -> SolverChoice {
        SolverChoice::Radau {
            rtol: 1e-8,
            jac_reuse_theta: 0.01,
            always_step: false,
        }
    }
    fn check(&self, at: &At<'_, 1>) -> ModelResult<()> {
        if at.u[0] > U_END_MAX {
            return Err(format!("u = {} at the step end", at.u[0]));
        }
        Ok(())
    }
}

/// A simulation initialized and stepped to 0.3 s in steps of 0.02 s (a tick on the way).
fn warmed_up() -> Simulation<Leak, 1> {
    let mut s = Simulation::<Leak, 1>::new();
    s.initialize().unwrap();
    for _ in 0..15 {
        s.do_step(0.02).unwrap();
    }
    assert!(s.model().ticks >= 1.0);
    s
}

/// Sets `u = 9` rising at `rate` per s, tries a step of `h` that must be refused at its end,
/// and checks that nothing changed; then a step of `h / 4` is bit-identical to a twin's.
fn refused_step_changes_nothing(h: f64, rate: f64) {
    let mut s = warmed_up();
    s.set_real(U, 9.0).unwrap();
    s.set_input_rate(U, 1, rate).unwrap();
    let mut twin = Simulation::<Leak, 1>::deserialize(&s.serialize()).unwrap();
    let (bytes, stats) = (s.serialize(), s.stats());
    let err = s.do_step(h).expect_err("the input ends above its limit");
    assert!(format!("{err:?}").contains("at the step end"), "{err:?}");
    assert_eq!(s.serialize(), bytes, "the bytes after the refused step");
    assert_eq!(s.stats(), stats, "the counters after the refused step");
    s.do_step(h / 4.0).unwrap();
    twin.do_step(h / 4.0).unwrap();
    assert_eq!(s.serialize(), twin.serialize());
    assert_eq!(s.states()[0].to_bits(), twin.states()[0].to_bits());
}

#[test]
fn a_step_refused_after_one_integration_changes_nothing() {
    // 0.3 s + 0.1 s: no tick inside
    refused_step_changes_nothing(0.1, 20.0);
}

#[test]
fn a_step_refused_after_a_time_event_inside_changes_nothing() {
    // 0.3 s + 0.5 s: a tick at 0.5 s inside, so two integrations
    refused_step_changes_nothing(0.5, 4.0);
}

#[test]
fn the_time_event_inside_the_step_happens() {
    let mut s = warmed_up();
    let ticks = s.model().ticks;
    s.do_step(0.5).unwrap();
    assert_eq!(s.model().ticks, ticks + 2.0);
}
