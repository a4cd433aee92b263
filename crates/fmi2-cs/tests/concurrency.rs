//! Many instances in one process are independent, also on threads at the same time.

#[path = "support/recorder.rs"]
mod recorder;
#[path = "support/toy.rs"]
mod toy;

use toy::*;

/// A run of `n` steps with gain `k`; returns the bits of y after each step.
fn run(fmu: &Fmu, k: f64, n: u32) -> Vec<u64> {
    fmu.init(0.0);
    assert_eq!(fmu.set_real(K, k), OK);
    assert_eq!(fmu.set_real(U, 1.0), OK);
    (0..n)
        .map(|i| {
            assert_eq!(fmu.step(f64::from(i) * 0.01, 0.01), OK);
            fmu.real(Y).to_bits()
        })
        .collect()
}

#[test]
fn two_instances_are_independent() {
    let a = Fmu::new("a");
    let b = Fmu::new("b");
    assert_eq!(a.set_real(TAU, 0.5), OK);
    let ya = run(&a, 2.0, 50);
    let yb = run(&b, -1.0, 50);
    assert_ne!(ya, yb);
    // b's parameter is still the start value, a's messages do not go to b's logger.
    assert_eq!(b.real(TAU), 1.0);
    assert_eq!(a.set_real(U, f64::NAN), ERROR);
    assert!(b.log().is_empty());
    assert!(!a.log().is_empty());
    // Freeing a does not disturb b.
    drop(a);
    assert_eq!(b.step(0.5, 0.01), OK);
    let fresh = Fmu::new("fresh");
    assert_eq!(
        run(&fresh, -1.0, 50),
        yb,
        "a new instance reproduces b's run"
    );
}

#[test]
fn instances_step_on_two_threads_at_once() {
    let expected: Vec<Vec<u64>> = [0.5, 3.0]
        .iter()
        .map(|&k| run(&Fmu::new("seq"), k, 20_000))
        .collect();
    let handles: Vec<_> = [0.5, 3.0]
        .into_iter()
        .map(|k| {
            let fmu = Fmu::new("thread");
            std::thread::spawn(move || run(&fmu, k, 20_000))
        })
        .collect();
    let got: Vec<Vec<u64>> = handles.into_iter().map(|h| h.join().unwrap()).collect();
    assert_eq!(got, expected);
}

#[test]
fn an_instance_can_move_between_threads() {
    fn assert_send<T: Send>() {}
    assert_send::<fmi2_cs::Instance<Toy>>();
    let fmu = Fmu::new("mover");
    fmu.init(0.0);
    let fmu = std::thread::spawn(move || {
        assert_eq!(fmu.step(0.0, 0.1), OK);
        fmu
    })
    .join()
    .unwrap();
    assert_eq!(fmu.step(0.1, 0.1), OK);
}
