//! Accuracy and work of Radau5 on smooth, stiff and very stiff problems.
mod common;
use common::*;
use stiff_ode::{Integrator, MAX_QUAD, Radau5, Settings};

fn solver(rtol: f64) -> Radau5<2> {
    Radau5::new(Settings {
        rtol,
        ..Settings::default()
    })
}

#[test]
fn order_five_on_smooth_problem() {
    // rtol sweep: error against the number of steps must fall like steps^-5
    let t_end = 10.0;
    let mut pts = Vec::new();
    for rtol in [1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10] {
        let mut s = solver(rtol);
        let mut y = [1.0, 0.0];
        let mut q = [0.0; MAX_QUAD];
        s.integrate(&mut Harmonic, 0.0, &mut y, &mut q, t_end)
            .unwrap();
        let err = ((y[0] - t_end.cos()).powi(2) + (y[1] + t_end.sin()).powi(2)).sqrt();
        let steps = s.stats().accepted as f64;
        println!("rtol {rtol:e}: steps {steps} err {err:e}");
        assert!(err < 50.0 * rtol, "global error {err:e} at rtol {rtol:e}");
        pts.push((steps.ln(), err.ln()));
    }
    // least-squares slope of ln(err) vs ln(steps)
    let n = pts.len() as f64;
    let mx = pts.iter().map(|p| p.0).sum::<f64>() / n;
    let my = pts.iter().map(|p| p.1).sum::<f64>() / n;
    let sxy: f64 = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    let sxx: f64 = pts.iter().map(|p| (p.0 - mx).powi(2)).sum();
    let slope = sxy / sxx;
    println!("slope {slope}");
    assert!((-6.5..=-4.0).contains(&slope), "observed order {}", -slope);
}

#[test]
fn stiff_linear_matches_exact_solution() {
    let mut sys = StiffLinear::new();
    let mut s = solver(1e-6);
    let mut y = StiffLinear::y0();
    let mut q = [0.0; MAX_QUAD];
    let t_end = 0.03;
    // check along the way too (several integrate calls, warm started)
    let mut t = 0.0;
    let mut worst: f64 = 0.0;
    for k in 1..=30 {
        let t1 = k as f64 * 1e-3;
        s.integrate(&mut sys, t, &mut y, &mut q, t1).unwrap();
        t = t1;
        let ex = StiffLinear::exact(t);
        for i in 0..2 {
            worst = worst.max((y[i] - ex[i]).abs() / (1.0 + ex[i].abs()));
        }
    }
    assert_eq!(t, t_end);
    let st = *s.stats();
    println!("{st:?} worst rel err {worst:e}");
    assert!(worst <= 2e-6, "relative error {worst:e}");
    assert!(st.accepted < 400, "too many steps: {st:?}");
    assert!(st.rhs_evals < 4000, "too many rhs evals: {st:?}");
}

#[test]
fn van_der_pol_stiff_few_hundred_steps() {
    let mut reference = [2.0, 0.0];
    let mut q = [0.0; MAX_QUAD];
    let mut r = solver(1e-11);
    r.integrate(
        &mut VanDerPol { eps: 1e-6 },
        0.0,
        &mut reference,
        &mut q,
        2.0,
    )
    .unwrap();
    let mut y = [2.0, 0.0];
    let mut s = solver(1e-6);
    s.integrate(&mut VanDerPol { eps: 1e-6 }, 0.0, &mut y, &mut q, 2.0)
        .unwrap();
    let st = *s.stats();
    println!("ref {reference:?} ({:?})\nsol {y:?} {st:?}", r.stats());
    // published reference (IVP test set "vdpol", eps = 1e-6, y0 = (2, 0), t = 2)
    assert!(
        (reference[0] - 1.706_167_732_170_5).abs() < 1e-8,
        "{reference:?}"
    );
    assert!(
        (reference[1] + 0.892_809_701_024_8).abs() < 1e-7,
        "{reference:?}"
    );
    for i in 0..2 {
        let rel = (y[i] - reference[i]).abs() / reference[i].abs();
        assert!(rel < 1e-4, "component {i}: rel err {rel:e}");
    }
    assert!(st.accepted < 1500, "{st:?}");
}

#[test]
fn robertson_published_values() {
    let mut s = Radau5::<3>::new(Settings {
        rtol: 1e-6,
        ..Settings::default()
    });
    let mut y = [1.0, 0.0, 0.0];
    let mut q = [0.0; MAX_QUAD];
    s.integrate(&mut Robertson, 0.0, &mut y, &mut q, 40.0)
        .unwrap();
    let st = *s.stats();
    println!("{y:?} {st:?}");
    // reference values at t = 40 (Hairer & Wanner, Robertson problem)
    let r = [0.715_827_068_719_3, 9.185_534_764e-6, 0.284_163_745_7];
    for i in 0..3 {
        let rel = (y[i] - r[i]).abs() / r[i];
        assert!(
            rel < 1e-5,
            "component {i}: {:e} vs {:e} (rel {rel:e})",
            y[i],
            r[i]
        );
    }
    assert!(st.accepted < 300, "{st:?}");
    // long-time run to t = 1e11 stays cheap (stiff decay over 11 decades)
    let mut y = [1.0, 0.0, 0.0];
    s.reset();
    s.reset_stats();
    s.integrate(&mut Robertson, 0.0, &mut y, &mut q, 1e11)
        .unwrap();
    println!("t=1e11: {y:?} {:?}", s.stats());
    assert!(s.stats().accepted < 1000);
    assert!((y[0] + y[1] + y[2] - 1.0).abs() < 1e-6);
}

#[test]
fn quadrature_of_known_integral() {
    // int_0^T cos^2 t dt = T/2 + sin(2T)/4
    let t_end = 7.0;
    let mut s = solver(1e-8);
    let mut y = [1.0, 0.0];
    let mut q = [0.0; MAX_QUAD];
    s.integrate(&mut Harmonic, 0.0, &mut y, &mut q, t_end)
        .unwrap();
    let exact = t_end / 2.0 + (2.0 * t_end).sin() / 4.0;
    println!("q {} exact {exact}", q[0]);
    assert!(
        (q[0] - exact).abs() < 20.0 * 1e-8 * exact,
        "{} vs {exact}",
        q[0]
    );
    assert_eq!(q[1], 0.0, "unused quadrature slots must be left alone");
}
