//! The table source: a piecewise-linear signal of time from a table of breakpoints given as
//! parameters, the FMI counterpart of a time table. In the test rig it gives the schedule of
//! the bypass needle valve's opening (`docs/RIG.md`); a one-row table is a constant (the
//! tank's pressure). Pure Rust: no `unsafe`, no FFI.
//!
//! # Equations
//!
//! With the `n` breakpoints `(t_i, y_i)`, `t_1 < t_2 < ... < t_n`:
//!
//! ```text
//! y(t) = y_1                                                   for t <= t_1
//! y(t) = y_i + (y_{i+1} - y_i) (t - t_i) / (t_{i+1} - t_i)     for t_i <= t < t_{i+1}
//! y(t) = y_n                                                   for t >= t_n
//! ```
//!
//! `y` is continuous; its slope jumps at the breakpoints, which are time events
//! ([`HybridModel::next_time_event`]): Model Exchange importers stop their integrators there,
//! and Co-Simulation steps are split there. There are no states and no inputs.
//!
//! FMI 2.0 has no array variables, so the table is 32 pairs of scalar parameters `t_i`, `y_i`
//! of which the first `n` are used. `fmi2ExitInitializationMode` refuses `n` outside 1..32,
//! times that do not increase strictly, and non-finite entries, with a message that names the
//! breakpoint.

#![allow(non_snake_case)]
#![forbid(unsafe_code)]

use std::fmt;

use hybrid_model::{At, HybridModel, ModelResult, SolverChoice};
use serde::{Deserialize, Serialize};

use crate::fmu::table;

/// Room for breakpoints: the number of `t_i`, `y_i` pairs.
pub const CAPACITY: usize = 32;

