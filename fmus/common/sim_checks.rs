//! Drivers shared by the rig FMUs' simulation tests (`fmus/*/tests/simulation.rs` include this
//! file with `#[path]`): a model's [`Simulation`] run through Co-Simulation steps, and through
//! the Model Exchange operations by a plain explicit integrator (the explicit midpoint rule at
//! a fixed step, event indicators checked after every step), so that the two can be compared.
#![allow(dead_code)]

use hybrid_model::{HybridModel, Simulation};

/// An input moving linearly in time from `t = 0`: `value + rate t` (input unit, per s).
#[derive(Debug, Clone, Copy)]
pub struct Ramp {
    /// Value reference of the input.
    pub vr: u32,
    /// Value at `t = 0`.
    pub value: f64,
    /// Rate of change, per s.
    pub rate: f64,
}

impl Ramp {
    /// The input `vr` at `value` at `t = 0`, changing by `rate` per s.
    pub const fn new(vr: u32, value: f64, rate: f64) -> Self {
        Self { vr, value, rate }
    }

    /// The value at `t_s`.
    pub fn at(&self, t_s: f64) -> f64 {
        self.value + self.rate * t_s
    }
}

/// A simulation at `t = 0` with `params` set and the inputs at their ramps' start, initialized.
pub fn initialized<M: HybridModel<N>, const N: usize>(
    params: &[(u32, f64)],
    ramps: &[Ramp],
) -> Simulation<M, N> {
    let mut sim = Simulation::<M, N>::new();
    for &(vr, x) in params {
        sim.set_real(vr, x).expect("parameter");
    }
    for r in ramps {
        sim.set_real(r.vr, r.value).expect("input");
    }
    sim.initialize().expect("initializes");
    sim
}

/// Co-Simulation: the ramps as input derivatives, `steps` steps of `h_s`.
pub fn co_simulate<M: HybridModel<N>, const N: usize>(
    sim: &mut Simulation<M, N>,
    ramps: &[Ramp],
    h_s: f64,
    steps: usize,
) {
    for r in ramps {
        sim.set_input_rate(r.vr, 1, r.rate).expect("input rate");
    }
    for k in 0..steps {
        sim.do_step(h_s)
            .unwrap_or_else(|e| panic!("step {k} at t = {} s: {e}", sim.time()));
    }
}

/// A simulation [`initialized`] at the ramps' start (no parameters set), then `steps`
/// Co-Simulation steps of `h_s` along them ([`co_simulate`]).
pub fn co_simulated<M: HybridModel<N>, const N: usize>(
    ramps: &[Ramp],
    h_s: f64,
    steps: usize,
) -> Simulation<M, N> {
    let mut sim = initialized(&[], ramps);
    co_simulate(&mut sim, ramps, h_s, steps);
    sim
}

/// The same through Model Exchange ([`model_exchange`]): the simulation and the number of its
/// event updates.
pub fn model_exchanged<M: HybridModel<N>, const N: usize>(
    ramps: &[Ramp],
    h_s: f64,
    steps: usize,
) -> (Simulation<M, N>, usize) {
    let mut sim = initialized(&[], ramps);
    let events = model_exchange(&mut sim, ramps, h_s, steps);
    (sim, events)
}

/// The continuous states Model Exchange sees (states, then quadratures).
pub fn states<M: HybridModel<N>, const N: usize>(sim: &Simulation<M, N>) -> Vec<f64> {
    let mut x = vec![0.0; Simulation::<M, N>::n_continuous()];
    sim.continuous_states(&mut x);
    x
}

/// Model Exchange with the explicit midpoint rule at the fixed step `h_s`, `steps` steps from
/// the simulation's time, the inputs set along the ramps at every evaluation (see
/// [`model_exchange_with`]).
pub fn model_exchange<M: HybridModel<N>, const N: usize>(
    sim: &mut Simulation<M, N>,
    ramps: &[Ramp],
    h_s: f64,
    steps: usize,
) -> usize {
    let set = |sim: &mut Simulation<M, N>, t: f64| {
        for r in ramps {
            sim.set_real(r.vr, r.at(t)).expect("input");
        }
    };
    model_exchange_with(sim, &set, h_s, steps)
}

/// Model Exchange with the explicit midpoint rule at the fixed step `h_s`, `steps` steps from
/// the simulation's time: at every evaluation the importer sets time and states, then
/// `set_inputs(sim, t)` sets the inputs (it may read the outputs there, as a coupled model
/// would). After each step the event indicators are compared with those of the last accepted
/// point; a sign change calls the event update at the step's end (no event location: the
/// tests' steps are small). Returns the number of event updates.
pub fn model_exchange_with<M: HybridModel<N>, const N: usize>(
    sim: &mut Simulation<M, N>,
    set_inputs: &dyn Fn(&mut Simulation<M, N>, f64),
    h_s: f64,
    steps: usize,
) -> usize {
    let n = Simulation::<M, N>::n_continuous();
    let nz = M::DESCRIPTION.event_indicators;
    let set_at = |sim: &mut Simulation<M, N>, t: f64, x: &[f64]| {
        sim.set_time(t).expect("time");
        sim.set_continuous_states(x).expect("states");
        set_inputs(sim, t);
    };
    let t0 = sim.time();
    let mut x = states(sim);
    let mut z_prev = vec![0.0; nz];
    sim.event_indicators(&mut z_prev);
    let (mut dx, mut mid, mut z) = (vec![0.0; n], vec![0.0; n], vec![0.0; nz]);
    let mut events = 0;
    for k in 0..steps {
        let t = t0 + k as f64 * h_s;
        set_at(sim, t, &x);
        sim.derivatives(&mut dx);
        for i in 0..n {
            mid[i] = x[i] + 0.5 * h_s * dx[i];
        }
        set_at(sim, t + 0.5 * h_s, &mid);
        sim.derivatives(&mut dx);
        for i in 0..n {
            x[i] += h_s * dx[i];
        }
        set_at(sim, t0 + (k + 1) as f64 * h_s, &x);
        sim.event_indicators(&mut z);
        if z.iter().zip(&z_prev).any(|(a, b)| (*a > 0.0) != (*b > 0.0)) {
            let r = sim.event_update().expect("event update");
            events += 1;
            if r.states_changed {
                x = states(sim);
            }
            sim.event_indicators(&mut z);
        } else {
            sim.accept();
        }
        z_prev.copy_from_slice(&z);
    }
    events
}

/// State bytes taken now continue bit for bit: a deserialized copy and the original, both
/// stepped by `h_s`, give the same states and the same bytes.
pub fn state_bytes_continue_exactly<M: HybridModel<N>, const N: usize>(
    sim: &mut Simulation<M, N>,
    h_s: f64,
) {
    let bytes = sim.serialize();
    let mut copy = Simulation::<M, N>::deserialize(&bytes).expect("deserializes");
    sim.do_step(h_s).expect("step");
    copy.do_step(h_s).expect("step of the copy");
    let (a, b) = (states(sim), states(&copy));
    assert_eq!(
        a.iter().map(|x| x.to_bits()).collect::<Vec<_>>(),
        b.iter().map(|x| x.to_bits()).collect::<Vec<_>>()
    );
    assert_eq!(sim.serialize(), copy.serialize());
}
