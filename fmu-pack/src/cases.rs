//! The reference cases: for each FMU, the runs whose results ship inside the FMU (in
//! `documentation/reference/<case>/`) and in the FMI cross-check tree. Each is a cross-check
//! model: an input table (`<case>_in.csv`), settings (`<case>_ref.opt`) and the outputs of the
//! reference result (`<case>_ref.csv`, at most 10 variables, at most 1001 rows).
//!
//! Inputs change only at communication points (no two rows share a time), so an importer that
//! holds them over a step and one that interpolates them at finer steps see the same signal
//! at every communication point.

use crate::sim::{Settings, Table};

/// Atmospheric pressure in Pa; the FMUs' pressures are absolute.
const P_ATM: f64 = 101_325.0;

/// The flow the line's case delivers into end 1, m^3/s (10 L/min).
const LINE_Q: f64 = 10.0 / 60_000.0;
/// The impedance `Zc + R / 2` at the ends of the default line (1 m, 10 mm, 0.9 GPa, water at
/// 27.5 degC), Pa s/m^3: the line's case gives end 1's pressure from it. Until the wave
/// reflected at end 2 returns (2 T), end 1's pressure is `P_ATM + Zc1 q1` and end 2's (closed)
/// does not reach end 1, so the case holds both port pressures constant.
const LINE_ZC1: f64 = 1.205_896_235_328e10;

/// One reference case.
#[derive(Debug, Clone, Copy)]
pub struct Case {
    /// Model identifier of the FMU the case runs.
    pub fmu: &'static str,
    /// Cross-check model name: the directory and file stem of the case's files.
    pub name: &'static str,
    /// What the case shows, for its ReadMe.
    pub summary: &'static str,
    /// Settings (`_ref.opt`).
    pub settings: Settings,
    /// Input columns (variable names); the other inputs keep their start values.
    pub input_names: &'static [&'static str],
    /// Input rows: time in s, then one value per input column (SI units).
    pub input_rows: &'static [&'static [f64]],
    /// Outputs recorded in the reference result.
    pub outputs: &'static [&'static str],
    /// Output sampling, in communication steps.
    pub output_every: usize,
}

impl Case {
    /// The input table, `None` if the case sets no input.
    pub fn inputs(&self) -> Option<Table> {
        if self.input_names.is_empty() {
            return None;
        }
        let mut names = vec!["time".to_owned()];
        names.extend(self.input_names.iter().map(|s| (*s).to_owned()));
        Some(Table {
            names,
            rows: self.input_rows.iter().map(|r| r.to_vec()).collect(),
        })
    }

    /// The output names as owned strings.
    pub fn output_names(&self) -> Vec<String> {
        self.outputs.iter().map(|s| (*s).to_owned()).collect()
    }
}

/// Inlet of the Fig. 6 pulse in Pa (absolute): 2 MPa gauge before and after the pulse.
const FIG6_LOW: f64 = 2e6 + P_ATM;
/// Inlet during the Fig. 6 pulse in Pa (absolute): 14 MPa gauge.
const FIG6_HIGH: f64 = 14e6 + P_ATM;

