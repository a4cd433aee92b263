//! Byte format of serialized FMU states (`fmi2SerializeFMUstate` /
//! `fmi2DeSerializeFMUstate`).
//!
//! # Format, version 1
//!
//! All integers and floats little-endian; floats as their IEEE 754 bit patterns (so times are
//! restored bit for bit).
//!
//! | offset  | size | field |
//! |---------|------|-------|
//! | 0       | 8    | magic `b"FMI2CSst"` |
//! | 8       | 4    | format version, `u32` = 1 |
//! | 12      | 4    | length `m` of the model identifier, `u32` |
//! | 16      | m    | `MODEL_IDENTIFIER`, UTF-8 |
//! | 16+m    | 4    | length `g` of the GUID, `u32` |
//! | 20+m    | g    | `GUID`, UTF-8 |
//! | a=20+m+g| 1    | state machine state code (0 instantiated, 1 initializationMode, 2 stepComplete, 3 stepFailed, 4 terminated, 5 error, 7 eventMode, 8 continuousTimeMode; 6 fatal is never written) |
//! | a+1     | 1    | status of the last `fmi2DoStep` (0 OK, 1 Warning, 2 Discard, 3 Error, 4 Fatal) |
//! | a+2     | 1    | flags: bit 0 `fmi2SetupExperiment` was called, bit 1 stop time defined, bit 2 tolerance defined; other bits 0 |
//! | a+3     | 8    | time (current communication point), `f64` |
//! | a+11    | 8    | last successful time, `f64` |
//! | a+19    | 8    | start time, `f64` |
//! | a+27    | 8    | stop time, `f64` (0 when undefined) |
//! | a+35    | 8    | tolerance, `f64` (0 when undefined) |
//! | a+43    | 8    | length `n` of the model payload, `u64` |
//! | a+51    | n    | payload of [`Fmi2Model::serialize_state`] |
//! | a+51+n  | 4    | CRC-32 (IEEE 802.3, reflected, as zlib) of all bytes before it, `u32` |
//!
//! Decoding refuses, with a message, anything but exactly this: bytes that are empty or
//! truncated, bytes after the checksum, a wrong magic, another format version, a checksum that
//! does not match (any flipped bit), another model identifier or GUID, an unknown state code
//! or status, unknown flag bits, a non-finite time, and a clock that no instance has: a stop
//! time or tolerance given but not defined, a tolerance that is not positive, a stop time
//! before the start time, a time before the last successful time (by more than the time
//! tolerance of `fmi2SetTime`). Only then is the model payload handed to
//! [`Fmi2Model::deserialize_state`].

use crate::instance::{Clock, FmuState, time_tolerance};
use crate::machine::MachineState;
use crate::model::Fmi2Model;
use crate::status::Status;

/// First 8 bytes of every serialized state.
pub const MAGIC: [u8; 8] = *b"FMI2CSst";
/// The format version written, and the only one read.
pub const FORMAT_VERSION: u32 = 1;

const FLAG_EXPERIMENT: u8 = 1;
const FLAG_STOP: u8 = 2;
const FLAG_TOLERANCE: u8 = 4;

/// Table of the reflected CRC-32 polynomial 0xEDB88320, computed at compile time.
const CRC_TABLE: [u32; 256] = {
    let mut table = [0u32; 256];
    let mut i = 0;
    while i < 256 {
        let mut c = i as u32;
        let mut k = 0;
        while k < 8 {
            c = if c & 1 != 0 {
                0xEDB8_8320 ^ (c >> 1)
            } else {
                c >> 1
            };
            k += 1;
        }
        table[i] = c;
        i += 1;
    }
    table
};

/// CRC-32 (IEEE 802.3, as zlib and PNG) of `bytes`; `crc32(b"123456789") == 0xCBF4_3926`.
pub fn crc32(bytes: &[u8]) -> u32 {
    let mut crc = 0xFFFF_FFFFu32;
    for &b in bytes {
        crc = CRC_TABLE[((crc ^ u32::from(b)) & 0xFF) as usize] ^ (crc >> 8);
    }
    crc ^ 0xFFFF_FFFF
}

fn status_code(s: Status) -> u8 {
    match s {
        Status::Ok => 0,
        Status::Warning => 1,
        Status::Discard => 2,
        Status::Error => 3,
        Status::Fatal => 4,
    }
}