/// Every parameter: the number of breakpoints used and the breakpoints.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Parameters {
    /// Number of breakpoints used, 1 to [`CAPACITY`].
    pub n: i32,
    /// Time of breakpoint 1, s.
    pub t_1: f64,
    /// Time of breakpoint 2, s.
    pub t_2: f64,
    /// Time of breakpoint 3, s.
    pub t_3: f64,
    /// Time of breakpoint 4, s.
    pub t_4: f64,
    /// Time of breakpoint 5, s.
    pub t_5: f64,
    /// Time of breakpoint 6, s.
    pub t_6: f64,
    /// Time of breakpoint 7, s.
    pub t_7: f64,
    /// Time of breakpoint 8, s.
    pub t_8: f64,
    /// Time of breakpoint 9, s.
    pub t_9: f64,
    /// Time of breakpoint 10, s.
    pub t_10: f64,
    /// Time of breakpoint 11, s.
    pub t_11: f64,
    /// Time of breakpoint 12, s.
    pub t_12: f64,
    /// Time of breakpoint 13, s.
    pub t_13: f64,
    /// Time of breakpoint 14, s.
    pub t_14: f64,
    /// Time of breakpoint 15, s.
    pub t_15: f64,
    /// Time of breakpoint 16, s.
    pub t_16: f64,
    /// Time of breakpoint 17, s.
    pub t_17: f64,
    /// Time of breakpoint 18, s.
    pub t_18: f64,
    /// Time of breakpoint 19, s.
    pub t_19: f64,
    /// Time of breakpoint 20, s.
    pub t_20: f64,
    /// Time of breakpoint 21, s.
    pub t_21: f64,
    /// Time of breakpoint 22, s.
    pub t_22: f64,
    /// Time of breakpoint 23, s.
    pub t_23: f64,
    /// Time of breakpoint 24, s.
    pub t_24: f64,
    /// Time of breakpoint 25, s.
    pub t_25: f64,
    /// Time of breakpoint 26, s.
    pub t_26: f64,
    /// Time of breakpoint 27, s.
    pub t_27: f64,
    /// Time of breakpoint 28, s.
    pub t_28: f64,
    /// Time of breakpoint 29, s.
    pub t_29: f64,
    /// Time of breakpoint 30, s.
    pub t_30: f64,
    /// Time of breakpoint 31, s.
    pub t_31: f64,
    /// Time of breakpoint 32, s.
    pub t_32: f64,
    /// Value at breakpoint 1 (the unit of `y`).
    pub y_1: f64,
    /// Value at breakpoint 2 (the unit of `y`).
    pub y_2: f64,
    /// Value at breakpoint 3 (the unit of `y`).
    pub y_3: f64,
    /// Value at breakpoint 4 (the unit of `y`).
    pub y_4: f64,
    /// Value at breakpoint 5 (the unit of `y`).
    pub y_5: f64,
    /// Value at breakpoint 6 (the unit of `y`).
    pub y_6: f64,
    /// Value at breakpoint 7 (the unit of `y`).
    pub y_7: f64,
    /// Value at breakpoint 8 (the unit of `y`).
    pub y_8: f64,
    /// Value at breakpoint 9 (the unit of `y`).
    pub y_9: f64,
    /// Value at breakpoint 10 (the unit of `y`).
    pub y_10: f64,
    /// Value at breakpoint 11 (the unit of `y`).
    pub y_11: f64,
    /// Value at breakpoint 12 (the unit of `y`).
    pub y_12: f64,
    /// Value at breakpoint 13 (the unit of `y`).
    pub y_13: f64,
    /// Value at breakpoint 14 (the unit of `y`).
    pub y_14: f64,
    /// Value at breakpoint 15 (the unit of `y`).
    pub y_15: f64,
    /// Value at breakpoint 16 (the unit of `y`).
    pub y_16: f64,
    /// Value at breakpoint 17 (the unit of `y`).
    pub y_17: f64,
    /// Value at breakpoint 18 (the unit of `y`).
    pub y_18: f64,
    /// Value at breakpoint 19 (the unit of `y`).
    pub y_19: f64,
    /// Value at breakpoint 20 (the unit of `y`).
    pub y_20: f64,
    /// Value at breakpoint 21 (the unit of `y`).
    pub y_21: f64,
    /// Value at breakpoint 22 (the unit of `y`).
    pub y_22: f64,
    /// Value at breakpoint 23 (the unit of `y`).
    pub y_23: f64,
    /// Value at breakpoint 24 (the unit of `y`).
    pub y_24: f64,
    /// Value at breakpoint 25 (the unit of `y`).
    pub y_25: f64,
    /// Value at breakpoint 26 (the unit of `y`).
    pub y_26: f64,
    /// Value at breakpoint 27 (the unit of `y`).
    pub y_27: f64,
    /// Value at breakpoint 28 (the unit of `y`).
    pub y_28: f64,
    /// Value at breakpoint 29 (the unit of `y`).
    pub y_29: f64,
    /// Value at breakpoint 30 (the unit of `y`).
    pub y_30: f64,
    /// Value at breakpoint 31 (the unit of `y`).
    pub y_31: f64,
    /// Value at breakpoint 32 (the unit of `y`).
    pub y_32: f64,
}

impl Parameters {
    /// The breakpoint times `t_1..t_32`, s.
    pub fn times(&self) -> [f64; CAPACITY] {
        let p = self;
        [
            p.t_1, p.t_2, p.t_3, p.t_4, p.t_5, p.t_6, p.t_7, p.t_8, p.t_9, p.t_10, p.t_11, p.t_12,
            p.t_13, p.t_14, p.t_15, p.t_16, p.t_17, p.t_18, p.t_19, p.t_20, p.t_21, p.t_22, p.t_23,
            p.t_24, p.t_25, p.t_26, p.t_27, p.t_28, p.t_29, p.t_30, p.t_31, p.t_32,
        ]
    }

    /// The breakpoint values `y_1..y_32`.
    pub fn values(&self) -> [f64; CAPACITY] {
        let p = self;
        [
            p.y_1, p.y_2, p.y_3, p.y_4, p.y_5, p.y_6, p.y_7, p.y_8, p.y_9, p.y_10, p.y_11, p.y_12,
            p.y_13, p.y_14, p.y_15, p.y_16, p.y_17, p.y_18, p.y_19, p.y_20, p.y_21, p.y_22, p.y_23,
            p.y_24, p.y_25, p.y_26, p.y_27, p.y_28, p.y_29, p.y_30, p.y_31, p.y_32,
        ]
    }
}

/// Inputs: none (the table is a function of time only).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Inputs {}

/// Outputs.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Outputs {
    /// The table's value at the current time (the unit of the table's values).
    pub y: f64,
}

