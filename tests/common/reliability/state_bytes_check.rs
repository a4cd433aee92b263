//! Arbitrary bytes against `fmi2DeSerializeFMUstate` of any FMU model `M` of the workspace
//! (safe Rust API, Co-Simulation), and the
//! byte layout of serialized states (crates/fmi2-cs/src/state_bytes.rs) for building foreign
//! and corrupted states.
//!
//! Shared, by `#[path]`, between `tests/fmu_state_bytes.rs` (the committed cases of
//! `tests/cases/state_bytes/`) and the fuzz target `fuzz/fuzz_targets/state_bytes.rs`; it
//! depends on nothing but `fmi2_cs`.
//!
//! [`check`] frames its input in one of four ways (by the first byte), so that the fuzzer
//! reaches every stage of the decoder: the layer's header and checksum, the model's JSON
//! payload, and the integrator's warm-start words inside it:
//!
//! * 0: the bytes as they are;
//! * 1: the bytes as the model payload, inside a genuine header with length and CRC fixed;
//! * 2: `(position, xor)` edits of a genuine state, CRC fixed afterwards;
//! * 3: the same edits, CRC not fixed.
//!
//! Properties: nothing panics; refused bytes give `fmi2Error`, a log naming the function and
//! the reason, and leave the model exactly as it was; bytes whose checksum does not match are
//! always refused; an accepted state can be restored, and then every Real reads back finite,
//! every input and parameter inside its declared range, and a step either succeeds with finite
//! outputs or is discarded or refused with a logged reason.

use fmi2_cs::{Causality, Fmi2Model, FmuState, Instance, MachineState, Status, VarType};

/// Offsets of a serialized state's fields (format version 1).
#[derive(Debug, Clone, Copy)]
pub struct Layout {
    /// Offset of the format version (`u32`).
    pub version: usize,
    /// Range of the GUID text.
    pub guid: (usize, usize),
    /// Range of the model identifier text.
    pub identifier: (usize, usize),
    /// Offset of the state machine code.
    pub state_code: usize,
    /// Offset of the flags byte.
    pub flags: usize,
    /// Offset of the time (`f64`).
    pub time: usize,
    /// Offset of the payload length (`u64`).
    pub payload_len: usize,
    /// Range of the model payload.
    pub payload: (usize, usize),
}

fn u32_at(b: &[u8], at: usize) -> usize {
    u32::from_le_bytes(b[at..at + 4].try_into().expect("4 bytes")) as usize
}

impl Layout {
    /// The layout of genuine bytes `b`.
    pub fn of(b: &[u8]) -> Layout {
        let m = u32_at(b, 12);
        let g = u32_at(b, 16 + m);
        let a = 20 + m + g;
        Layout {
            version: 8,
            identifier: (16, 16 + m),
            guid: (20 + m, a),
            state_code: a,
            flags: a + 2,
            time: a + 3,
            payload_len: a + 43,
            payload: (a + 51, b.len() - 4),
        }
    }
}

/// Rewrites the last four bytes with the CRC-32 of the others.
pub fn fix_crc(b: &mut [u8]) {
    let n = b.len() - 4;
    let crc = fmi2_cs::state_bytes::crc32(&b[..n]);
    b[n..].copy_from_slice(&crc.to_le_bytes());
}

/// Genuine bytes with the model payload replaced by `payload` (length and CRC fixed).
pub fn with_payload(genuine: &[u8], payload: &[u8]) -> Vec<u8> {
    let l = Layout::of(genuine);
    let mut b = genuine[..l.payload.0].to_vec();
    b[l.payload_len..l.payload_len + 8].copy_from_slice(&(payload.len() as u64).to_le_bytes());
    b.extend_from_slice(payload);
    b.extend_from_slice(&[0; 4]);
    fix_crc(&mut b);
    b
}