/// Every reference case, in packing order.
pub const CASES: &[Case] = &[
    Case {
        fmu: "PCFlowControlValve",
        name: "PCFlowControlValve",
        summary: "The paper's Fig. 6 pressure pulse: the inlet pressure p_u rises from 2 to 14 MPa \
                  gauge during the first 0.1 ms communication step, holds for 15 ms and falls back \
                  to 2 MPa during the step after 15 ms; the outlet p_d stays at atmosphere and the \
                  needle h_c at its start value (15 L/min). The spool overshoots, the \
                  compensator restores the flow q_d within a few milliseconds.",
        settings: Settings {
            start: 0.0,
            stop: 0.03,
            step: 1e-4,
            rel_tol: 1e-6,
        },
        input_names: &["p_u", "p_d"],
        input_rows: &[
            &[0.0, FIG6_LOW, P_ATM],
            &[1e-4, FIG6_HIGH, P_ATM],
            &[0.015, FIG6_HIGH, P_ATM],
            &[0.0151, FIG6_LOW, P_ATM],
            &[0.03, FIG6_LOW, P_ATM],
        ],
        outputs: &["q_d", "q_u", "x", "v", "p_m", "p_c", "p_p"],
        output_every: 1,
    },
    Case {
        fmu: "PCFlowControlValve",
        name: "PCFlowControlValve_static",
        summary: "One static point of the characteristic: the inlet p_u held at 10 MPa gauge, \
                  the outlet p_d at atmosphere, the needle h_c at its start value. The FMU \
                  initialises at the steady state of these inputs, so every output stays at its \
                  initial value; q_d is the compensated flow at 10 MPa.",
        settings: Settings {
            start: 0.0,
            stop: 0.01,
            step: 1e-4,
            rel_tol: 1e-6,
        },
        input_names: &["p_u", "p_d"],
        input_rows: &[&[0.0, 10e6 + P_ATM, P_ATM], &[0.01, 10e6 + P_ATM, P_ATM]],
        outputs: &["q_d", "x", "p_m", "p_c", "dp_c"],
        output_every: 1,
    },
    Case {
        fmu: "PistonPump",
        name: "PistonPump",
        summary: "The pump at its rated speed (the start value of n) against a delivery pressure p \
                  of 10 MPa gauge for 0.1 s: the flow q ripples with the pistons' strokes around the \
                  displacement flow less leakage.",
        settings: Settings {
            start: 0.0,
            stop: 0.1,
            step: 1e-4,
            rel_tol: 1e-6,
        },
        input_names: &["p"],
        input_rows: &[&[0.0, 10e6 + P_ATM], &[0.1, 10e6 + P_ATM]],
        outputs: &["q", "vol", "theta", "q_disp", "q_leak", "q_relief"],
        output_every: 1,
    },
    Case {
        fmu: "NeedleValve",
        name: "NeedleValve",
        summary: "The needle valve between 10 MPa gauge and atmosphere while its opening ramps \
                  from 0 (closed) to 1 (fully open) over 1 s: the flow q grows with the open area A.",
        settings: Settings {
            start: 0.0,
            stop: 1.0,
            step: 1e-3,
            rel_tol: 1e-6,
        },
        input_names: &["p_u", "p_d", "opening"],
        input_rows: &[
            &[0.0, 10e6 + P_ATM, P_ATM, 0.0],
            &[1.0, 10e6 + P_ATM, P_ATM, 1.0],
        ],
        outputs: &["q", "vol", "A"],
        output_every: 1,
    },
    Case {
        fmu: "TableSource",
        name: "TableSource",
        summary: "The table at its start values, the ramp from (0 s, 0) to (1 s, 1), over 2 s: y \
                  rises linearly to 1 and holds.",
        settings: Settings {
            start: 0.0,
            stop: 2.0,
            step: 1e-2,
            rel_tol: 1e-6,
        },
        input_names: &[],
        input_rows: &[],
        outputs: &["y"],
        output_every: 1,
    },
    Case {
        fmu: "Accumulator",
        name: "Accumulator",
        summary: "The accumulator filled at 10 L/min (q_in) for 0.5 s, then emptied at 10 L/min \
                  (q_out1) for 0.5 s: the gas pressure p rises and falls back.",
        settings: Settings {
            start: 0.0,
            stop: 1.0,
            step: 1e-3,
            rel_tol: 1e-6,
        },
        input_names: &["q_in", "q_out1"],
        input_rows: &[
            &[0.0, 10.0 / 60_000.0, 0.0],
            &[0.5, 10.0 / 60_000.0, 0.0],
            &[0.501, 0.0, 10.0 / 60_000.0],
            &[1.0, 0.0, 10.0 / 60_000.0],
        ],
        outputs: &["p", "vol_stored", "vol_in", "vol_out", "V_gas", "C"],
        output_every: 1,
    },
    Case {
        fmu: "HydraulicLine",
        name: "HydraulicLine",
        summary: "The default 1 m hose closed at end 2 (q2 = 0) while 10 L/min are delivered into \
                  end 1 from 0 s: the pressure wave 2 Zc q (2 MPa) reaches end 2 after \
                  T = 1.05 ms and doubles there on reflection. End 1 reports its pressure \
                  p1_port = 101325 Pa + Zc1 q1 (Zc1 = 1.2059e10 Pa s/m3 of the default line), \
                  which holds until the reflection returns at 2 T, where the case ends.",
        settings: Settings {
            start: 0.0,
            stop: 0.002,
            step: 1e-5,
            rel_tol: 1e-6,
        },
        input_names: &["q1", "q2", "p1_port", "p2_port"],
        input_rows: &[
            &[0.0, LINE_Q, 0.0, P_ATM + LINE_ZC1 * LINE_Q, P_ATM],
            &[0.002, LINE_Q, 0.0, P_ATM + LINE_ZC1 * LINE_Q, P_ATM],
        ],
        outputs: &["c1", "c2", "p1", "p2", "Zc1"],
        output_every: 1,
    },
    Case {
        fmu: "PCFlowControlValveQ",
        name: "PCFlowControlValveQ",
        summary: "The Q-type valve behind a 1/2 in hose (inlet.Zc = 5.6e9 Pa s/m3) whose wave \
                  variable inlet.c steps from 2 to 10 MPa gauge at 1 ms, outlet to the tank: the \
                  inlet pressure p_u = inlet.c + inlet.Zc inlet.q dips by Zc q_u while the valve \
                  regulates.",
        settings: Settings {
            start: 0.0,
            stop: 0.02,
            step: 2e-5,
            rel_tol: 1e-6,
        },
        input_names: &["inlet.c", "inlet.Zc", "outlet.c"],
        input_rows: &[
            &[0.0, 2e6 + P_ATM, 5.6e9, P_ATM],
            &[0.001, 10e6 + P_ATM, 5.6e9, P_ATM],
            &[0.02, 10e6 + P_ATM, 5.6e9, P_ATM],
        ],
        outputs: &["q_d", "q_u", "p_u", "inlet.q", "x"],
        output_every: 1,
    },
    Case {
        fmu: "PistonPumpQ",
        name: "PistonPumpQ",
        summary: "The Q-type pump at its rated speed into a 1/2 in hose (outlet.Zc = 5.6e9 Pa \
                  s/m3) with a wave variable outlet.c of 10 MPa gauge for 0.1 s: its delivery \
                  pressure p rises with the flow's ripple, p = outlet.c + outlet.Zc q.",
        settings: Settings {
            start: 0.0,
            stop: 0.1,
            step: 1e-4,
            rel_tol: 1e-6,
        },
        input_names: &["outlet.c", "outlet.Zc"],
        input_rows: &[&[0.0, 10e6 + P_ATM, 5.6e9], &[0.1, 10e6 + P_ATM, 5.6e9]],
        outputs: &["q", "p", "outlet.q", "q_leak", "theta"],
        output_every: 1,
    },
    Case {
        fmu: "NeedleValveQ",
        name: "NeedleValveQ",
        summary: "The Q-type needle valve behind a 1/2 in hose (inlet.Zc = 5.6e9 Pa s/m3, \
                  inlet.c 10 MPa gauge), outlet to the tank, while its opening ramps from 0 to 1 \
                  over 1 s: the inlet pressure falls as the flow grows.",
        settings: Settings {
            start: 0.0,
            stop: 1.0,
            step: 1e-3,
            rel_tol: 1e-6,
        },
        input_names: &["inlet.c", "inlet.Zc", "outlet.c", "opening"],
        input_rows: &[
            &[0.0, 10e6 + P_ATM, 5.6e9, P_ATM, 0.0],
            &[1.0, 10e6 + P_ATM, 5.6e9, P_ATM, 1.0],
        ],
        outputs: &["q", "p_u", "inlet.q", "outlet.q", "vol"],
        output_every: 1,
    },
    Case {
        fmu: "AccumulatorQ",
        name: "AccumulatorQ",
        summary: "The Q-type node between three 1/2 in hoses (Zc = 5.6e9 Pa s/m3 at each port), \
                  the pump's wave variable at 5 MPa gauge and the others at atmosphere for 1 s: \
                  the node pressure p settles where the three flows (p - c) / Zc balance, and \
                  the gas takes liquid above its precharge.",
        settings: Settings {
            start: 0.0,
            stop: 1.0,
            step: 1e-3,
            rel_tol: 1e-6,
        },
        input_names: &[
            "pump.c",
            "pump.Zc",
            "valve.c",
            "valve.Zc",
            "bypass.c",
            "bypass.Zc",
        ],
        input_rows: &[
            &[0.0, 5e6 + P_ATM, 5.6e9, P_ATM, 5.6e9, P_ATM, 5.6e9],
            &[1.0, 5e6 + P_ATM, 5.6e9, P_ATM, 5.6e9, P_ATM, 5.6e9],
        ],
        outputs: &["p", "pump.q", "valve.q", "bypass.q", "vol_stored"],
        output_every: 1,
    },
];

