//! FMU state snapshots (fmi2GetFMUstate, fmi3GetFMUState & co.) and their byte format.
//!
//! Byte format, all integers little-endian:
//! `magic ("FMI2RSST" or "FMI3RSST", by standard) | version u16 | guid length u16 | guid | payload length u64 |
//!  postcard((LayerState, model)) | crc32 of everything before`.
//! The GUID makes a buffer from another FMU (or another interface version) a
//! clear error instead of garbage; the magic, one serialised through the other standard.

use serde::{Deserialize, Serialize};

use crate::model::FmuModel;
use crate::state_machine::{Phase, Standard};

pub const FORMAT_VERSION: u16 = 1;
/// What the layer keeps besides the model.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct LayerState {
    pub phase: Phase,
    pub start_time: f64,
    pub stop_time: Option<f64>,
    /// End of the last step = the next expected currentCommunicationPoint.
    pub time: f64,
}

impl LayerState {
    pub fn new() -> Self {
        LayerState {
            phase: Phase::Instantiated,
            start_time: 0.0,
            stop_time: None,
            time: 0.0,
        }
    }
}

impl LayerState {
    /// What every layer state reached through the calls meets: times finite, the stop time (if
    /// any) finite and not before the start, no Fatal phase. A
    /// restored state that does not is refused, naming the field (a recomputed CRC proves
    /// nothing: with time = NaN every step would pass the continuity check).
    pub fn check(&self) -> Result<(), String> {
        use crate::number::Compact;
        if self.phase == Phase::Fatal {
            return Err("phase = Fatal: a state taken after a panic cannot be restored".into());
        }
        if !self.start_time.is_finite() {
            return Err(format!(
                "startTime = {}: must be finite",
                Compact(self.start_time)
            ));
        }
        if let Some(stop) = self.stop_time {
            if !(stop.is_finite() && stop >= self.start_time) {
                return Err(format!(
                    "stopTime = {}: must be finite and >= startTime = {}",
                    Compact(stop),
                    Compact(self.start_time)
                ));
            }
        }
        // Not `time >= startTime`: the continuity check lets an importer's round-off carry the
        // clock slightly below it.
        if !self.time.is_finite() {
            return Err(format!("time = {}: must be finite", Compact(self.time)));
        }
        Ok(())
    }
}

impl Default for LayerState {
    fn default() -> Self {
        Self::new()
    }
}

/// What an `fmi2FMUstate` points at: the layer's and the model's state at one moment. Owned by
/// the instance that made it ([`crate::owned_states::OwnedStates`]).
pub struct Snapshot<M> {
    pub layer: LayerState,
    pub model: M,
}

impl<M: FmuModel> Snapshot<M> {
    pub fn new(layer: LayerState, model: M) -> Self {
        Snapshot { layer, model }
    }
}

/// Serialise to the byte format above.
pub fn encode<M: FmuModel>(
    std: &Standard,
    layer: &LayerState,
    model: &M,
) -> Result<Vec<u8>, String> {
    let payload = postcard::to_stdvec(&(layer, model))
        .map_err(|e| format!("cannot serialise FMU state: {e}"))?;
    let guid = M::GUID.as_bytes();
    let mut out = Vec::with_capacity(8 + 2 + 2 + guid.len() + 8 + payload.len() + 4);
    out.extend_from_slice(std.state_magic);
    out.extend_from_slice(&FORMAT_VERSION.to_le_bytes());
    out.extend_from_slice(&(guid.len() as u16).to_le_bytes());
    out.extend_from_slice(guid);
    out.extend_from_slice(&(payload.len() as u64).to_le_bytes());
    out.extend_from_slice(&payload);
    let crc = crc32fast::hash(&out);
    out.extend_from_slice(&crc.to_le_bytes());
    Ok(out)
}

/// Check every header field, then the checksum, then the GUID, then decode.
pub fn decode<M: FmuModel>(std: &Standard, bytes: &[u8]) -> Result<(LayerState, M), String> {
    let mut r = Reader { bytes, pos: 0 };
    let magic = r
        .take(8)
        .ok_or("serialized FMU state truncated: no header")?;
    if magic != std.state_magic {
        return Err(format!(
            "not a serialized {} FMU state of this layer (wrong magic bytes)",
            std.name
        ));
    }
    let version = u16::from_le_bytes(
        r.array()
            .ok_or("serialized FMU state truncated in header")?,
    );
    if version != FORMAT_VERSION {
        return Err(format!(
            "serialized FMU state has format version {version}, this FMU reads version {FORMAT_VERSION}"
        ));
    }
    let guid_len = u16::from_le_bytes(
        r.array()
            .ok_or("serialized FMU state truncated in header")?,
    );
    let guid = r
        .take(guid_len.into())
        .ok_or("serialized FMU state truncated in GUID")?;
    let len = u64::from_le_bytes(
        r.array()
            .ok_or("serialized FMU state truncated in header")?,
    );
    let remaining = (bytes.len() - r.pos) as u64;
    if remaining != len.saturating_add(4) {
        return Err(format!(
            "serialized FMU state has wrong length: header says {len}-byte payload + 4-byte checksum, buffer holds {remaining} bytes after the header"
        ));
    }
    let body_end = bytes.len() - 4;
    let stored = u32::from_le_bytes(bytes[body_end..].try_into().map_err(|_| "unreachable")?);
    let actual = crc32fast::hash(&bytes[..body_end]);
    if stored != actual {
        return Err(format!(
            "serialized FMU state is corrupted: checksum {actual:08x}, expected {stored:08x}"
        ));
    }
    if guid != M::GUID.as_bytes() {
        return Err(format!(
            "serialized FMU state belongs to another FMU or interface (GUID {}), this is {} with GUID {}",
            String::from_utf8_lossy(guid),
            M::MODEL_IDENTIFIER,
            M::GUID
        ));
    }
    let payload = &bytes[r.pos..body_end];
    let (state, rest) = postcard::take_from_bytes::<(LayerState, M)>(payload)
        .map_err(|e| format!("serialized FMU state payload cannot be decoded: {e}"))?;
    if !rest.is_empty() {
        return Err(format!(
            "serialized FMU state payload has {} trailing bytes",
            rest.len()
        ));
    }
    Ok(state)
}

struct Reader<'a> {
    bytes: &'a [u8],
    pos: usize,
}

impl<'a> Reader<'a> {
    fn take(&mut self, n: usize) -> Option<&'a [u8]> {
        let s = self.bytes.get(self.pos..self.pos.checked_add(n)?)?;
        self.pos += n;
        Some(s)
    }

    fn array<const N: usize>(&mut self) -> Option<[u8; N]> {
        self.take(N)?.try_into().ok()
    }
}