// `Variables` (parameters, no inputs, the output) with the value references and accessors that
// `build.rs` generates from `modelDescription.xml`.
hybrid_model::fmu_variables!();

/// A table that cannot be used.
#[derive(Debug, Clone, PartialEq)]
pub struct ParameterError(pub String);

impl fmt::Display for ParameterError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "invalid table: {}", self.0)
    }
}

impl std::error::Error for ParameterError {}

/// The breakpoints in use, checked.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Table {
    n: usize,
    t: [f64; CAPACITY],
    y: [f64; CAPACITY],
}

impl Table {
    /// The table of `params`, or why it cannot be used.
    pub fn new(params: &Parameters) -> Result<Self, ParameterError> {
        let n = usize::try_from(params.n)
            .ok()
            .filter(|n| (1..=CAPACITY).contains(n))
            .ok_or_else(|| {
                ParameterError(format!(
                    "n = {} breakpoints; the table holds 1 to {CAPACITY}",
                    params.n
                ))
            })?;
        let (t, y) = (params.times(), params.values());
        for i in 0..n {
            if !t[i].is_finite() || !y[i].is_finite() {
                return Err(ParameterError(format!(
                    "breakpoint {} (t_{} = {} s, y_{} = {}) is not finite",
                    i + 1,
                    i + 1,
                    t[i],
                    i + 1,
                    y[i]
                )));
            }
            if i > 0 && t[i] <= t[i - 1] {
                return Err(ParameterError(format!(
                    "t_{} = {} s is not greater than t_{} = {} s (the times must increase)",
                    i + 1,
                    t[i],
                    i,
                    t[i - 1]
                )));
            }
        }
        Ok(Self { n, t, y })
    }

    /// The breakpoints in use, `(t_i, y_i)`.
    pub fn points(&self) -> impl Iterator<Item = (f64, f64)> + '_ {
        self.t[..self.n]
            .iter()
            .copied()
            .zip(self.y[..self.n].iter().copied())
    }

    /// The value at time `t_s` (equations in the module documentation).
    pub fn value(&self, t_s: f64) -> f64 {
        let (t, y) = (&self.t[..self.n], &self.y[..self.n]);
        // Index of the first breakpoint after t_s.
        let k = t.partition_point(|&ti| ti <= t_s);
        if k == 0 {
            return y[0];
        }
        if k == self.n {
            return y[self.n - 1];
        }
        let i = k - 1;
        y[i] + (y[k] - y[i]) * (t_s - t[i]) / (t[k] - t[i])
    }

    /// The first breakpoint strictly after `t_s`, if any.
    pub fn next_breakpoint(&self, t_s: f64) -> Option<f64> {
        let t = &self.t[..self.n];
        t.get(t.partition_point(|&ti| ti <= t_s)).copied()
    }
}

/// The table source: parameters as set, and the checked table from initialization on.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TableSource {
    /// Parameters, and outputs as last written.
    vars: Variables,
    /// The table checked at initialization (`None` before).
    table: Option<Table>,
}

impl TableSource {
    /// The table in use (after initialization).
    pub fn table(&self) -> Option<&Table> {
        self.table.as_ref()
    }
}

impl HybridModel<0> for TableSource {
    const DESCRIPTION: &'static hybrid_model::Description = &table::DESCRIPTION;
    const INPUTS: &'static [u32] = &[];
    type Mode = ();

    fn new() -> Self {
        Self {
            vars: Variables::start_values(),
            table: None,
        }
    }

    hybrid_model::delegate_variables!(vars);

    fn initialize(&mut self, _t0_s: f64, _u: &[f64]) -> ModelResult<[f64; 0]> {
        self.table = Some(Table::new(&self.vars.params).map_err(|e| e.to_string())?);
        Ok([])
    }

    fn nominals(&self) -> [f64; 0] {
        []
    }

