//! FMU states through the C API: bit-exact continuation after restore, pointer rules,
//! serialization roundtrip and refusal of every kind of corrupted bytes.

#[path = "support/recorder.rs"]
mod recorder;
#[path = "support/toy.rs"]
mod toy;

use std::ptr::null_mut;

use fmi2_cs::state_bytes::{FORMAT_VERSION, MAGIC, crc32};
use fmi2_cs::sys;
use toy::*;

/// A running toy with an input so that the output changes every step.
fn running(name: &str) -> Fmu {
    let fmu = Fmu::new(name);
    assert_eq!(fmu.set_integer(SUBSTEPS, 3), OK);
    fmu.init(0.0);
    assert_eq!(fmu.set_real(U, 1.7), OK);
    assert_eq!(fmu.set_real(K, 0.9), OK);
    for i in 0..3 {
        assert_eq!(fmu.step(f64::from(i) * 0.1, 0.1), OK);
    }
    fmu
}

/// Steps `n` times from `t` and returns the bit patterns of (y, z) after each step.
fn trajectory(fmu: &Fmu, t: f64, n: usize) -> Vec<(u64, u64)> {
    let mut t = t;
    (0..n)
        .map(|i| {
            if i == 2 {
                assert_eq!(fmu.set_real(U, -0.3), OK);
            }
            assert_eq!(fmu.step(t, 0.1), OK);
            t += 0.1;
            (fmu.real(Y).to_bits(), fmu.real(Z).to_bits())
        })
        .collect()
}

fn get_state(fmu: &Fmu) -> sys::fmi2FMUstate {
    let mut s: sys::fmi2FMUstate = null_mut();
    // SAFETY: live instance, valid slot.
    assert_eq!(unsafe { fmi2GetFMUstate(fmu.c, &mut s) }, OK);
    s
}

fn serialize(fmu: &Fmu, state: sys::fmi2FMUstate) -> Vec<u8> {
    let mut size = 0;
    // SAFETY: live instance and state, buffers of the announced size.
    unsafe {
        assert_eq!(fmi2SerializedFMUstateSize(fmu.c, state, &mut size), OK);
        let mut bytes = vec![0u8; size];
        assert_eq!(
            fmi2SerializeFMUstate(fmu.c, state, bytes.as_mut_ptr().cast(), size),
            OK
        );
        bytes
    }
}

fn deserialize(fmu: &Fmu, bytes: &[u8], slot: &mut sys::fmi2FMUstate) -> sys::fmi2Status {
    // SAFETY: live instance, buffer of `bytes.len()` bytes, valid slot.
    unsafe { fmi2DeSerializeFMUstate(fmu.c, bytes.as_ptr().cast(), bytes.len(), slot) }
}

#[test]
fn restore_continues_bit_for_bit() {
    let fmu = running("restore");
    let mut state = get_state(&fmu);
    let first = trajectory(&fmu, 0.3, 6);
    // SAFETY: live instance and state.
    unsafe { assert_eq!(fmi2SetFMUstate(fmu.c, state), OK) };
    let second = trajectory(&fmu, 0.3, 6);
    assert_eq!(first, second);
    // The state can be restored again (it is not consumed).
    // SAFETY: as above.
    unsafe { assert_eq!(fmi2SetFMUstate(fmu.c, state), OK) };
    assert_eq!(trajectory(&fmu, 0.3, 6), first);
    // SAFETY: live instance, valid slot.
    unsafe {
        assert_eq!(fmi2FreeFMUstate(fmu.c, &mut state), OK);
        assert!(state.is_null());
        assert_eq!(
            fmi2FreeFMUstate(fmu.c, &mut state),
            OK,
            "freeing NULL is a no-op"
        );
    }
}

#[test]
fn get_state_reuses_a_given_pointer_and_restores_state_machine() {
    let fmu = running("reuse");
    let mut state = get_state(&fmu);
    let old = state;
    let expected = trajectory(&fmu, 0.3, 2);
    // Overwrite the same state with the later point.
    // SAFETY: live instance, slot holding a live state.
    unsafe { assert_eq!(fmi2GetFMUstate(fmu.c, &mut state), OK) };
    assert_eq!(state, old, "the same pointer is reused");
    let later = trajectory(&fmu, 0.5, 2);
    // SAFETY: live instance and state.
    unsafe { assert_eq!(fmi2SetFMUstate(fmu.c, state), OK) };
    assert_eq!(trajectory(&fmu, 0.5, 2), later);
    assert_ne!(expected, later);

    // A state saved in stepComplete brings the instance back from terminated.
    // SAFETY: live instance.
    unsafe {
        assert_eq!(fmi2SetFMUstate(fmu.c, state), OK);
        assert_eq!(fmi2Terminate(fmu.c), OK);
        assert_eq!(fmu.step(0.5, 0.1), ERROR);
        fmu.log();
        assert_eq!(fmi2SetFMUstate(fmu.c, state), OK);
        assert_eq!(fmu.step(0.5, 0.1), OK);
        assert_eq!(fmi2FreeFMUstate(fmu.c, &mut state), OK);
    }
}