/// The cases of the FMU with this model identifier.
pub fn of(model_identifier: &str) -> impl Iterator<Item = &'static Case> + '_ {
    CASES.iter().filter(move |c| c.fmu == model_identifier)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cases_are_valid_cross_check_models() {
        for c in CASES {
            let s = c.settings;
            assert!(
                s.start < s.stop && s.step > 0.0 && s.step <= s.stop - s.start,
                "{}",
                c.name
            );
            assert!(c.outputs.len() <= 10, "{}", c.name);
            assert!(s.steps() / c.output_every <= 1000, "{}", c.name);
            if let Some(t) = c.inputs() {
                assert!(
                    t.rows.iter().all(|r| r.len() == t.names.len()),
                    "{}",
                    c.name
                );
                assert!(t.rows.windows(2).all(|w| w[1][0] > w[0][0]), "{}", c.name);
                // Every change of input lies on the communication grid.
                for r in &t.rows {
                    let k = (r[0] - s.start) / s.step;
                    assert!((k - k.round()).abs() < 1e-9, "{}: {}", c.name, r[0]);
                }
            }
        }
        let mut names: Vec<&str> = CASES.iter().map(|c| c.name).collect();
        names.sort();
        names.dedup();
        assert_eq!(names.len(), CASES.len(), "case names are unique");
    }
}