    fn derivatives(&self, _at: &At<'_, 0>, _dy: &mut [f64; 0], _dq: &mut [f64]) {}

    /// The output is a function of time.
    fn explicit_time(&self) -> bool {
        true
    }

    /// The next breakpoint: the slope of `y` jumps there.
    fn next_time_event(&self, t_s: f64) -> Option<f64> {
        self.table.as_ref().and_then(|tb| tb.next_breakpoint(t_s))
    }

    fn mode(&self) {}

    fn outputs(&self, at: &At<'_, 0>, emit: &mut impl FnMut(u32, f64)) {
        // Before initialization (no checked table yet) the output is y_1.
        let y = self
            .table
            .as_ref()
            .map_or(self.vars.params.y_1, |tb| tb.value(at.t));
        emit(vr::y, y);
    }

    /// Not used: without states Co-Simulation takes the quadrature path.
    fn solver(&self) -> SolverChoice {
        SolverChoice::Radau {
            rtol: 1e-6,
            jac_reuse_theta: 0.001,
            always_step: true,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn params(points: &[(f64, f64)]) -> Parameters {
        let mut sim = Variables::start_values();
        sim.params.n = points.len() as i32;
        for (i, &(t, y)) in points.iter().enumerate() {
            assert!(sim.set_real(vr::t_1 + i as u32, t));
            assert!(sim.set_real(vr::y_1 + i as u32, y));
        }
        sim.params
    }

    #[test]
    fn interpolates_and_holds_the_ends() {
        let tb = Table::new(&params(&[(1.0, 2.0), (3.0, 6.0), (4.0, 0.0)])).unwrap();
        assert_eq!(tb.value(-5.0), 2.0);
        assert_eq!(tb.value(1.0), 2.0);
        assert_eq!(tb.value(2.0), 4.0);
        assert_eq!(tb.value(3.0), 6.0);
        assert_eq!(tb.value(3.5), 3.0);
        assert_eq!(tb.value(4.0), 0.0);
        assert_eq!(tb.value(1e9), 0.0);
        assert_eq!(tb.next_breakpoint(0.0), Some(1.0));
        assert_eq!(tb.next_breakpoint(1.0), Some(3.0));
        assert_eq!(tb.next_breakpoint(3.9), Some(4.0));
        assert_eq!(tb.next_breakpoint(4.0), None);
    }

    #[test]
    fn one_breakpoint_is_a_constant() {
        let tb = Table::new(&params(&[(0.0, 101_325.0)])).unwrap();
        for t in [-1.0, 0.0, 7.0] {
            assert_eq!(tb.value(t), 101_325.0);
        }
        assert_eq!(tb.next_breakpoint(-1.0), Some(0.0));
        assert_eq!(tb.next_breakpoint(0.0), None);
    }

    #[test]
    fn refuses_times_that_do_not_increase_and_bad_sizes() {
        let e = Table::new(&params(&[(0.0, 1.0), (2.0, 1.0), (2.0, 3.0)])).unwrap_err();
        assert!(
            e.to_string()
                .contains("t_3 = 2 s is not greater than t_2 = 2 s"),
            "{e}"
        );
        let e = Table::new(&params(&[(0.0, 1.0), (-1.0, 1.0)])).unwrap_err();
        assert!(e.to_string().contains("t_2 = -1 s"), "{e}");
        for n in [0, -1, 33] {
            let mut p = params(&[(0.0, 1.0)]);
            p.n = n;
            let e = Table::new(&p).unwrap_err();
            assert!(
                e.to_string().contains(&format!("n = {n} breakpoints")),
                "{e}"
            );
        }
        // Entries beyond n are ignored, whatever they hold.
        let mut p = params(&[(0.0, 1.0), (1.0, 2.0)]);
        p.t_3 = -7.0;
        p.y_4 = f64::NAN;
        assert!(Table::new(&p).is_ok());
        let mut p = params(&[(0.0, 1.0), (1.0, 2.0)]);
        p.y_2 = f64::INFINITY;
        assert!(
            Table::new(&p)
                .unwrap_err()
                .to_string()
                .contains("breakpoint 2")
        );
    }

    #[test]
    fn all_32_breakpoints_are_used() {
        let points: Vec<(f64, f64)> = (0..32).map(|i| (i as f64, (i * i) as f64)).collect();
        let tb = Table::new(&params(&points)).unwrap();
        assert_eq!(tb.points().count(), 32);
        assert_eq!(tb.value(30.5), (900.0 + 961.0) / 2.0);
        assert_eq!(tb.value(31.0), 961.0);
    }
}