/// An instance in the middle of a run (the Reals `before` set before initialization, `after`
/// after it, then 20 steps of 0.1 ms), its saved state and that state's genuine bytes.
pub struct Base<M: Fmi2Model> {
    /// The instance (restored to `state` before each check).
    pub fmu: Instance<M>,
    /// The saved state.
    pub state: FmuState<M>,
    /// `fmi2SerializeFMUstate` of `state`.
    pub bytes: Vec<u8>,
    /// The model payload of `state` (its `Fmi2Model::serialize_state`).
    pub model_bytes: Vec<u8>,
}

impl<M: Fmi2Model> Base<M> {
    /// Builds the base instance; panics if the model does not run so.
    pub fn new(before: &[(&str, f64)], after: &[(&str, f64)]) -> Self {
        let mut fmu =
            Instance::<M>::new_with_memory_log("bytes", M::GUID, None, false).expect("instantiate");
        let set = |fmu: &mut Instance<M>, values: &[(&str, f64)]| {
            values
                .iter()
                .map(|(name, x)| fmu.set_real(&[vr::<M>(name)], &[*x]))
                .collect::<Vec<_>>()
        };
        let mut ok = vec![fmu.setup_experiment(None, 0.0, None)];
        ok.extend(set(&mut fmu, before));
        ok.push(fmu.enter_initialization_mode());
        ok.push(fmu.exit_initialization_mode());
        ok.extend(set(&mut fmu, after));
        assert!(
            ok.iter().all(|s| *s == Status::Ok),
            "{ok:?} {:?}",
            fmu.take_log()
        );
        for k in 0..20 {
            assert_eq!(fmu.do_step(f64::from(k) * 1e-4, 1e-4, false), Status::Ok);
        }
        let state = fmu.get_fmu_state().expect("get state");
        let bytes = fmu.serialize_fmu_state(&state).expect("serialize");
        let model_bytes = state.model().serialize_state();
        Base {
            fmu,
            state,
            bytes,
            model_bytes,
        }
    }
}

/// Value reference of the variable `name` of `M`.
pub fn vr<M: Fmi2Model>(name: &str) -> u32 {
    M::VARIABLES
        .iter()
        .find(|v| v.name == name)
        .unwrap_or_else(|| panic!("no variable {name}"))
        .vr
}

/// Applies `(u16 position, u8 xor)` edits from `edits` to a copy of `genuine`.
fn edited(genuine: &[u8], edits: &[u8]) -> Vec<u8> {
    let mut b = genuine.to_vec();
    for e in edits.chunks_exact(3) {
        let at = usize::from(u16::from_le_bytes([e[0], e[1]])) % b.len();
        b[at] ^= e[2];
    }
    b
}

/// What [`check`] saw.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Outcome {
    /// Refused with `fmi2Error`; the reason logged.
    Refused(String),
    /// Accepted, restored and stepped.
    Accepted,
}

/// Runs one input (see the module documentation); panics on a violated property.
pub fn check<M: Fmi2Model>(base: &mut Base<M>, data: &[u8]) -> Outcome {
    let (framing, body) = match data.split_first() {
        Some((f, body)) => (f % 4, body),
        None => (0, data),
    };
    let bytes = match framing {
        0 => body.to_vec(),
        1 => with_payload(&base.bytes, body),
        2 => {
            let mut b = edited(&base.bytes, body);
            fix_crc(&mut b);
            b
        }
        _ => edited(&base.bytes, body),
    };
    assert_eq!(base.fmu.set_fmu_state(&base.state), Status::Ok);
    base.fmu.take_log();
    let result = base.fmu.deserialize_fmu_state(&bytes);
    let log = base.fmu.take_log();
    let state = match result {
        Err(status) => {
            assert_eq!(status, Status::Error, "refusal status; log {log:?}");
            let reason = log
                .iter()
                .find(|r| {
                    r.status == Status::Error
                        && r.message.starts_with("fmi2DeSerializeFMUstate: refused")
                })
                .unwrap_or_else(|| panic!("refusal without its reason: {log:?}"))
                .message
                .clone();
            assert_eq!(base.fmu.machine_state(), MachineState::Error);
            assert!(
                base.fmu.model().serialize_state() == base.model_bytes,
                "a refused state changed the model"
            );
            return Outcome::Refused(reason);
        }
        Ok(state) => state,
    };
    if framing == 3 {
        assert_eq!(
            bytes, base.bytes,
            "bytes with a wrong checksum were accepted"
        );
    }
    assert_eq!(base.fmu.set_fmu_state(&state), Status::Ok);
    check_accepted(&mut base.fmu);
    Outcome::Accepted
}

