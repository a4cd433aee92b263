//! The analytic partial derivatives of the valve's equations (`model::jacobian`) against
//! central differences of `equations::evaluate`, at many operating points in every contact
//! mode, with and without cavitating chambers, and with the printed Eq. 9 and Eq. 14.
//!
//! Tolerance, per entry `(i, j)`: a central difference with step `h` is
//! `D(h) = J + c h^2 + O(h^4)` plus a rounding error of at most `eps T_i / h` times a small
//! factor, `T_i` being the size of the terms that make up row `i`. So
//! `|J - D(h/2)| <= |D(h) - D(h/2)| + 100 eps T_i / (h/2)` (the first term bounds the truncation
//! error of `D(h/2)` three times over; 100 covers the rounding of a few dozen operations).
//! `T_i = |f_i| + sum_j |J_ij| z_j` with `z_j` the size of variable `j` (its value or its
//! nominal size, whichever is larger). The test also checks that this tolerance is tight,
//! below 1e-6 of the row's scale `T_i / z_j`, so a wrong term cannot hide in it.

use pc_flow_control_valve::model::contact::Contact;
use pc_flow_control_valve::model::equations::{Mode, N_STATES, evaluate};
use pc_flow_control_valve::model::geometry::Geometry;
use pc_flow_control_valve::model::jacobian::{N_INPUTS, N_INTEGRANDS, Partials, partials};
use pc_flow_control_valve::model::variables::{Inputs, ModelSwitches, Variables};
use pc_flow_control_valve::model::{Parameters, scenario::P_ATM};

const NZ: usize = N_STATES + N_INPUTS;
const NF: usize = N_STATES + N_INTEGRANDS;

/// The rows: state derivatives, then `q_u`, `q_d`, the work term.
fn f(g: &Geometry, sw: &ModelSwitches, z: &[f64; NZ], mode: &Mode) -> [f64; NF] {
    let y: [f64; N_STATES] = std::array::from_fn(|i| z[i]);
    let u = Inputs {
        p_u: z[5],
        p_d: z[6],
        h_c: z[7].max(0.0),
    };
    let e = evaluate(g, sw, &u, &y, mode);
    let mut out = [0.0; NF];
    out[..N_STATES].copy_from_slice(&e.dydt);
    out[5] = e.q_u;
    out[6] = e.q_d;
    out[7] = e.work_rate;
    out
}

fn analytic(g: &Geometry, sw: &ModelSwitches, z: &[f64; NZ], mode: &Mode) -> [[f64; NZ]; NF] {
    let y: [f64; N_STATES] = std::array::from_fn(|i| z[i]);
    let u = Inputs {
        p_u: z[5],
        p_d: z[6],
        h_c: z[7],
    };
    let Partials {
        dydt_y,
        dydt_u,
        quad_y,
        quad_u,
    } = partials(g, sw, &u, &y, mode);
    let mut j = [[0.0; NZ]; NF];
    for i in 0..N_STATES {
        j[i][..N_STATES].copy_from_slice(&dydt_y[i]);
        j[i][N_STATES..].copy_from_slice(&dydt_u[i]);
    }
    for k in 0..N_INTEGRANDS {
        j[N_STATES + k][..N_STATES].copy_from_slice(&quad_y[k]);
        j[N_STATES + k][N_STATES..].copy_from_slice(&quad_u[k]);
    }
    j
}

fn central(
    g: &Geometry,
    sw: &ModelSwitches,
    z: &[f64; NZ],
    mode: &Mode,
    j: usize,
    h: f64,
) -> [f64; NF] {
    let (mut zp, mut zm) = (*z, *z);
    zp[j] += h;
    zm[j] -= h;
    let (fp, fm) = (f(g, sw, &zp, mode), f(g, sw, &zm, mode));
    std::array::from_fn(|i| (fp[i] - fm[i]) / (zp[j] - zm[j]))
}

/// A small deterministic generator (64-bit LCG), uniform in [0, 1).
struct Lcg(u64);
impl Lcg {
    fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
    fn range(&mut self, a: f64, b: f64) -> f64 {
        a + (b - a) * self.next()
    }
}

fn modes() -> Vec<Mode> {
    let contacts = [
        Contact::Moving { dir: 1 },
        Contact::Moving { dir: -1 },
        Contact::LeftStop,
        Contact::RightStop,
        Contact::Stuck,
    ];
    let cavitation = [
        [false; 3],
        [true, false, false],
        [false, true, false],
        [false, false, true],
        [true; 3],
    ];
    let mut out = Vec::new();
    for contact in contacts {
        for cavitating in cavitation {
            out.push(Mode {
                contact,
                cavitating,
            });
        }
    }
    out
}

