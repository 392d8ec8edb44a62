//! FIT files through `fitparser`'s stream decoder, driven here one object at
//! a time so a break in the file is located (byte offset, record count) and
//! the records before it can be kept.
//!
//! Truncated files: a FIT file is a sequence of self-contained messages
//! written as the ride goes, so everything before a break was logged
//! correctly; a device that dies mid-write leaves exactly this. We keep those
//! records and report [`Repair::Truncated`]; only a break before the first
//! fix (nothing to salvage) is an error. A checksum mismatch keeps the
//! records (they decoded as valid messages) and reports it.

use super::{Repair, RideError, RideRecord};
use fitparser::de::{FitObject, FitStreamProcessor};
use fitparser::profile::MesgNum;
use fitparser::{ErrorKind, Value};
use std::path::Path;

/// Degrees per FIT semicircle: 2^31 semicircles are 180 degrees.
const DEG_PER_SEMICIRCLE: f64 = 180.0 / 2_147_483_648.0;

fn number(v: &Value) -> Option<f64> {
    Some(match v {
        Value::Byte(x) | Value::UInt8(x) | Value::UInt8z(x) | Value::Enum(x) => *x as f64,
        Value::SInt8(x) => *x as f64,
        Value::SInt16(x) => *x as f64,
        Value::UInt16(x) | Value::UInt16z(x) => *x as f64,
        Value::SInt32(x) => *x as f64,
        Value::UInt32(x) | Value::UInt32z(x) => *x as f64,
        Value::SInt64(x) => *x as f64,
        Value::UInt64(x) | Value::UInt64z(x) => *x as f64,
        Value::Float32(x) => *x as f64,
        Value::Float64(x) => *x,
        Value::Timestamp(t) => t.timestamp_millis() as f64 / 1000.0,
        _ => return None,
    })
}

/// One `record` message to a ride record; `None` without time or position.
fn to_record(rec: &fitparser::FitDataRecord) -> (Option<RideRecord>, bool) {
    let mut r = RideRecord::at(f64::NAN, f64::NAN, f64::NAN);
    let (mut enh_alt, mut enh_speed) = (None, None);
    for f in rec.fields() {
        let Some(x) = number(f.value()) else { continue };
        match f.name() {
            "timestamp" => r.t = x,
            "position_lat" => r.lat_deg = x * DEG_PER_SEMICIRCLE,
            "position_long" => r.lon_deg = x * DEG_PER_SEMICIRCLE,
            "altitude" => r.alt = Some(x),
            "enhanced_altitude" => enh_alt = Some(x),
            "speed" => r.speed = Some(x),
            "enhanced_speed" => enh_speed = Some(x),
            "distance" => r.distance = Some(x),
            "power" => r.power = Some(x),
            "cadence" => r.cadence = Some(x),
            "heart_rate" => r.heart_rate = Some(x),
            _ => {}
        }
    }
    // The enhanced fields have more range and resolution where both exist.
    r.alt = enh_alt.or(r.alt);
    r.speed = enh_speed.or(r.speed);
    let has_time = r.t.is_finite();
    if has_time && r.lat_deg.is_finite() && r.lon_deg.is_finite() {
        (Some(r), true)
    } else {
        (None, has_time)
    }
}

/// Decode `bytes` (the whole file) into raw records and repairs.
///
/// `fitparser` 0.10 panics on some corrupt inputs (an index out of range in
/// its parser, found by fuzzing); a bad file must be an error, not a crash,
/// so the decoder runs behind `catch_unwind`, with its panic message kept
/// quiet (see [`quiet_panics`]).
pub(super) fn read(path: &Path, bytes: &[u8]) -> Result<(Vec<RideRecord>, Vec<Repair>), RideError> {
    quiet_panics(|| std::panic::catch_unwind(|| decode(path, bytes))).unwrap_or_else(|_| {
        Err(RideError::Fit {
            file: path.to_path_buf(),
            offset: 0,
            records: 0,
            reason: "the FIT decoder failed on corrupt data; the file is damaged".into(),
        })
    })
}

thread_local! {
    /// Set while this thread runs the decoder: its panics are caught, so
    /// the hook stays silent for them.
    static IN_DECODER: std::cell::Cell<bool> = const { std::cell::Cell::new(false) };
}

#[cfg(test)]
thread_local! {
    /// Panics of this thread the hook silenced / passed on (tests only).
    static SILENCED: std::cell::Cell<usize> = const { std::cell::Cell::new(0) };
    static FORWARDED: std::cell::Cell<usize> = const { std::cell::Cell::new(0) };
}