/// The checks of an accepted, restored state: readable values finite and in range, a step
/// either fine or explained.
fn check_accepted<M: Fmi2Model>(fmu: &mut Instance<M>) {
    let state = fmu.machine_state();
    assert_ne!(state, MachineState::Fatal);
    for v in M::VARIABLES {
        if v.ty != VarType::Real {
            continue;
        }
        let mut x = [0.0];
        let status = fmu.get_real(&[v.vr], &mut x);
        let log = fmu.take_log();
        if status != Status::Ok {
            assert_eq!(status, Status::Error, "{}: {log:?}", v.name);
            assert!(
                log.iter().any(|r| r.message.starts_with("fmi2GetReal:")),
                "{log:?}"
            );
            // Reading failed: back to the accepted state for the other variables.
            continue;
        }
        assert!(x[0].is_finite(), "{} = {} read with fmi2OK", v.name, x[0]);
        if matches!(v.causality, Causality::Input | Causality::Parameter) {
            assert!(
                x[0] >= v.min && x[0] <= v.max,
                "{} = {} read with fmi2OK, outside its range [{}, {}]",
                v.name,
                x[0],
                v.min,
                v.max
            );
        }
    }
    if fmu.machine_state() != MachineState::StepComplete {
        return;
    }
    let t = fmu.time();
    let status = fmu.do_step(t, 1e-4, false);
    let log = fmu.take_log();
    assert_ne!(status, Status::Fatal, "{log:?}");
    if status != Status::Ok {
        assert!(
            log.iter()
                .any(|r| r.status == status && r.message.starts_with("fmi2DoStep:")),
            "{status} without a reason: {log:?}"
        );
        return;
    }
    for v in M::VARIABLES {
        if v.ty == VarType::Real && v.causality == Causality::Output {
            let mut x = [0.0];
            let status = fmu.get_real(&[v.vr], &mut x);
            assert_eq!(status, Status::Ok, "{}: {:?}", v.name, fmu.take_log());
            assert!(
                x[0].is_finite(),
                "{} = {} after a step with fmi2OK",
                v.name,
                x[0]
            );
        }
    }
}

/// Writes a seed corpus and a dictionary for the fuzz target `state_bytes` on `M` (for
/// scripts/reliability, through the ignored tests `write_fuzz_seeds`): into the directory
/// `FUZZ_SEEDS_DIR` the genuine state of `base` framed as it is (framing 0), its payload and
/// the payloads of three other stages (instantiated; in initialization mode with `before`
/// set; after a first step of 1 ms) in framing 1, and empty edit lists (framings 2 and 3);
/// into the file `FUZZ_DICT` every JSON key of the payload and a few number spellings.
pub fn write_fuzz_seeds<M: Fmi2Model>(base: &Base<M>, before: &[(&str, f64)]) {
    let var = |name: &str| {
        std::env::var(name).unwrap_or_else(|_| panic!("{name} is not set (scripts/reliability)"))
    };
    let (dir, dict_path) = (var("FUZZ_SEEDS_DIR"), var("FUZZ_DICT"));
    std::fs::create_dir_all(&dir).expect("corpus dir");
    let framed = |framing: u8, body: &[u8]| [&[framing][..], body].concat();
    let mut seeds = vec![
        framed(0, &base.bytes),
        framed(1, &base.model_bytes),
        vec![2, 0, 0, 0],
        vec![3, 0, 0, 0],
    ];
    let mut i =
        Instance::<M>::new_with_memory_log("seed", M::GUID, None, false).expect("instantiate");
    seeds.push(framed(1, &i.model().serialize_state()));
    i.setup_experiment(None, 0.0, None);
    for (name, x) in before {
        i.set_real(&[vr::<M>(name)], &[*x]);
    }
    i.enter_initialization_mode();
    seeds.push(framed(1, &i.model().serialize_state()));
    i.exit_initialization_mode();
    i.do_step(0.0, 1e-3, false);
    seeds.push(framed(1, &i.model().serialize_state()));
    for (k, s) in seeds.iter().enumerate() {
        std::fs::write(format!("{dir}/seed{k}"), s).expect("write seed");
    }
    let text = String::from_utf8_lossy(&base.model_bytes).into_owned();
    let mut keys: Vec<&str> = text.split('"').skip(1).step_by(2).collect();
    keys.sort_unstable();
    keys.dedup();
    let mut dict = format!(
        "# JSON keys of the state payload of {} (state_bytes_check::write_fuzz_seeds)\n",
        M::MODEL_IDENTIFIER
    );
    for k in keys {
        dict.push_str(&format!("\"\\\"{k}\\\"\"\n"));
    }
    for t in [
        "null",
        "true",
        "false",
        "-0.0",
        "1e308",
        "-1e308",
        "5e-324",
        "18446744073709551615",
    ] {
        dict.push_str(&format!("\"{t}\"\n"));
    }
    std::fs::write(&dict_path, dict).expect("write dict");
}