/// A point: spool anywhere in its stroke, pressures from near vacuum to 15 MPa, and in a
/// quarter of the points the drops across the orifices within a few `p_tr` of zero (the
/// regularised root's curved part).
fn point(rng: &mut Lcg, g: &Geometry, mode: &Mode) -> [f64; NZ] {
    let x = rng.range(0.0, g.x_max);
    let v = rng.range(-0.1, 0.1);
    let p_d = rng.range(P_ATM, 2e6);
    let near_zero = rng.next() < 0.25;
    let p_u = if near_zero {
        p_d + rng.range(-5e3, 1.5e4)
    } else {
        rng.range(p_d, 15e6)
    };
    let mut psi = if near_zero {
        [
            p_u + rng.range(-3e3, 3e3),
            p_d + rng.range(-3e3, 3e3),
            p_d + rng.range(-3e3, 3e3),
        ]
    } else {
        let p_m = rng.range(p_d, p_u);
        let p_c = rng.range(p_d, p_m);
        [p_m, p_c, rng.range(p_d, p_c)]
    };
    for i in 0..3 {
        if mode.cavitating[i] {
            // the encoded vapour volume: psi below p_vap
            psi[i] = g.p_vap - rng.range(0.0, 1e5);
        }
    }
    let h_c = rng.range(0.05, 0.95) * g.h_c_limit().min(2e-3);
    [x, v, psi[0], psi[1], psi[2], p_u, p_d, h_c]
}

#[test]
fn analytic_partials_agree_with_central_differences_in_every_mode() {
    let start: Parameters = Variables::start_values().params;
    let g = Geometry::new(&start).unwrap();
    let nominal = [g.x_max, 0.1, 1e6, 1e6, 1e6, 1e6, 1e6, 1e-4];
    let mut rng = Lcg(20_251_221);
    let mut checked = 0usize;
    let mut worst: f64 = 0.0;
    for eq9_literal in [false, true] {
        for eq14_literal in [false, true] {
            let sw = ModelSwitches {
                eq9_literal,
                eq14_literal,
                chamber_cavitation: true,
            };
            for mode in modes() {
                for _ in 0..12 {
                    let z = point(&mut rng, &g, &mode);
                    let jac = analytic(&g, &sw, &z, &mode);
                    let f0 = f(&g, &sw, &z, &mode);
                    let size: [f64; NZ] = std::array::from_fn(|j| nominal[j].max(z[j].abs()));
                    let t: [f64; NF] = std::array::from_fn(|i| {
                        f0[i].abs() + (0..NZ).map(|j| jac[i][j].abs() * size[j]).sum::<f64>()
                    });
                    for j in 0..NZ {
                        let h = 1e-6 * size[j];
                        let d1 = central(&g, &sw, &z, &mode, j, h);
                        let d2 = central(&g, &sw, &z, &mode, j, 0.5 * h);
                        for i in 0..NF {
                            let tol =
                                (d1[i] - d2[i]).abs() + 100.0 * f64::EPSILON * t[i] / (0.5 * h);
                            let err = (jac[i][j] - d2[i]).abs();
                            let row_scale = t[i] / size[j];
                            assert!(
                                err <= tol,
                                "d f{i} / d z{j} at {z:?} in {mode:?} (eq9 {eq9_literal}, eq14 \
                                 {eq14_literal}): analytic {} central {} (tolerance {tol})",
                                jac[i][j],
                                d2[i]
                            );
                            assert!(
                                tol <= 1e-6 * row_scale || row_scale == 0.0,
                                "tolerance {tol} is loose against the row scale {row_scale} \
                                 for d f{i} / d z{j} at {z:?}"
                            );
                            if row_scale > 0.0 {
                                worst = worst.max(err / row_scale);
                            }
                            checked += 1;
                        }
                    }
                }
            }
        }
    }
    println!("{checked} entries; worst error {worst:.2e} of the row scale");
    assert_eq!(checked, 4 * 25 * 12 * NZ * NF);
}

#[test]
fn resting_and_cavitating_partials_have_the_structure_of_the_mode() {
    // On a stop the spool is held: no row for x and v, and no v column anywhere. A cavitating
    // chamber's pressure is p_vap: its psi column is zero except in its own row (the vapour
    // volume follows the net inflow) and the work term, which has none while cavitating.
    let g = Geometry::new(&Variables::start_values().params).unwrap();
    let sw = ModelSwitches::default();
    let mut rng = Lcg(7);
    let mode = Mode {
        contact: Contact::LeftStop,
        cavitating: [false, true, false],
    };
    let z = point(&mut rng, &g, &mode);
    let jac = analytic(&g, &sw, &z, &mode);
    for j in 0..NZ {
        assert_eq!(jac[0][j], 0.0);
        assert_eq!(jac[1][j], 0.0);
    }
    for row in &jac {
        assert_eq!(row[1], 0.0);
    }
    for (i, row) in jac.iter().enumerate() {
        if i != 3 {
            assert_eq!(row[3], 0.0, "row {i}");
        }
    }
    // and the moving, liquid case has all of them
    let moving = Mode {
        contact: Contact::Moving { dir: 1 },
        cavitating: [false; 3],
    };
    let jac = analytic(&g, &sw, &z, &moving);
    assert_eq!(jac[0][1], 1.0);
    assert!(jac[1][0] != 0.0 && jac[3][1] != 0.0 && jac[7][3] != 0.0);
}