fn status_from_code(c: u8) -> Option<Status> {
    [
        Status::Ok,
        Status::Warning,
        Status::Discard,
        Status::Error,
        Status::Fatal,
    ]
    .get(c as usize)
    .copied()
}

fn put_str(out: &mut Vec<u8>, s: &str) {
    let len = u32::try_from(s.len()).expect("identifier shorter than 4 GiB");
    out.extend_from_slice(&len.to_le_bytes());
    out.extend_from_slice(s.as_bytes());
}

/// Serializes an FMU state.
pub(crate) fn encode<M: Fmi2Model>(state: &FmuState<M>) -> Vec<u8> {
    let payload = state.model.serialize_state();
    let c = &state.clock;
    let mut out =
        Vec::with_capacity(payload.len() + M::MODEL_IDENTIFIER.len() + M::GUID.len() + 80);
    out.extend_from_slice(&MAGIC);
    out.extend_from_slice(&FORMAT_VERSION.to_le_bytes());
    put_str(&mut out, M::MODEL_IDENTIFIER);
    put_str(&mut out, M::GUID);
    out.push(state.machine.code());
    out.push(status_code(c.last_step));
    let mut flags = 0;
    if c.experiment_set {
        flags |= FLAG_EXPERIMENT;
    }
    if c.stop_time.is_some() {
        flags |= FLAG_STOP;
    }
    if c.tolerance.is_some() {
        flags |= FLAG_TOLERANCE;
    }
    out.push(flags);
    for x in [
        c.time,
        c.last_successful_time,
        c.start_time,
        c.stop_time.unwrap_or(0.0),
        c.tolerance.unwrap_or(0.0),
    ] {
        out.extend_from_slice(&x.to_bits().to_le_bytes());
    }
    out.extend_from_slice(&(payload.len() as u64).to_le_bytes());
    out.extend_from_slice(&payload);
    let crc = crc32(&out);
    out.extend_from_slice(&crc.to_le_bytes());
    out
}

/// Reads the fields of the header in order, refusing truncation.
struct Reader<'a> {
    bytes: &'a [u8],
    at: usize,
}

impl<'a> Reader<'a> {
    fn take(&mut self, n: usize, what: &str) -> Result<&'a [u8], String> {
        let end = self.at.checked_add(n).filter(|&e| e <= self.bytes.len());
        match end {
            Some(end) => {
                let s = &self.bytes[self.at..end];
                self.at = end;
                Ok(s)
            }
            None => Err(format!(
                "truncated: {} bytes end inside the {what} (at byte {})",
                self.bytes.len(),
                self.at
            )),
        }
    }

    fn u8(&mut self, what: &str) -> Result<u8, String> {
        Ok(self.take(1, what)?[0])
    }

    fn u32(&mut self, what: &str) -> Result<u32, String> {
        let b = self.take(4, what)?;
        Ok(u32::from_le_bytes(b.try_into().expect("4 bytes")))
    }

    fn u64(&mut self, what: &str) -> Result<u64, String> {
        let b = self.take(8, what)?;
        Ok(u64::from_le_bytes(b.try_into().expect("8 bytes")))
    }

    fn f64(&mut self, what: &str) -> Result<f64, String> {
        Ok(f64::from_bits(self.u64(what)?))
    }

    fn str(&mut self, what: &str) -> Result<&'a [u8], String> {
        let len = self.u32(what)? as usize;
        self.take(len, what)
    }
}