/// Declares the test `random_state_bytes_are_refused_or_restored_sanely` for the model type
/// `$model` with a [`Base`] of `$before` and `$after`: `$cases` seeded inputs to [`check`],
/// a quarter in each framing (random bytes; the genuine payload with bits flipped, inside a
/// genuine header; edits with and without the checksum fixed). Some must be accepted and
/// some refused. Also the ignored test `write_fuzz_seeds` ([`write_fuzz_seeds`] of the same
/// base). The including crate has the modules `state_bytes_check` and `prng`
/// (`tests/common/reliability/`).
#[allow(unused_macros)]
macro_rules! state_bytes_suite {
    ($model:ty, $before:expr, $after:expr, $cases:expr) => {
        #[test]
        #[ignore = "writes the fuzz seeds of FUZZ_SEEDS_DIR and FUZZ_DICT; run by scripts/reliability"]
        fn write_fuzz_seeds() {
            let base = state_bytes_check::Base::<$model>::new($before, $after);
            state_bytes_check::write_fuzz_seeds(&base, $before);
        }

        #[test]
        fn random_state_bytes_are_refused_or_restored_sanely() {
            let mut base = state_bytes_check::Base::<$model>::new($before, $after);
            let (mut accepted, mut refused) = (0u64, 0u64);
            for seed in 0..$cases {
                let mut rng = prng::Rng::new(seed);
                let framing = rng.below(4) as u8;
                let body = match framing {
                    0 => {
                        let n = rng.below(200) as usize;
                        rng.bytes(n)
                    }
                    1 => {
                        let mut p = base.model_bytes.clone();
                        for _ in 0..1 + rng.below(4) {
                            let i = rng.below(p.len() as u64) as usize;
                            p[i] ^= 1 << rng.below(8);
                        }
                        p
                    }
                    _ => {
                        let n = 3 * (1 + rng.below(4) as usize);
                        rng.bytes(n)
                    }
                };
                let data = [&[framing][..], &body].concat();
                let outcome = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
                    state_bytes_check::check(&mut base, &data)
                }));
                match outcome {
                    Ok(state_bytes_check::Outcome::Accepted) => accepted += 1,
                    Ok(state_bytes_check::Outcome::Refused(_)) => refused += 1,
                    Err(_) => panic!("seed {seed} (framing {framing}) fails (message above)"),
                }
            }
            println!(
                "{} state byte strings: {accepted} accepted and stepped, {refused} refused",
                $cases
            );
            assert!(
                accepted > 0 && refused > 0,
                "{accepted} accepted, {refused} refused"
            );
        }
    };
}