#[test]
fn foreign_and_freed_state_pointers_are_refused() {
    let fmu = running("foreign");
    let other = running("other");
    let mut theirs = get_state(&other);
    let mut bogus = [0u64; 8];
    // SAFETY: live instances; the pointers are refused before any use.
    unsafe {
        assert_eq!(fmi2SetFMUstate(fmu.c, theirs), ERROR);
        fmu.assert_error_logged(&["fmi2SetFMUstate", "not a live FMU state of this instance"]);
        assert_eq!(fmu.reset(), OK);
        assert_eq!(fmi2SetFMUstate(fmu.c, bogus.as_mut_ptr().cast()), ERROR);
        fmu.assert_error_logged(&["fmi2SetFMUstate"]);
        assert_eq!(fmu.reset(), OK);
        assert_eq!(fmi2SetFMUstate(fmu.c, null_mut()), ERROR);
        fmu.assert_error_logged(&["fmi2SetFMUstate", "FMUstate is NULL"]);
        assert_eq!(fmu.reset(), OK);
        let mut copy = theirs;
        assert_eq!(fmi2FreeFMUstate(other.c, &mut theirs), OK);
        assert_eq!(
            fmi2FreeFMUstate(other.c, &mut copy),
            ERROR,
            "double free refused"
        );
        other.assert_error_logged(&["fmi2FreeFMUstate", "not a live FMU state"]);
    }
}

#[test]
fn the_instance_owns_the_states_it_hands_out() {
    let fmu = running("owned");
    let count = || {
        // SAFETY: an `fmi2Component` of this layer points to its `Instance<M>`; only read.
        unsafe { &*(fmu.c as *const fmi2_cs::Instance<Toy>) }.live_fmu_states()
    };
    assert_eq!(count(), 0);
    let mut a = get_state(&fmu);
    let _b = get_state(&fmu);
    assert_eq!(count(), 2);
    // SAFETY: live instance and state.
    unsafe { assert_eq!(fmi2FreeFMUstate(fmu.c, &mut a), OK) };
    assert_eq!(count(), 1);
    // `_b` is left for fmi2FreeInstance (in `Drop for Fmu`) to free; the valgrind run of the
    // tests reports no definite leak.
}

#[test]
fn serialization_roundtrip_is_bit_exact_across_instances() {
    let fmu = running("ser");
    let mut state = get_state(&fmu);
    let bytes = serialize(&fmu, state);
    assert_eq!(&bytes[..8], &MAGIC);
    assert_eq!(bytes, serialize(&fmu, state), "deterministic");
    let expected = trajectory(&fmu, 0.3, 5);

    // Deserialize into a fresh instance (same FMU) and continue there.
    let other = Fmu::new("other");
    let mut restored: sys::fmi2FMUstate = null_mut();
    assert_eq!(deserialize(&other, &bytes, &mut restored), OK);
    // SAFETY: live instance and state.
    unsafe { assert_eq!(fmi2SetFMUstate(other.c, restored), OK) };
    assert_eq!(trajectory(&other, 0.3, 5), expected);
    assert_eq!(other.get_integer(SUBSTEPS), (OK, 3));

    // Deserializing into an existing state overwrites it.
    let mut existing = get_state(&other);
    let before = existing;
    assert_eq!(deserialize(&other, &bytes, &mut existing), OK);
    assert_eq!(existing, before);
    // SAFETY: live instance and states.
    unsafe {
        assert_eq!(fmi2SetFMUstate(other.c, existing), OK);
        assert_eq!(trajectory(&other, 0.3, 5), expected);
        assert_eq!(fmi2FreeFMUstate(other.c, &mut existing), OK);
        assert_eq!(fmi2FreeFMUstate(other.c, &mut restored), OK);
        assert_eq!(fmi2FreeFMUstate(fmu.c, &mut state), OK);
    }
}

#[test]
fn serialize_needs_the_exact_size() {
    let fmu = running("size");
    let state = get_state(&fmu);
    let n = serialize(&fmu, state).len();
    let mut buf = vec![0u8; n + 1];
    // SAFETY: live instance and state, buffer of n + 1 bytes.
    unsafe {
        assert_eq!(
            fmi2SerializeFMUstate(fmu.c, state, buf.as_mut_ptr().cast(), n + 1),
            ERROR
        );
        fmu.assert_error_logged(&[
            "fmi2SerializeFMUstate",
            &format!("size = {}", n + 1),
            &n.to_string(),
        ]);
        assert_eq!(fmu.reset(), OK);
        assert_eq!(fmi2SerializeFMUstate(fmu.c, state, null_mut(), n), ERROR);
        fmu.assert_error_logged(&["fmi2SerializeFMUstate", "serializedState[] is NULL"]);
    }
}