/// Deserializes an FMU state; `current` is the model of the instance (for
/// [`Fmi2Model::deserialize_state`]). Refuses anything not made by [`encode`] for this model.
pub(crate) fn decode<M: Fmi2Model>(current: &M, bytes: &[u8]) -> Result<FmuState<M>, String> {
    if bytes.is_empty() {
        return Err("empty: 0 bytes".to_owned());
    }
    let mut r = Reader { bytes, at: 0 };
    if r.take(MAGIC.len(), "magic")? != MAGIC {
        return Err("not a serialized FMU state of this layer (wrong magic)".to_owned());
    }
    let version = r.u32("format version")?;
    if version != FORMAT_VERSION {
        return Err(format!(
            "format version {version}, but only version {FORMAT_VERSION} can be read"
        ));
    }
    let identifier = r.str("model identifier")?;
    let guid = r.str("GUID")?;
    let machine_code = r.u8("state code")?;
    let step_code = r.u8("step status")?;
    let flags = r.u8("flags")?;
    let time = r.f64("time")?;
    let last_successful_time = r.f64("last successful time")?;
    let start_time = r.f64("start time")?;
    let stop_time = r.f64("stop time")?;
    let tolerance = r.f64("tolerance")?;
    let payload_len = r.u64("payload length")?;
    let header_end = r.at;
    let expected = usize::try_from(payload_len)
        .ok()
        .and_then(|n| header_end.checked_add(n))
        .and_then(|n| n.checked_add(4));
    match expected {
        Some(n) if n == bytes.len() => {}
        Some(n) if n > bytes.len() => {
            return Err(format!(
                "truncated: {} bytes, but the header announces {n}",
                bytes.len()
            ));
        }
        Some(n) => {
            return Err(format!(
                "extended: {} bytes, but the header announces {n} ({} bytes too many)",
                bytes.len(),
                bytes.len() - n
            ));
        }
        None => {
            return Err(format!(
                "truncated: the header announces a payload of {payload_len} bytes, more than \
                 the {} bytes given",
                bytes.len()
            ));
        }
    }
    let (body, tail) = bytes.split_at(bytes.len() - 4);
    let stored = u32::from_le_bytes(tail.try_into().expect("4 bytes"));
    let computed = crc32(body);
    if stored != computed {
        return Err(format!(
            "corrupted: CRC-32 {computed:#010x} of the bytes does not match the stored \
             {stored:#010x}"
        ));
    }
    if identifier != M::MODEL_IDENTIFIER.as_bytes() {
        return Err(format!(
            "the state is of model {:?}, not {:?}",
            String::from_utf8_lossy(identifier),
            M::MODEL_IDENTIFIER
        ));
    }
    if guid != M::GUID.as_bytes() {
        return Err(format!(
            "the state is of GUID {:?}, but this FMU has GUID {:?}",
            String::from_utf8_lossy(guid),
            M::GUID
        ));
    }
    let machine = MachineState::from_code(machine_code)
        .filter(|s| *s != MachineState::Fatal)
        .ok_or_else(|| format!("unknown state code {machine_code}"))?;
    let last_step =
        status_from_code(step_code).ok_or_else(|| format!("unknown step status {step_code}"))?;
    if flags & !(FLAG_EXPERIMENT | FLAG_STOP | FLAG_TOLERANCE) != 0 {
        return Err(format!("unknown flags {flags:#04x}"));
    }
    for (name, x) in [
        ("time", time),
        ("last successful time", last_successful_time),
        ("start time", start_time),
        ("stop time", stop_time),
        ("tolerance", tolerance),
    ] {
        if !x.is_finite() {
            return Err(format!("{name} = {x} is not finite"));
        }
    }
    // The clock of an instance, as `fmi2SetupExperiment`, `fmi2DoStep` and `fmi2SetTime`
    // keep it (an undefined stop time or tolerance is written as 0).
    if flags & FLAG_TOLERANCE == 0 && tolerance.to_bits() != 0 {
        return Err(format!("tolerance = {tolerance} given, but none defined"));
    }
    if flags & FLAG_TOLERANCE != 0 && tolerance <= 0.0 {
        return Err(format!("tolerance = {tolerance} is not positive"));
    }
    if flags & FLAG_STOP == 0 && stop_time.to_bits() != 0 {
        return Err(format!("stop time = {stop_time} given, but none defined"));
    }
    if flags & FLAG_STOP != 0 && stop_time < start_time {
        return Err(format!(
            "stop time = {stop_time} lies before the start time = {start_time}"
        ));
    }
    if time < last_successful_time - time_tolerance(last_successful_time) {
        return Err(format!(
            "time = {time} lies before the last successful time = {last_successful_time}"
        ));
    }
    let payload = &bytes[header_end..bytes.len() - 4];
    let model = current
        .deserialize_state(payload)
        .map_err(|e| format!("the model refused its payload: {e}"))?;
    Ok(FmuState {
        model,
        machine,
        clock: Clock {
            time,
            last_successful_time,
            start_time,
            stop_time: (flags & FLAG_STOP != 0).then_some(stop_time),
            tolerance: (flags & FLAG_TOLERANCE != 0).then_some(tolerance),
            experiment_set: flags & FLAG_EXPERIMENT != 0,
            last_step,
        },
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn crc32_check_value() {
        assert_eq!(crc32(b"123456789"), 0xCBF4_3926);
        assert_eq!(crc32(b""), 0);
    }
}