/// Run `f` with the panic hook silenced for this thread's panics only.
///
/// A panic hook runs before unwinding, caught or not: the default one
/// prints "panicked at ..." for a panic the reader turns into an error, and
/// libFuzzer's aborts the process on it. So once per process a hook is put
/// on top of the one installed then, which passes every panic on except
/// those of a thread inside the decoder (a thread-local flag). It is never
/// taken down: swapping hooks per call races between threads. A hook set
/// later by someone else replaces it, and decoder panics then reach that
/// hook again (still caught, never a crash).
fn quiet_panics<T>(f: impl FnOnce() -> T) -> T {
    static INSTALL: std::sync::Once = std::sync::Once::new();
    INSTALL.call_once(|| {
        let prev = std::panic::take_hook();
        std::panic::set_hook(Box::new(move |info| {
            if IN_DECODER.with(std::cell::Cell::get) {
                #[cfg(test)]
                SILENCED.with(|c| c.set(c.get() + 1));
            } else {
                #[cfg(test)]
                FORWARDED.with(|c| c.set(c.get() + 1));
                prev(info);
            }
        }));
    });
    let was = IN_DECODER.with(|c| c.replace(true));
    let out = f();
    IN_DECODER.with(|c| c.set(was));
    out
}

fn decode(path: &Path, bytes: &[u8]) -> Result<(Vec<RideRecord>, Vec<Repair>), RideError> {
    let mut proc = FitStreamProcessor::new();
    let mut buf = bytes;
    let mut out = Vec::new();
    let mut repairs = Vec::new();
    let (mut messages, mut no_fix) = (0usize, 0usize);
    // A complete FIT file ends with its data checksum.
    let mut complete = false;
    let fail = |offset: usize, messages: usize, reason: String| RideError::Fit {
        file: path.to_path_buf(),
        offset,
        records: messages,
        reason,
    };
    while !buf.is_empty() {
        let offset = bytes.len() - buf.len();
        let next = match proc.deserialize_next(buf) {
            Ok(x) => x,
            Err(e) => match *e {
                ErrorKind::InvalidCrc((rest, obj, stored, computed)) => {
                    repairs.push(Repair::BadChecksum { stored, computed });
                    if matches!(obj, FitObject::Crc(_)) {
                        proc.reset();
                    }
                    let consumed = buf.len() - rest.len();
                    buf = &buf[consumed..];
                    continue;
                }
                other => {
                    let reason = match other {
                        o if complete => {
                            format!("bytes after the checksum are not a chained FIT file: {o}")
                        }
                        ErrorKind::UnexpectedEof(_) => "unexpected end of file".to_string(),
                        ErrorKind::ParseError(0, _) => "not a valid FIT header".to_string(),
                        o => o.to_string(),
                    };
                    if out.is_empty() {
                        return Err(fail(offset, messages, reason));
                    }
                    repairs.push(Repair::Truncated {
                        offset,
                        records_kept: out.len(),
                        reason,
                    });
                    break;
                }
            },
        };
        let (rest, obj) = next;
        buf = rest;
        complete = matches!(obj, FitObject::Crc(_));
        match obj {
            FitObject::Crc(_) => proc.reset(),
            FitObject::DataMessage(msg) => {
                let rec = proc
                    .decode_message(msg)
                    .map_err(|e| fail(offset, messages, e.to_string()))?;
                messages += 1;
                if rec.kind() == MesgNum::Record {
                    match to_record(&rec) {
                        (Some(r), _) => out.push(r),
                        (None, _) => no_fix += 1,
                    }
                }
            }
            FitObject::Header(_) | FitObject::DefinitionMessage(_) => {}
        }
    }
    let cut_clean = !complete
        && !repairs
            .iter()
            .any(|r| matches!(r, Repair::Truncated { .. }));
    if cut_clean {
        // The cut fell between two messages: nothing failed to parse, but the
        // file's declared data size and checksum never arrived.
        if out.is_empty() {
            return Err(fail(
                bytes.len(),
                messages,
                "file ends before its data and checksum".into(),
            ));
        }
        repairs.push(Repair::Truncated {
            offset: bytes.len(),
            records_kept: out.len(),
            reason: "file ends before its checksum".into(),
        });
    }
    if no_fix > 0 {
        repairs.push(Repair::NoFix { count: no_fix });
    }
    Ok((out, repairs))
}

#[cfg(test)]
mod tests {
    use super::{quiet_panics, FORWARDED, SILENCED};
    use std::cell::Cell;

    /// Inside `quiet_panics` a caught panic is silenced; outside it, the
    /// hook below gets it (the counters are this thread's own, so tests
    /// running beside this one cannot disturb them).
    #[test]
    fn decoder_panics_are_silent_and_others_pass_on() {
        let caught = quiet_panics(|| std::panic::catch_unwind(|| panic!("decoder")));
        assert!(caught.is_err());
        assert_eq!(
            (SILENCED.with(Cell::get), FORWARDED.with(Cell::get)),
            (1, 0)
        );
        let after = std::panic::catch_unwind(|| panic!("elsewhere (expected in this test)"));
        assert!(after.is_err());
        assert_eq!(
            (SILENCED.with(Cell::get), FORWARDED.with(Cell::get)),
            (1, 1)
        );
    }
}
