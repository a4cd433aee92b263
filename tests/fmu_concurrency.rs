//! Concurrency through the C API of the built valve library: 16 instances stepped from 8
//! threads give results bit-identical to the same 16 runs done one after the other on one
//! thread. Each instance has its own seeded input schedule (steps of the inlet and outlet
//! pressures and of the needle, input ramps), saves and restores its state, and round-trips
//! it through bytes on the way; the instances move between threads from phase to phase, so
//! that neither shared nor thread-bound state in the FMU could go unnoticed.

mod common;
#[path = "common/reliability/mod.rs"]
mod reliability;

use std::sync::Mutex;

use fmi2_cs::Status;
use reliability::c_fmu::{CFmu, bits, vr};
use reliability::prng::Rng;

const INSTANCES: usize = 16;
const THREADS: usize = 8;
const PHASES: usize = 4;
const STEPS_PER_PHASE: usize = 60;
const H: f64 = 1e-4;

/// One instance's run: its instance, its schedule's generator, its time and trace so far.
struct Run {
    f: CFmu,
    rng: Rng,
    t: f64,
    trace: Vec<Vec<u64>>,
}

impl Run {
    fn new(i: usize) -> Run {
        let f = CFmu::new();
        let mut rng = Rng::new(1000 + i as u64);
        f.init(rng.range(1e6, 20e6));
        Run {
            f,
            rng,
            t: 0.0,
            trace: Vec::new(),
        }
    }

    /// One phase of the schedule.
    fn phase(&mut self) {
        let f = &self.f;
        for k in 0..STEPS_PER_PHASE {
            match self.rng.below(20) {
                0 => assert_eq!(
                    f.set_real(&[vr("p_u")], &[self.rng.range(0.0, 30e6)]),
                    Status::Ok
                ),
                1 => assert_eq!(
                    f.set_real(&[vr("p_d")], &[self.rng.range(0.0, 10e6)]),
                    Status::Ok
                ),
                2 => assert_eq!(
                    f.set_real(&[vr("h_c")], &[self.rng.range(0.0, 3.9e-3)]),
                    Status::Ok
                ),
                // A slow opening ramp (at most 2.4 um over the whole run: stays in range).
                3 => assert_eq!(f.set_input_derivative(vr("h_c"), 1, 1e-4), Status::Ok),
                _ => {}
            }
            if k == STEPS_PER_PHASE / 2 {
                // Save, step, restore through bytes, step again: the same outputs.
                let (s, saved) = f.get_state();
                assert_eq!(s, Status::Ok);
                let (s, bytes) = f.serialize(saved);
                assert_eq!(s, Status::Ok);
                assert_eq!(f.do_step(self.t, H), Status::Ok);
                let once = bits(&f.outputs());
                let (s, back) = f.deserialize(&bytes);
                assert_eq!(s, Status::Ok);
                assert_eq!(f.set_state(back), Status::Ok);
                assert_eq!(f.do_step(self.t, H), Status::Ok);
                assert_eq!(bits(&f.outputs()), once, "replay after restore differs");
                let (mut a, mut b) = (saved, back);
                assert_eq!(f.free_state(&mut a), Status::Ok);
                assert_eq!(f.free_state(&mut b), Status::Ok);
            } else {
                assert_eq!(f.do_step(self.t, H), Status::Ok, "{:?}", f.take_log());
            }
            self.t += H;
            self.trace.push(bits(&f.outputs()));
        }
    }
}

/// 16 instances on 8 threads, bit-identical to the sequential runs.
#[test]
fn sixteen_instances_on_eight_threads_match_sequential_runs() {
    // Sequential: every run from start to end, one after the other.
    let sequential: Vec<Vec<Vec<u64>>> = (0..INSTANCES)
        .map(|i| {
            let mut r = Run::new(i);
            for _ in 0..PHASES {
                r.phase();
            }
            r.trace
        })
        .collect();

    // Concurrent: created on their threads; in each phase the 8 threads run at once, thread k
    // the instances (k + phase) % 8 and that + 8, so every instance changes thread each phase.
    let runs: Vec<Mutex<Option<Run>>> = (0..INSTANCES).map(|_| Mutex::new(None)).collect();
    std::thread::scope(|s| {
        for k in 0..THREADS {
            let runs = &runs;
            s.spawn(move || {
                for i in [k, k + THREADS] {
                    *runs[i].lock().unwrap() = Some(Run::new(i));
                }
            });
        }
    });
    for phase in 0..PHASES {
        std::thread::scope(|s| {
            for k in 0..THREADS {
                let runs = &runs;
                s.spawn(move || {
                    let first = (k + phase) % THREADS;
                    let mut mine: Vec<Run> = [first, first + THREADS]
                        .iter()
                        .map(|&i| runs[i].lock().unwrap().take().expect("run present"))
                        .collect();
                    for r in &mut mine {
                        r.phase();
                    }
                    for (r, i) in mine.into_iter().zip([first, first + THREADS]) {
                        *runs[i].lock().unwrap() = Some(r);
                    }
                });
            }
        });
    }
    for (i, (run, want)) in runs.into_iter().zip(&sequential).enumerate() {
        let run = run.into_inner().unwrap().expect("run present");
        run.f.assert_no_violations();
        assert_eq!(run.trace.len(), PHASES * STEPS_PER_PHASE);
        assert!(
            run.trace == *want,
            "instance {i}: the concurrent run differs from the sequential one"
        );
    }
}
