//! Serialized FMU states as the fmi2 layer writes them (crates/fmi2/src/fmu_state.rs):
//! `magic | version u16 | guid length u16 | guid | payload length u64 | payload | crc32`, the
//! payload being postcard((LayerState, model)). The fuzzer reads the layer part back to know
//! which phase and clock a tampered buffer claims, and edits doubles in the model part.

use super::ops::{Edit, Resealed};
use fmu_conformance::crc32;

/// The layer part of a buffer, with where each field sits.
#[derive(Debug, Clone, Copy)]
pub struct LayerPart {
    pub phase: u8,
    pub start: f64,
    pub stop: Option<f64>,
    pub time: f64,
    pub phase_at: usize,
    pub start_at: usize,
    pub time_at: usize,
    /// First byte of the model part.
    pub model_at: usize,
}

fn f64_at(b: &[u8], at: usize) -> Option<f64> {
    Some(f64::from_le_bytes(b.get(at..at + 8)?.try_into().ok()?))
}

fn payload_start(b: &[u8]) -> Option<usize> {
    let guid_len = u16::from_le_bytes(b.get(10..12)?.try_into().ok()?) as usize;
    Some(12 + guid_len + 8)
}

/// Parse the layer part; None if the bytes are not laid out as the layer writes them.
pub fn layer_part(b: &[u8]) -> Option<LayerPart> {
    let p = payload_start(b)?;
    let phase = *b.get(p)?;
    let start = f64_at(b, p + 1)?;
    let (stop, time_at) = match *b.get(p + 9)? {
        0 => (None, p + 10),
        1 => (Some(f64_at(b, p + 10)?), p + 18),
        _ => return None,
    };
    let time = f64_at(b, time_at)?;
    Some(LayerPart {
        phase,
        start,
        stop,
        time,
        phase_at: p,
        start_at: p + 1,
        time_at,
        model_at: time_at + 8,
    })
}

/// Recompute the trailing CRC32 after an edit, as a deliberate tamperer would.
pub fn reseal(b: &mut [u8]) {
    let n = b.len() - 4;
    let crc = crc32(&b[..n]);
    b[n..].copy_from_slice(&crc.to_le_bytes());
}

/// Offsets in the model part where one of `known` (the state's Real values) is stored: real
/// double fields, found by their bits (values 0 and 1 are too common to tell).
pub fn double_fields(b: &[u8], model_at: usize, known: &[f64]) -> Vec<usize> {
    let end = b.len().saturating_sub(4);
    let mut at = Vec::new();
    for v in known {
        if *v == 0.0 || *v == 1.0 || !v.is_finite() {
            continue;
        }
        let bits = v.to_le_bytes();
        let mut i = model_at;
        while i + 8 <= end {
            if b[i..i + 8] == bits {
                at.push(i);
            }
            i += 1;
        }
    }
    at.sort_unstable();
    at.dedup();
    at
}

/// What an edit is expected to do, for the oracle.
pub enum Edited {
    /// The FMU must refuse it (bad checksum, length, magic, GUID).
    MustRefuse(Vec<u8>),
    /// Checksum and frame are right; only validation can refuse it.
    Tampered(Vec<u8>),
    Intact(Vec<u8>),
}

/// Apply `edit` to `good`. `known` are the Real values of the state it holds (for finding
/// double fields), `other_fmu` a buffer of the other FMU.
pub fn apply(edit: Edit, good: &[u8], known: &[f64], other_fmu: &[u8]) -> Edited {
    let n = good.len();
    let mut b = good.to_vec();
    match edit {
        Edit::Intact => Edited::Intact(b),
        Edit::FlipBit(k) => {
            let bit = k as usize % (8 * n);
            b[bit / 8] ^= 1 << (bit % 8);
            Edited::MustRefuse(b)
        }
        Edit::Truncate(k) => {
            b.truncate(k as usize % n);
            Edited::MustRefuse(b)
        }
        Edit::Extend => {
            b.push(0);
            Edited::MustRefuse(b)
        }
        Edit::Garbage(x) => {
            // Not starting with the magic's 'F', whatever else.
            let garbage = (0..n)
                .map(|i| (i as u8).wrapping_mul(31) ^ x | 0x80)
                .collect();
            Edited::MustRefuse(garbage)
        }
        Edit::OtherFmu => Edited::MustRefuse(other_fmu.to_vec()),
        Edit::Resealed(r) => {
            let Some(layer) = layer_part(&b) else {
                return Edited::MustRefuse(b);
            };
            match r {
                Resealed::Double { at, value } => {
                    let fields = double_fields(&b, layer.model_at, known);
                    if let Some(&i) = fields.get(at as usize % fields.len().max(1)) {
                        b[i..i + 8].copy_from_slice(&value.to_le_bytes());
                    } else {
                        // No field found: overwrite the start of the model part.
                        let i = layer.model_at.min(n - 12);
                        b[i..i + 8].copy_from_slice(&value.to_le_bytes());
                    }
                }
                Resealed::Byte { at, value } => {
                    let p = layer.phase_at;
                    let i = p + at as usize % (n - 4 - p);
                    b[i] = value;
                }
                Resealed::LayerPhase(ph) => b[layer.phase_at] = ph,
                Resealed::LayerTime(t) => {
                    b[layer.time_at..layer.time_at + 8].copy_from_slice(&t.to_le_bytes())
                }
                Resealed::LayerStart(t) => {
                    b[layer.start_at..layer.start_at + 8].copy_from_slice(&t.to_le_bytes())
                }
            }
            reseal(&mut b);
            Edited::Tampered(b)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn crc32_of_the_check_string() {
        assert_eq!(crc32(b"123456789"), 0xCBF4_3926);
    }
}