/// Through the simulation that the FMU exports: the directional derivatives of the state
/// derivatives and of `q_u`, `q_d` by every continuous state and input, against central
/// differences of `fmi2GetDerivatives` / `fmi2GetReal` on copies, mid-transient (spool moving)
/// and on the left stop. Tolerance as above, with the term size taken from the FD values.
#[test]
fn simulation_directional_derivatives_agree_with_central_differences() {
    use hybrid_model::HybridModel;
    use pc_flow_control_valve::ValveFmu;
    use pc_flow_control_valve::model::scenario::{FIG6_P_HIGH, valve_at_2_mpa};
    use pc_flow_control_valve::model::valve::ValveModel;
    use pc_flow_control_valve::model::variables::vr;

    let start = Variables::start_values();
    let (mut moving, u0) = valve_at_2_mpa(start.params, start.inputs.h_c).unwrap();
    moving
        .set_inputs(Inputs {
            p_u: FIG6_P_HIGH,
            ..u0
        })
        .unwrap();
    moving.advance(2e-4).unwrap();
    let (mut resting, _) = valve_at_2_mpa(start.params, start.inputs.h_c).unwrap();
    resting
        .set_inputs(Inputs {
            p_u: P_ATM + 2e5,
            ..u0
        })
        .unwrap();
    resting.advance(0.05).unwrap();
    assert!(matches!(moving.mode().contact, Contact::Moving { .. }));
    assert_eq!(resting.mode().contact, Contact::LeftStop);

    let states = ValveModel::DESCRIPTION.states;
    let mut unknowns: Vec<u32> = states.iter().map(|s| s.derivative).collect();
    unknowns.extend([vr::q_u, vr::q_d]);
    let mut knowns: Vec<u32> = states.iter().map(|s| s.state).collect();
    knowns.extend(ValveModel::INPUTS);
    let nc = states.len();
    for valve in [&moving, &resting] {
        let sim: ValveFmu = valve.simulation().clone();
        let mut x0 = vec![0.0; nc];
        sim.continuous_states(&mut x0);
        let values = |s: &mut ValveFmu| -> Vec<f64> {
            unknowns.iter().map(|&u| s.get_real(u).unwrap()).collect()
        };
        let base: Vec<f64> = (0..knowns.len())
            .map(|j| {
                if j < nc {
                    x0[j]
                } else {
                    sim.model().get_real(knowns[j]).unwrap()
                }
            })
            .collect();
        // the size of each known: its value or its nominal size
        let sizes: Vec<f64> = (0..knowns.len())
            .map(|j| base[j].abs().max(if j < nc { 1.0 } else { 1e-6 }))
            .collect();
        let columns: Vec<Vec<f64>> = (0..knowns.len())
            .map(|j| {
                let mut seed = vec![0.0; knowns.len()];
                seed[j] = 1.0;
                let mut exact = vec![0.0; unknowns.len()];
                sim.clone()
                    .directional_derivative(&unknowns, &knowns, &seed, &mut exact)
                    .unwrap();
                exact
            })
            .collect();
        let f0 = values(&mut sim.clone());
        let terms: Vec<f64> = (0..unknowns.len())
            .map(|i| {
                f0[i].abs()
                    + (0..knowns.len())
                        .map(|j| columns[j][i].abs() * sizes[j])
                        .sum::<f64>()
            })
            .collect();
        for (j, &known) in knowns.iter().enumerate() {
            let exact = &columns[j];
            let (base, size) = (base[j], sizes[j]);
            let shifted = |d: f64| -> Vec<f64> {
                let mut s = sim.clone();
                if j < nc {
                    let mut x = x0.clone();
                    x[j] += d;
                    s.set_continuous_states(&x).unwrap();
                } else {
                    s.set_real(known, base + d).unwrap();
                }
                values(&mut s)
            };
            let central = |h: f64| -> Vec<f64> {
                let (p, m) = (shifted(h), shifted(-h));
                p.iter().zip(&m).map(|(a, b)| (a - b) / (2.0 * h)).collect()
            };
            let h = 1e-6 * size;
            let (d1, d2) = (central(h), central(0.5 * h));
            for i in 0..unknowns.len() {
                let tol = (d1[i] - d2[i]).abs() + 100.0 * f64::EPSILON * terms[i] / (0.5 * h);
                assert!(
                    (exact[i] - d2[i]).abs() <= tol,
                    "d {} / d {known} in {:?}: exact {} central {} (tolerance {tol})",
                    unknowns[i],
                    valve.mode(),
                    exact[i],
                    d2[i]
                );
            }
        }
    }
}
