//! FMU state snapshots (fmi2GetFMUstate & co.) and their byte format.
//!
//! Byte format, all integers little-endian:
//! `magic "FMI2RSST" | version u16 | guid length u16 | guid | payload length u64 |
//!  postcard((LayerState, model)) | crc32 of everything before`.
//! The GUID makes a buffer from another FMU (or another interface version) a
//! clear error instead of garbage.

use serde::{Deserialize, Serialize};

use crate::model::FmuModel;
use crate::state_machine::Phase;

const MAGIC: &[u8; 8] = b"FMI2RSST";
pub const FORMAT_VERSION: u16 = 1;
/// Tag at the start of an in-memory snapshot, to refuse foreign pointers.
const SNAPSHOT_TAG: u64 = 0x464d_4932_534e_4150; // "FMI2SNAP"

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

impl Default for LayerState {
    fn default() -> Self {
        Self::new()
    }
}

/// An `fmi2FMUstate` points at one of these (boxed).
#[repr(C)]
pub struct Snapshot<M> {
    tag: u64,
    guid: &'static str,
    pub layer: LayerState,
    pub model: M,
}

impl<M: FmuModel> Snapshot<M> {
    pub fn new(layer: LayerState, model: M) -> Self {
        Snapshot {
            tag: SNAPSHOT_TAG,
            guid: M::GUID,
            layer,
            model,
        }
    }

    /// The snapshot behind an `fmi2FMUstate`, if it is one of ours for this model.
    ///
    /// # Safety
    /// `p` is NULL or points to readable memory of at least a tag and a `&str`
    /// (the importer hands back what fmi2GetFMUstate gave it).
    pub unsafe fn from_ptr<'a>(p: *mut std::ffi::c_void) -> Option<&'a mut Snapshot<M>> {
        if p.is_null() {
            return None;
        }
        let s = p.cast::<Snapshot<M>>();
        // SAFETY: tag and guid are the first fields of a repr(C) struct, shared
        // by every Snapshot<_>; only after both match is the rest touched.
        unsafe {
            if (*s).tag != SNAPSHOT_TAG || (*s).guid != M::GUID {
                return None;
            }
            Some(&mut *s)
        }
    }

    pub fn into_ptr(self: Box<Self>) -> *mut std::ffi::c_void {
        Box::into_raw(self).cast()
    }

    /// # Safety
    /// `p` came from `into_ptr` for this `M` and is not used afterwards.
    pub unsafe fn free(p: *mut std::ffi::c_void) {
        let s = p.cast::<Snapshot<M>>();
        // SAFETY: per contract; the tag is cleared first so a second free of the
        // same pointer is refused by `from_ptr` while the memory is still mapped.
        unsafe {
            (*s).tag = 0;
            drop(Box::from_raw(s));
        }
    }
}

/// Serialise to the byte format above.
pub fn encode<M: FmuModel>(layer: &LayerState, model: &M) -> Result<Vec<u8>, String> {
    let payload = postcard::to_stdvec(&(layer, model))
        .map_err(|e| format!("cannot serialise FMU state: {e}"))?;
    let guid = M::GUID.as_bytes();
    let mut out = Vec::with_capacity(8 + 2 + 2 + guid.len() + 8 + payload.len() + 4);
    out.extend_from_slice(MAGIC);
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
pub fn decode<M: FmuModel>(bytes: &[u8]) -> Result<(LayerState, M), String> {
    let mut r = Reader { bytes, pos: 0 };
    let magic = r
        .take(8)
        .ok_or("serialized FMU state truncated: no header")?;
    if magic != MAGIC {
        return Err("not a serialized FMU state of the fmi2 layer (wrong magic bytes)".into());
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
