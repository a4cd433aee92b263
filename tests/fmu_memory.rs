//! Resident memory of the process stays flat while the built valve library works through its
//! C API: over 10^6 `fmi2DoStep` calls on one instance (with input steps every 1000 steps and a
//! state save/serialize/restore every 10 000), and over 10^4 instantiate/initialize/step/free
//! cycles (each leaving an FMU state for `fmi2FreeInstance` to free).
//!
//! Memory is VmRSS from /proc/self/status, measured after a warm-up of a tenth of the run (so
//! that the allocator's pools, the lazily loaded pages of the library and the test harness
//! have settled) and at the end. The bound, 1 MiB of growth, is generous against allocator
//! noise (a few pages) and still catches any leak that matters: 100 bytes per cycle over the
//! 9000 measured cycles, or 1 byte per step over the 900 000 measured steps, would exceed it.
//! (valgrind's definite-leak check in scripts/reliability complements this.)

mod common;
#[path = "common/reliability/mod.rs"]
mod reliability;

use std::sync::Mutex;
use std::time::Instant;

use fmi2_cs::Status;
use reliability::c_fmu::{CFmu, vr};
use reliability::reference::P_U0;

/// Allowed growth of VmRSS after the warm-up, KiB.
const BOUND_KIB: u64 = 1024;

/// The measurements must not overlap (they share the process's memory).
static SERIAL: Mutex<()> = Mutex::new(());

/// VmRSS of this process, KiB.
fn rss_kib() -> u64 {
    let status = std::fs::read_to_string("/proc/self/status").expect("/proc/self/status");
    status
        .lines()
        .find_map(|l| l.strip_prefix("VmRSS:"))
        .and_then(|v| v.trim().trim_end_matches("kB").trim().parse().ok())
        .expect("VmRSS in /proc/self/status")
}

/// A smaller run in debug builds (the fast test run is in release).
fn scaled(n: u64) -> u64 {
    if cfg!(debug_assertions) { n / 10 } else { n }
}

#[test]
fn rss_is_flat_over_a_million_steps() {
    let _serial = SERIAL.lock().unwrap_or_else(|e| e.into_inner());
    let steps = scaled(1_000_000);
    let warm_up = steps / 10;
    let f = CFmu::new();
    f.init(P_U0);
    let h = 1e-4;
    let mut t = 0.0;
    let mut before = 0;
    let started = Instant::now();
    for k in 0..steps {
        if k == warm_up {
            before = rss_kib();
        }
        if k % 1000 == 0 {
            let p = if (k / 1000) % 2 == 0 { 14.1e6 } else { P_U0 };
            assert_eq!(f.set_real(&[vr("p_u")], &[p]), Status::Ok);
        }
        if k % 10_000 == 5000 {
            let (s, mut saved) = f.get_state();
            assert_eq!(s, Status::Ok);
            let (s, bytes) = f.serialize(saved);
            assert_eq!(s, Status::Ok);
            let (s, mut back) = f.deserialize(&bytes);
            assert_eq!(s, Status::Ok);
            assert_eq!(f.set_state(back), Status::Ok);
            assert_eq!(f.free_state(&mut saved), Status::Ok);
            assert_eq!(f.free_state(&mut back), Status::Ok);
        }
        assert_eq!(f.do_step(t, h), Status::Ok);
        t += h;
    }
    let after = rss_kib();
    let growth = after.saturating_sub(before);
    println!(
        "{steps} steps in {:?}: VmRSS {before} KiB after {warm_up} steps, {after} KiB at the end: \
         growth {growth} KiB (bound {BOUND_KIB} KiB)",
        started.elapsed()
    );
    f.assert_no_violations();
    assert!(
        growth < BOUND_KIB,
        "VmRSS grew by {growth} KiB over {steps} steps"
    );
}

#[test]
fn rss_is_flat_over_ten_thousand_instances() {
    let _serial = SERIAL.lock().unwrap_or_else(|e| e.into_inner());
    let cycles = scaled(10_000);
    let warm_up = cycles / 10;
    let mut before = 0;
    let started = Instant::now();
    for k in 0..cycles {
        if k == warm_up {
            before = rss_kib();
        }
        let f = CFmu::new();
        f.init(P_U0);
        assert_eq!(f.set_real(&[vr("p_u")], &[14.1e6]), Status::Ok);
        for i in 0..5 {
            assert_eq!(f.do_step(f64::from(i) * 1e-4, 1e-4), Status::Ok);
        }
        // Left for fmi2FreeInstance to free.
        let (s, _state) = f.get_state();
        assert_eq!(s, Status::Ok);
        f.assert_no_violations();
    }
    let after = rss_kib();
    let growth = after.saturating_sub(before);
    println!(
        "{cycles} instantiate/initialize/step/free cycles in {:?}: VmRSS {before} KiB after \
         {warm_up}, {after} KiB at the end: growth {growth} KiB (bound {BOUND_KIB} KiB)",
        started.elapsed()
    );
    assert!(
        growth < BOUND_KIB,
        "VmRSS grew by {growth} KiB over {cycles} cycles"
    );
}
