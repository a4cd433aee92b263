//! `fmi2GetDirectionalDerivative` against the analytic Jacobian of the toy, and its checks.

#[path = "support/recorder.rs"]
mod recorder;
#[path = "support/toy.rs"]
mod toy;

use toy::*;

fn dd(fmu: &Fmu, unknowns: &[u32], knowns: &[u32], seed: &[f64]) -> (u32, Vec<f64>) {
    let mut out = vec![f64::NAN; unknowns.len()];
    // SAFETY: live instance, arrays of the given lengths.
    let s = unsafe {
        fmi2GetDirectionalDerivative(
            fmu.c,
            unknowns.as_ptr(),
            unknowns.len(),
            knowns.as_ptr(),
            knowns.len(),
            seed.as_ptr(),
            out.as_mut_ptr(),
        )
    };
    (s, out)
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-7 * (1.0 + b.abs())
}

#[test]
fn matches_the_analytic_jacobian() {
    let fmu = Fmu::new("jac");
    fmu.init(0.0);
    let (k, u) = (1.7, 3.25);
    assert_eq!(fmu.set_real(K, k), OK);
    assert_eq!(fmu.set_real(U, u), OK);
    assert_eq!(fmu.step(0.0, 0.2), OK);
    let y_before = fmu.real(Y);

    // z = k*u + y: dz/du = k, dz/dk = u; y is a state: dy/du = dy/dk = 0.
    let (s, d) = dd(&fmu, &[Z, Y], &[U], &[1.0]);
    assert_eq!(s, OK);
    assert!(close(d[0], k) && d[1].abs() < 1e-9, "{d:?}");
    let (s, d) = dd(&fmu, &[Z], &[K], &[1.0]);
    assert_eq!(s, OK);
    assert!(close(d[0], u), "{d:?}");
    // Directional: seed (2, -0.5) over (u, k) gives 2k - 0.5u.
    let (s, d) = dd(&fmu, &[Z], &[U, K], &[2.0, -0.5]);
    assert_eq!(s, OK);
    assert!(close(d[0], 2.0 * k - 0.5 * u), "{d:?}");
    // A zero seed gives zero.
    let (s, d) = dd(&fmu, &[Z], &[U], &[0.0]);
    assert_eq!((s, d[0]), (OK, 0.0));

    // The instance is untouched: values and the next step are as without the derivative.
    assert_eq!(fmu.real(U), u);
    assert_eq!(fmu.real(K), k);
    assert_eq!(fmu.real(Y).to_bits(), y_before.to_bits());
    assert_eq!(fmu.step(0.2, 0.2), OK);
    assert_eq!(
        fmu.real(Y).to_bits(),
        lag(y_before, k, u, 1.0, 0.2).to_bits()
    );
}

#[test]
fn uses_a_one_sided_difference_at_a_bound() {
    let fmu = Fmu::new("bound");
    fmu.init(0.0);
    assert_eq!(fmu.set_real(K, 1.5), OK);
    assert_eq!(fmu.set_real(U, 100.0), OK); // the max of u
    let (s, d) = dd(&fmu, &[Z], &[U], &[1.0]);
    assert_eq!(s, OK, "{:?}", fmu.log());
    assert!(close(d[0], 1.5), "{d:?}");
}

#[test]
fn fixed_parameters_are_knowns_only_in_initialization_mode() {
    let fmu = Fmu::new("init");
    // SAFETY: live instance.
    unsafe {
        assert_eq!(fmi2SetupExperiment(fmu.c, 0, 0.0, 0.0, 0, 0.0), OK);
        assert_eq!(fmi2EnterInitializationMode(fmu.c), OK);
    }
    let (s, d) = dd(&fmu, &[Z], &[TAU], &[1.0]);
    assert_eq!((s, d[0]), (OK, 0.0));
    // SAFETY: live instance.
    unsafe { assert_eq!(fmi2ExitInitializationMode(fmu.c), OK) };
    let (s, _) = dd(&fmu, &[Z], &[TAU], &[1.0]);
    assert_eq!(s, ERROR);
    fmu.assert_error_logged(&[
        "fmi2GetDirectionalDerivative",
        "vKnown_ref: tau (fixed parameter)",
    ]);
}

#[test]
fn bad_references_and_seeds_are_refused() {
    for (unknowns, knowns, seed, needle) in [
        (
            vec![99],
            vec![U],
            vec![1.0],
            "vUnknown_ref: unknown value reference 99",
        ),
        (
            vec![Z],
            vec![99],
            vec![1.0],
            "vKnown_ref: unknown value reference 99",
        ),
        (
            vec![U],
            vec![U],
            vec![1.0],
            "vUnknown_ref: u (continuous input) is not an output",
        ),
        (
            vec![Z],
            vec![Y],
            vec![1.0],
            "vKnown_ref: y (continuous output) is not an input",
        ),
        (vec![Z], vec![U], vec![f64::NAN], "dvKnown for u = NaN"),
    ] {
        let fmu = Fmu::new("bad");
        fmu.init(0.0);
        let (s, _) = dd(&fmu, &unknowns, &knowns, &seed);
        assert_eq!(s, ERROR, "{needle}");
        fmu.assert_error_logged(&["fmi2GetDirectionalDerivative", needle]);
    }
}