/// Replaces the CRC of patched bytes so that only the intended defect remains.
fn fix_crc(bytes: &mut [u8]) {
    let n = bytes.len() - 4;
    let crc = crc32(&bytes[..n]);
    bytes[n..].copy_from_slice(&crc.to_le_bytes());
}

/// Asserts that `bytes` are refused with a message containing `needle`, that the slot and the
/// instance's model and time stay as they were, and that the instance can be brought back.
fn assert_refused(fmu: &Fmu, good_state: sys::fmi2FMUstate, bytes: &[u8], needle: &str) {
    let mut slot: sys::fmi2FMUstate = null_mut();
    let y = fmu.real(Y);
    assert_eq!(
        deserialize(fmu, bytes, &mut slot),
        ERROR,
        "{needle}: accepted"
    );
    assert!(slot.is_null(), "{needle}: slot written");
    fmu.assert_error_logged(&["fmi2DeSerializeFMUstate", needle]);
    assert_eq!(
        fmu.real(Y).to_bits(),
        y.to_bits(),
        "{needle}: model changed"
    );
    // Back from the error state.
    // SAFETY: live instance and state.
    unsafe { assert_eq!(fmi2SetFMUstate(fmu.c, good_state), OK) };
}

#[test]
fn corrupted_bytes_are_refused() {
    let fmu = running("corrupt");
    let state = get_state(&fmu);
    let good = serialize(&fmu, state);
    let n = good.len();

    assert_refused(&fmu, state, &[], "empty");
    for len in [1, 7, 8, 12, 20, n / 2, n - 5, n - 1] {
        assert_refused(&fmu, state, &good[..len], "truncated");
    }
    let mut longer = good.clone();
    longer.push(0);
    assert_refused(&fmu, state, &longer, "extended");
    let mut longer = good.clone();
    longer.extend_from_slice(&[1, 2, 3, 4, 5, 6, 7, 8]);
    assert_refused(&fmu, state, &longer, "extended");

    // Every single flipped bit is refused.
    for byte in 0..n {
        for bit in 0..8 {
            let mut b = good.clone();
            b[byte] ^= 1 << bit;
            let mut slot: sys::fmi2FMUstate = null_mut();
            assert_eq!(
                deserialize(&fmu, &b, &mut slot),
                ERROR,
                "flip byte {byte} bit {bit}"
            );
            assert!(slot.is_null());
            // SAFETY: live instance and state.
            unsafe { assert_eq!(fmi2SetFMUstate(fmu.c, state), OK) };
        }
    }
    fmu.log();
    let mut b = good.clone();
    b[n - 10] ^= 0x40;
    assert_refused(&fmu, state, &b, "CRC-32");

    // Another format version with a valid checksum.
    let mut b = good.clone();
    b[8..12].copy_from_slice(&(FORMAT_VERSION + 1).to_le_bytes());
    fix_crc(&mut b);
    assert_refused(&fmu, state, &b, "format version 2");

    // A foreign GUID (same length) with a valid checksum.
    let guid_at = 16 + "Toy".len() + 4;
    assert_eq!(&good[guid_at..guid_at + GUID.len()], GUID.as_bytes());
    let mut b = good.clone();
    b[guid_at + 1] = b'X';
    fix_crc(&mut b);
    assert_refused(&fmu, state, &b, "GUID");

    // A foreign model identifier with a valid checksum.
    let mut b = good.clone();
    b[16] = b'B';
    fix_crc(&mut b);
    assert_refused(&fmu, state, &b, "not \"Toy\"");

    // Wrong magic.
    let mut b = good.clone();
    b[0] = b'X';
    assert_refused(&fmu, state, &b, "wrong magic");

    // A payload the model refuses (too short) with consistent length and checksum.
    let payload_len_at = guid_at + GUID.len() + 43;
    let mut b = good[..payload_len_at].to_vec();
    b.extend_from_slice(&3u64.to_le_bytes());
    b.extend_from_slice(&[1, 2, 3]);
    b.extend_from_slice(&[0; 4]);
    fix_crc(&mut b);
    assert_refused(&fmu, state, &b, "Toy payload of 3 bytes is too short");

    // After all that the good bytes still work.
    let mut slot: sys::fmi2FMUstate = null_mut();
    assert_eq!(deserialize(&fmu, &good, &mut slot), OK);
    // SAFETY: live instance and state.
    unsafe { assert_eq!(fmi2FreeFMUstate(fmu.c, &mut slot), OK) };
}
