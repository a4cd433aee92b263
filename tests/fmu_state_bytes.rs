//! Serialized FMU states through the C API of the built valve library.
//!
//! * The round trip is bit-exact: at every stage of a run (before initialization, during it,
//!   in the middle of a transient, on a ramp, after a discarded step, after termination) the
//!   bytes deserialize, in the same and in a fresh instance, into a state that serializes to
//!   the same bytes and continues with bit-identical outputs to the run that never left.
//! * Truncated, extended, bit-flipped (every bit of the header's fields and of a few payload
//!   positions, plus random flips), empty, random and foreign bytes (another GUID, format
//!   version, model identifier, payload layout) are refused with `fmi2Error` and a log naming
//!   the reason, and leave the instance unchanged: its outputs equal those of an untouched
//!   twin, the target `*FMUstate` is unchanged, and after restoring it the following steps
//!   are bit-identical to the twin's.
//! * The committed fuzzer cases of `tests/cases/state_bytes/` still pass
//!   (`tests/common/reliability/state_bytes_check.rs`).

mod common;
#[path = "common/reliability/mod.rs"]
mod reliability;

use fmi2_cs::Status;
use fmi2_cs::sys;
use reliability::c_fmu::{CFmu, bits, vr};
use reliability::prng::Rng;
use reliability::reference::P_U0;
use reliability::state_bytes_check::{self as sbc, Layout, fix_crc, with_payload};

/// Steps of a continuation, and their size.
const CONTINUE: usize = 12;
const H: f64 = 1e-4;

/// Continues from stepComplete at time `t`: the inlet falls to 4 MPa, then the needle opens;
/// output bits after every step.
fn continuation(f: &CFmu, t: f64) -> Vec<Vec<u64>> {
    let mut trace = vec![bits(&f.outputs())];
    for k in 0..CONTINUE {
        if k == 0 {
            assert_eq!(f.set_real(&[vr("p_u")], &[4.1e6]), Status::Ok);
        }
        if k == 6 {
            assert_eq!(f.set_real(&[vr("h_c")], &[3.5e-3]), Status::Ok);
        }
        let s = f.do_step(t + k as f64 * H, H);
        assert_eq!(s, Status::Ok, "step {k}: {:?}", f.take_log());
        trace.push(bits(&f.outputs()));
    }
    trace
}

/// A stage of a run at which the state is saved.
#[derive(Debug, Clone, Copy)]
enum Stage {
    Instantiated,
    InitializationMode,
    Initialized,
    Transient,
    Ramp,
    StepFailed,
    Terminated,
}

/// Drives `f` to `stage`; returns the time.
fn drive(f: &CFmu, stage: Stage) -> f64 {
    if matches!(stage, Stage::Instantiated) {
        return 0.0;
    }
    assert_eq!(f.setup(0.0), Status::Ok);
    assert_eq!(f.set_real(&[vr("p_u")], &[P_U0]), Status::Ok);
    assert_eq!(f.enter(), Status::Ok);
    if matches!(stage, Stage::InitializationMode) {
        return 0.0;
    }
    assert_eq!(f.exit(), Status::Ok);
    if matches!(stage, Stage::Initialized) {
        return 0.0;
    }
    assert_eq!(f.set_real(&[vr("p_u")], &[14.1e6]), Status::Ok);
    for k in 0..7 {
        assert_eq!(f.do_step(f64::from(k) * H, H), Status::Ok);
    }
    let t = 7.0 * H;
    match stage {
        Stage::Ramp => {
            assert_eq!(f.set_input_derivative(vr("p_d"), 1, 2e9), Status::Ok);
            assert_eq!(f.set_input_derivative(vr("h_c"), 2, -10.0), Status::Ok);
        }
        Stage::StepFailed => {
            assert_eq!(f.set_input_derivative(vr("p_u"), 1, -1e12), Status::Ok);
            assert_eq!(f.do_step(t, 1.0), Status::Discard);
        }
        Stage::Terminated => assert_eq!(f.terminate(), Status::Ok),
        _ => {}
    }
    f.take_log();
    t
}

/// What happens after the save point: into stepComplete if needed, then the continuation;
/// for stepFailed and terminated the outputs and the step status only.
fn after(f: &CFmu, stage: Stage, t: f64) -> Vec<Vec<u64>> {
    match stage {
        Stage::Instantiated => {
            f.init(P_U0);
            continuation(f, 0.0)
        }
        Stage::InitializationMode => {
            assert_eq!(f.exit(), Status::Ok);
            continuation(f, 0.0)
        }
        Stage::StepFailed => {
            let mut v = 0;
            // SAFETY: live instance, a valid slot.
            let s = unsafe {
                (reliability::c_fmu::lib().fmi2GetStatus)(
                    f.c,
                    sys::fmi2StatusKind_fmi2DoStepStatus,
                    &mut v,
                )
            };
            assert_eq!(
                (s, v),
                (sys::fmi2Status_fmi2OK, sys::fmi2Status_fmi2Discard)
            );
            vec![bits(&f.outputs())]
        }
        Stage::Terminated => vec![bits(&f.outputs())],
        _ => continuation(f, t),
    }
}

