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