/// The round trip at every stage, in the same instance and in a fresh one.
#[test]
fn round_trip_is_bit_exact_at_every_stage() {
    for stage in [
        Stage::Instantiated,
        Stage::InitializationMode,
        Stage::Initialized,
        Stage::Transient,
        Stage::Ramp,
        Stage::StepFailed,
        Stage::Terminated,
    ] {
        let a = CFmu::new();
        let t = drive(&a, stage);
        let (s, saved) = a.get_state();
        assert_eq!(s, Status::Ok);
        let (s, bytes) = a.serialize(saved);
        assert_eq!(s, Status::Ok);
        let without = after(&a, stage, t);

        // The same instance, from its own bytes.
        let (s, back) = a.deserialize(&bytes);
        assert_eq!(s, Status::Ok, "{stage:?}: {:?}", a.take_log());
        assert_eq!(
            a.serialize(back).1,
            bytes,
            "{stage:?}: serialize(deserialize(b)) != b"
        );
        assert_eq!(a.set_state(back), Status::Ok);
        assert!(
            after(&a, stage, t) == without,
            "{stage:?}: restored run differs (same instance)"
        );

        // A fresh instance, as after reading the bytes from a file in another process.
        let b = CFmu::new();
        let (s, back) = b.deserialize(&bytes);
        assert_eq!(s, Status::Ok, "{stage:?}: {:?}", b.take_log());
        assert_eq!(b.set_state(back), Status::Ok);
        assert!(
            after(&b, stage, t) == without,
            "{stage:?}: restored run differs (fresh instance)"
        );
        a.assert_no_violations();
        b.assert_no_violations();
    }
}

/// One instance in the middle of a transient with its saved state and bytes, and what its
/// untouched twin reads and does from there.
struct Refusals {
    a: CFmu,
    saved: sys::fmi2FMUstate,
    bytes: Vec<u8>,
    t: f64,
    twin_outputs: Vec<u64>,
    twin_continuation: Vec<Vec<u64>>,
    cases: usize,
}

impl Refusals {
    fn new() -> Refusals {
        let a = CFmu::new();
        let t = drive(&a, Stage::Transient);
        let (s, saved) = a.get_state();
        assert_eq!(s, Status::Ok);
        let (s, bytes) = a.serialize(saved);
        assert_eq!(s, Status::Ok);
        let twin = CFmu::new();
        let t2 = drive(&twin, Stage::Transient);
        assert_eq!(t, t2);
        let twin_outputs = bits(&twin.outputs());
        let twin_continuation = continuation(&twin, t);
        Refusals {
            a,
            saved,
            bytes,
            t,
            twin_outputs,
            twin_continuation,
            cases: 0,
        }
    }

    /// `bad` must be refused with a message containing `reason`, into the live state
    /// `saved` (which must stay as it was) as well as into a new one.
    fn refused(&mut self, what: &str, bad: &[u8], reason: &str) {
        self.cases += 1;
        let before = self.saved;
        let mut slot = self.saved;
        let s = self.a.deserialize_into(bad, &mut slot);
        assert_eq!(s, Status::Error, "{what}: accepted");
        assert_eq!(slot, before, "{what}: *FMUstate changed");
        self.a
            .assert_logged(Status::Error, &["fmi2DeSerializeFMUstate: refused", reason]);
        let (s, fresh) = self.a.deserialize(bad);
        assert_eq!(s, Status::Error, "{what}: accepted into a new state");
        assert!(fresh.is_null(), "{what}: a refused state was handed out");
        self.a.take_log();
        // Unchanged: the outputs now, and after restoring the saved state every step.
        assert!(
            bits(&self.a.outputs()) == self.twin_outputs,
            "{what}: the outputs differ from the untouched twin's"
        );
        let (s, again) = self.a.serialize(self.saved);
        assert_eq!(
            (s, again == self.bytes),
            (Status::Ok, true),
            "{what}: saved state changed"
        );
        assert_eq!(self.a.set_state(self.saved), Status::Ok);
        assert!(
            continuation(&self.a, self.t) == self.twin_continuation,
            "{what}: the steps after restoring differ from the twin's"
        );
        assert_eq!(self.a.set_state(self.saved), Status::Ok);
        self.a.assert_no_violations();
    }
}

/// Truncated, extended, empty and bit-flipped bytes.
#[test]
fn corrupted_bytes_are_refused_and_change_nothing() {
    let mut r = Refusals::new();
    let b = r.bytes.clone();
    let n = b.len();
    let l = Layout::of(&b);

    r.refused("empty", &[], "empty");
    // Truncated: every length through the header, then across the payload.
    let mut lengths: Vec<usize> = (1..l.payload.0 + 8).collect();
    lengths.extend((l.payload.0 + 8..n).step_by(97));
    lengths.extend([n - 4, n - 1]);
    for k in lengths {
        r.refused(&format!("truncated to {k} of {n}"), &b[..k], "truncated");
    }
    // Extended.
    for tail in [&[0u8][..], &[0xff], &[0, 0, 0, 0], &b[..]] {
        let mut x = b.clone();
        x.extend_from_slice(tail);
        r.refused(&format!("extended by {}", tail.len()), &x, "extended");
    }
    // Every bit of the header's fields and of a few payload bytes, and the checksum.
    let positions = [
        (0, "magic"),
        (7, "magic"),
        (l.version, "format version"),
        (l.identifier.0, "model identifier"),
        (l.guid.0 + 1, "GUID"),
        ((l.guid.0 + l.guid.1) / 2, "GUID"),
        (l.state_code, "state code"),
        (l.state_code + 1, "step status"),
        (l.flags, "flags"),
        (l.time + 7, "time"),
        (l.payload_len, "payload length"),
        (l.payload.0, "payload"),
        ((l.payload.0 + l.payload.1) / 2, "payload"),
        (l.payload.1 - 1, "payload"),
        (n - 4, "CRC"),
        (n - 1, "CRC"),
    ];
    for (at, field) in positions {
        for bit in 0..8 {
            let mut x = b.clone();
            x[at] ^= 1 << bit;
            // The magic and the version are read first, a flipped length bit is caught as
            // truncation or extension, anything else by the checksum.
            let reason = match field {
                "magic" => "wrong magic",
                "format version" => "format version",
                "payload length" => "",
                _ => "corrupted: CRC-32",
            };
            r.refused(&format!("bit {bit} of byte {at} ({field})"), &x, reason);
        }
    }
    // Random flips of 1 to 4 bits, and random edits of 1 to 16 bytes.
    let mut rng = Rng::new(0x5eed_b17e);
    for k in 0..300 {
        let mut x = b.clone();
        let edits = if k < 200 {
            1 + rng.below(4)
        } else {
            1 + rng.below(16)
        };
        for _ in 0..edits {
            let at = rng.below(n as u64) as usize;
            if k < 200 {
                x[at] ^= 1 << rng.below(8);
            } else {
                x[at] = rng.next_u64() as u8;
            }
        }
        if x != b {
            r.refused(&format!("random edit {k}"), &x, "");
        }
    }
    println!("{} corrupted states refused", r.cases);
    assert!(r.cases > 500);
}

/// Random bytes, and bytes of other FMUs, formats and versions (made consistent, with a valid
/// checksum, so that the field itself is what is refused).
#[test]
fn random_and_foreign_bytes_are_refused_and_change_nothing() {
    let mut r = Refusals::new();
    let b = r.bytes.clone();
    let l = Layout::of(&b);
    let mut rng = Rng::new(0xf0_4e16);
    for k in 0..100 {
        let len = rng.below(2 * b.len() as u64) as usize;
        let mut x = rng.bytes(len);
        if k % 2 == 0 && len >= 8 {
            // Past the magic, to reach the next checks.
            x[..8].copy_from_slice(&b[..8]);
        }
        r.refused(&format!("random bytes {k} ({len})"), &x, "");
    }

    let crc_fixed = |edit: &dyn Fn(&mut Vec<u8>)| {
        let mut x = b.clone();
        edit(&mut x);
        fix_crc(&mut x);
        x
    };
    // Another GUID (same length), another format version, another model identifier.
    let other_guid = crc_fixed(&|x| {
        x[l.guid.0 + 1..l.guid.0 + 9].copy_from_slice(b"0badc0de");
    });
    r.refused(
        "another GUID",
        &other_guid,
        "the state is of GUID \"{0badc0de-",
    );
    let v2 = crc_fixed(&|x| x[l.version] = 2);
    r.refused(
        "format version 2",
        &v2,
        "format version 2, but only version 1",
    );
    let other_model = crc_fixed(&|x| x[l.identifier.0] = b'X');
    r.refused(
        "another model",
        &other_model,
        "the state is of model \"XCFlowControlValve\"",
    );
    // Header fields no serializer writes.
    let fatal = crc_fixed(&|x| x[l.state_code] = 6);
    r.refused("state code fatal", &fatal, "unknown state code 6");
    let flags = crc_fixed(&|x| x[l.flags] |= 0x80);
    r.refused("unknown flag", &flags, "unknown flags 0x");
    let nan_time =
        crc_fixed(&|x| x[l.time..l.time + 8].copy_from_slice(&f64::NAN.to_bits().to_le_bytes()));
    r.refused("NaN time", &nan_time, "time = NaN is not finite");

    // Payloads of another version of the model (a renamed, a missing, a mistyped field), and
    // a payload that is not the model's at all.
    let payload = String::from_utf8(b[l.payload.0..l.payload.1].to_vec()).expect("JSON payload");
    for (what, text) in [
        (
            "renamed field",
            payload.replacen("\"t_accepted\"", "\"t_last\"", 1),
        ),
        (
            "missing field",
            payload.replacen("\"rates\":[[0.0,0.0],[0.0,0.0],[0.0,0.0]],", "", 1),
        ),
        (
            "mistyped field",
            payload.replacen("\"stored_offset\":0.0", "\"stored_offset\":\"0\"", 1),
        ),
        (
            "integrator of another kind",
            payload.replacen("\"warm\":[", "\"warm\":[1,", 1),
        ),
        ("truncated integrator data", {
            let at = payload.rfind(",0]").expect("warm words end");
            format!("{}]}}}}", &payload[..at])
        }),
        ("not the model's", "{\"hello\":\"world\"}".to_owned()),
        ("empty payload", String::new()),
    ] {
        assert_ne!(text, payload, "{what}: the edit did not apply");
        r.refused(
            what,
            &with_payload(&b, text.as_bytes()),
            "the model refused its payload",
        );
    }
    println!("{} random and foreign states refused", r.cases);
}

/// A payload with a field that this version does not know: a state of a newer version of the
/// model, which this version cannot continue faithfully.
#[test]
fn payload_with_an_unknown_field_is_refused() {
    let mut r = Refusals::new();
    let b = r.bytes.clone();
    let l = Layout::of(&b);
    let payload = String::from_utf8(b[l.payload.0..l.payload.1].to_vec()).expect("JSON payload");
    let newer = payload.replacen(
        "{\"model\":{\"vars\"",
        "{\"model\":{\"valve_wear\":0.25,\"vars\"",
        1,
    );
    assert_ne!(newer, payload);
    r.refused(
        "unknown field",
        &with_payload(&b, newer.as_bytes()),
        "the model refused its payload",
    );
}

/// The base state of the valve's fuzz cases: in the middle of the transient of an inlet step
/// from 2 to 14 MPa.
fn valve_base() -> sbc::Base<pc_flow_control_valve::ValveFmu> {
    sbc::Base::new(&[("p_u", 2.1e6)], &[("p_u", 14.1e6)])
}

/// The committed fuzzer cases (tests/cases/state_bytes/) keep passing.
#[test]
fn fuzz_regression_cases() {
    // FMU_CASES_DIR replays another directory, e.g. a whole fuzz corpus.
    let (dir, entries) = reliability::api_ops::regression_cases("state_bytes");
    let mut base = valve_base();
    let (mut n, mut accepted) = (0, 0);
    // FMU_CASES_LIST=1 prints each case with its outcome.
    let list = std::env::var_os("FMU_CASES_LIST").is_some();
    for path in entries {
        let data = std::fs::read(&path).expect("read case");
        let outcome = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
            sbc::check(&mut base, &data)
        }));
        let what = match outcome {
            Ok(sbc::Outcome::Accepted) => {
                accepted += 1;
                "accepted".to_owned()
            }
            Ok(sbc::Outcome::Refused(reason)) => reason,
            Err(_) => panic!("{} fails (message above)", path.display()),
        };
        if list {
            println!("{}\t{what}", path.display());
        }
        n += 1;
    }
    assert!(n > 0, "no cases in {dir}");
    println!("{n} state-bytes cases pass ({accepted} accepted and stepped, the rest refused)");
}

/// Writes the seed corpus and dictionary of the fuzz target `state_bytes` for the valve
/// (`state_bytes_check::write_fuzz_seeds`; run by scripts/reliability).
#[test]
#[ignore = "writes the fuzz seeds of FUZZ_SEEDS_DIR and FUZZ_DICT; run by scripts/reliability"]
fn write_fuzz_seeds() {
    sbc::write_fuzz_seeds(&valve_base(), &[("p_u", 2.1e6)]);
}
