//! MAVLink 2 message signing (mavlink.io/en/guide/message_signing.html): the secret key, the
//! signature timestamps, and the check of every signed frame that arrives.
//!
//! The frame work (marking a frame signed, SHA-256/48 over key and frame, the signature fields)
//! is the `mavlink` crate's (`mav2-message-signing`). Its `SigningData` is not used: it keeps
//! its stream table in a `HashMap` behind a `Mutex` and forgets it at exit, and this state is
//! touched for every frame of the loop's period. Here the table is a fixed array, and the
//! timestamps survive a restart in a file.
//!
//! Timestamps (10 µs since 2015-01-01, 48 bits): ours are the wall clock or one more than the
//! last one used or accepted, whichever is later. A signed frame is accepted when its signature
//! is right, its timestamp is at most one minute ahead of ours ([`SignatureError::Future`]: a
//! key holder's far-future frame would otherwise drag our timestamps to the end of the 48 bits)
//! and newer than the last one of its stream (link id, system, component); a stream not seen
//! before may be at most one minute behind our timestamp. Our timestamp never wraps: at
//! [`MAX_TIMESTAMP`] nothing more is signed or sent ([`Signing::exhausted`]), and a file
//! holding more, or anything else it cannot hold, is refused when read back. Both the timestamp
//! and the stream table are kept in the timestamp file: read at start, written again at once
//! with the timestamp moved [`RESERVE`] ahead (so a run that is killed cannot make the next one
//! reuse its timestamps), and written at the end of the run. The table of a run that did not
//! reach its end is older than what that run accepted, so it is not restored: every stream is
//! new again, and a frame recorded in that run must then be within a minute of our timestamp,
//! which the reservation has moved ahead.

use mac_adapter_core::config::{FieldError, SigningConfig};
use mavlink::dialects::common::MavMessage;
use mavlink::{MAVLinkV2MessageRaw, MavHeader};
use std::io::Write;
use std::os::unix::fs::{MetadataExt, OpenOptionsExt};
use std::path::{Path, PathBuf};
use std::time::{SystemTime, UNIX_EPOCH};

/// SETUP_SIGNING's secret key.
pub const KEY_LEN: usize = 32;
/// A stream not seen before may be this far behind our timestamp: one minute (the spec's).
const NEW_STREAM_WINDOW: u64 = 6_000_000;
/// A frame may be this far ahead of our timestamp: one minute, as a new stream may lag.
const FUTURE_WINDOW: u64 = 6_000_000;
/// The largest timestamp 48 bits hold. Ours never reaches past it: at it, signing stops.
pub const MAX_TIMESTAMP: u64 = (1 << 48) - 1;
/// The timestamp written at start is this far ahead of the one in use: ten minutes of wall
/// clock, or six million frames on a clock that does not run.
pub const RESERVE: u64 = 60_000_000;
/// Streams remembered; a valid frame of a new stream beyond these is refused (counted). Only a
/// holder of the key can make a stream, so this bounds nothing an attacker controls.
const MAX_STREAMS: usize = 32;
/// 2015-01-01T00:00:00Z in Unix seconds.
const EPOCH_2015_S: u64 = 1_420_070_400;

/// Whether a frame that was let through was signed (with our key, in time) or not signed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Auth {
    #[default]
    Unsigned,
    Signed,
}

/// Why a signed frame was refused.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SignatureError {
    /// Not our key (or the frame was altered).
    Mismatch,
    /// Not newer than the last frame of its stream: a replay.
    Replayed,
    /// A new stream more than a minute behind our timestamp.
    Stale,
    /// A new stream when the table is full.
    TooManyStreams,
    /// More than a minute ahead of our timestamp.
    Future,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
struct Stream {
    link_id: u8,
    system: u8,
    component: u8,
    last: u64,
}

/// The key and timestamps of one link.
pub struct Signing {
    key: [u8; KEY_LEN],
    link_id: u8,
    /// The next timestamp we sign with is at least this.
    timestamp: u64,
    streams: [Stream; MAX_STREAMS],
    used: usize,
    state_file: PathBuf,
}

impl std::fmt::Debug for Signing {
    // Never print the key.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Signing")
            .field("link_id", &self.link_id)
            .field("timestamp", &self.timestamp)
            .field("streams", &self.used)
            .finish()
    }
}

/// The wall clock in signature units (0 before 2015: such a clock leaves the timestamps to
/// the file and the +1 per frame), at most [`MAX_TIMESTAMP`].
pub fn wall_timestamp() -> u64 {
    SystemTime::now().duration_since(UNIX_EPOCH).map_or(0, |d| {
        ((d.as_micros() as u64).saturating_sub(EPOCH_2015_S * 1_000_000) / 10).min(MAX_TIMESTAMP)
    })
}

/// Reads a key file: exactly 32 bytes, or 64 hex digits (a trailing newline allowed). Refused
/// if anyone but its owner may read or write it.
pub fn read_key(path: &Path, field: &str) -> Result<[u8; KEY_LEN], FieldError> {
    let shown = path.display();
    let meta =
        std::fs::metadata(path).map_err(|e| FieldError::new(field, format!("{shown}: {e}")))?;
    if !meta.is_file() {
        return Err(FieldError::new(
            field,
            format!("{shown} is not a regular file"),
        ));
    }
    if meta.mode() & 0o077 != 0 {
        return Err(FieldError::new(
            field,
            format!(
                "{shown} is accessible to group or others (mode {:o}): the key signs motor commands; chmod 600 it",
                meta.mode() & 0o777
            ),
        ));
    }
    let bytes = std::fs::read(path).map_err(|e| FieldError::new(field, format!("{shown}: {e}")))?;
    if bytes.len() == KEY_LEN {
        let mut key = [0u8; KEY_LEN];
        key.copy_from_slice(&bytes);
        return Ok(key);
    }
    let text = std::str::from_utf8(&bytes).unwrap_or("").trim_end();
    if text.len() == 2 * KEY_LEN && text.bytes().all(|b| b.is_ascii_hexdigit()) {
        let mut key = [0u8; KEY_LEN];
        for (i, k) in key.iter_mut().enumerate() {
            *k = u8::from_str_radix(&text[2 * i..2 * i + 2], 16).unwrap_or(0);
        }
        return Ok(key);
    }
    Err(FieldError::new(
        field,
        format!(
            "{shown} holds {} bytes: the key is 32 bytes (raw) or 64 hex digits",
            bytes.len()
        ),
    ))
}

impl Signing {
    /// Key and timestamps straight from values (tests, and the simulated peer); a `timestamp`
    /// beyond 48 bits is taken as [`MAX_TIMESTAMP`] (exhausted).
    pub fn new(key: [u8; KEY_LEN], link_id: u8, timestamp: u64, state_file: PathBuf) -> Self {
        Signing {
            key,
            link_id,
            timestamp: timestamp.min(MAX_TIMESTAMP),
            streams: [Stream::default(); MAX_STREAMS],
            used: 0,
            state_file,
        }
    }

    /// Reads the key and the timestamp file (none yet: a first run), then writes the file
    /// back with the timestamp [`RESERVE`] ahead, before any frame is signed.
    pub fn open(cfg: &SigningConfig, prefix: &str) -> Result<Self, FieldError> {
        let key = read_key(&cfg.key_file, &format!("{prefix}.key_file"))?;
        let path = cfg.timestamp_path();
        let field = format!("{prefix}.timestamp_file");
        let mut s = Signing::new(key, cfg.link_id, 0, path.clone());
        match std::fs::read_to_string(&path) {
            Ok(text) => s
                .load(&text)
                .map_err(|m| FieldError::new(&field, format!("{}: {m}", path.display())))?,
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
            Err(e) => return Err(FieldError::new(&field, format!("{}: {e}", path.display()))),
        }
        s.timestamp = s.timestamp.max(wall_timestamp());
        if s.exhausted() {
            return Err(FieldError::new(&field, s.exhausted_message()));
        }
        s.write_state((s.timestamp + RESERVE).min(MAX_TIMESTAMP), false)
            .map_err(|e| {
                FieldError::new(&field, format!("cannot write {}: {e}", path.display()))
            })?;
        Ok(s)
    }

    /// The timestamp the next signed frame gets at least.
    pub fn timestamp(&self) -> u64 {
        self.timestamp
    }

    /// The timestamps have reached the end of their 48 bits: nothing can be signed any more
    /// (wrapping to 0 would make every later frame a replay to the peer).
    pub fn exhausted(&self) -> bool {
        self.timestamp >= MAX_TIMESTAMP
    }

    /// Why nothing is signed once [`Signing::exhausted`], and what to do.
    pub fn exhausted_message(&self) -> String {
        format!(
            "the MAVLink signature timestamps of {} reached 2^48 - 1 = {MAX_TIMESTAMP}, the most \
             48 bits hold: frames are no longer signed or sent and arming is refused; give the \
             vehicle and the adapter a new key (SETUP_SIGNING) and remove the timestamp file",
            self.state_file.display()
        )
    }

    /// Reads the timestamp file back. Anything a run of this code cannot have written is
    /// refused: a value beyond 48 bits, a second timestamp line, a stream twice or ahead of the
    /// timestamp (every accepted frame moves the timestamp to at least its own).
    fn load(&mut self, text: &str) -> Result<(), String> {
        let mut timestamp = None;
        let mut ended = false;
        let in_range = |t: u64| {
            if t > MAX_TIMESTAMP {
                Err(format!(
                    "timestamp {t} is beyond 48 bits (at most {MAX_TIMESTAMP}): the file is corrupt"
                ))
            } else {
                Ok(t)
            }
        };
        for (n, line) in text.lines().enumerate() {
            let words: Vec<&str> = line.split_whitespace().collect();
            let bad = || {
                format!("line {}: {line:?} is not \"timestamp T\", \"ended\" or \"stream LINK SYSTEM COMPONENT T\"", n + 1)
            };
            match words.as_slice() {
                [] => {}
                [w, ..] if w.starts_with('#') => {}
                ["timestamp", _] if timestamp.is_some() => {
                    return Err(format!("line {}: a second \"timestamp\" line", n + 1))
                }
                ["timestamp", t] => {
                    timestamp = Some(in_range(t.parse::<u64>().map_err(|_| bad())?)?)
                }
                ["ended"] => ended = true,
                ["stream", l, sy, c, t] => {
                    let s = Stream {
                        link_id: l.parse().map_err(|_| bad())?,
                        system: sy.parse().map_err(|_| bad())?,
                        component: c.parse().map_err(|_| bad())?,
                        last: in_range(t.parse().map_err(|_| bad())?)?,
                    };
                    let same = |o: &Stream| {
                        (o.link_id, o.system, o.component) == (s.link_id, s.system, s.component)
                    };
                    if self.streams[..self.used].iter().any(same) {
                        return Err(format!("line {}: stream {l} {sy} {c} twice", n + 1));
                    }
                    if self.used == MAX_STREAMS {
                        return Err(format!("more than {MAX_STREAMS} streams"));
                    }
                    self.streams[self.used] = s;
                    self.used += 1;
                }
                _ => return Err(bad()),
            }
        }
        // An empty or cut file must not start the timestamps over.
        let t = timestamp.ok_or("no \"timestamp\" line: refusing to start the timestamps over")?;
        if let Some(s) = self.streams[..self.used].iter().find(|s| s.last > t) {
            return Err(format!(
                "stream {} {} {} at {} is ahead of timestamp {t}: the file is corrupt",
                s.link_id, s.system, s.component, s.last
            ));
        }
        self.timestamp = self.timestamp.max(t);
        if !ended {
            self.used = 0;
        }
        Ok(())
    }

    /// Writes the timestamps (at the end of a run): owner-only, whole or not at all.
    pub fn persist(&self) -> std::io::Result<()> {
        self.write_state(self.timestamp, true)
    }

    /// `ended`: the run is over (its stream table is complete).
    fn write_state(&self, timestamp: u64, ended: bool) -> std::io::Result<()> {
        let mut text = format!(
            "# mac-adapter MAVLink signing timestamps (10 us since 2015)\ntimestamp {timestamp}\n"
        );
        if ended {
            text.push_str("ended\n");
        }
        for s in &self.streams[..self.used] {
            text.push_str(&format!(
                "stream {} {} {} {}\n",
                s.link_id, s.system, s.component, s.last
            ));
        }
        let mut tmp = self.state_file.clone().into_os_string();
        tmp.push(".tmp");
        let tmp = PathBuf::from(tmp);
        let mut f = std::fs::OpenOptions::new()
            .write(true)
            .create(true)
            .truncate(true)
            .mode(0o600)
            .open(&tmp)?;
        f.write_all(text.as_bytes())?;
        f.sync_all()?;
        std::fs::rename(&tmp, &self.state_file)
    }

    /// Encodes `msg` as a signed frame into `out`; returns its length, or 0 once the
    /// timestamps are [`Signing::exhausted`] (nothing is to be sent then).
    pub fn encode(&mut self, out: &mut [u8; 280], header: MavHeader, msg: &MavMessage) -> usize {
        self.timestamp = self.timestamp.max(wall_timestamp());
        if self.exhausted() {
            return 0;
        }
        let mut raw = MAVLinkV2MessageRaw::new();
        raw.serialize_message_for_signing(header, msg);
        let ts = self.timestamp.to_le_bytes();
        raw.signature_timestamp_bytes_mut()
            .copy_from_slice(&ts[..6]);
        *raw.signature_link_id_mut() = self.link_id;
        let mut sig = [0u8; 6];
        raw.calculate_signature(&self.key, &mut sig);
        raw.signature_value_mut().copy_from_slice(&sig);
        self.timestamp += 1;
        let bytes = raw.raw_bytes();
        out[..bytes.len()].copy_from_slice(bytes);
        bytes.len()
    }

    /// Checks a signed frame (its CRC already checked); on success its timestamp becomes the
    /// last of its stream.
    pub fn verify(&mut self, raw: &MAVLinkV2MessageRaw) -> Result<(), SignatureError> {
        let mut sig = [0u8; 6];
        raw.calculate_signature(&self.key, &mut sig);
        // Compared without an early exit, so the time taken says nothing about the bytes.
        let diff = sig
            .iter()
            .zip(raw.signature_value())
            .fold(0u8, |d, (a, b)| d | (a ^ b));
        if diff != 0 {
            return Err(SignatureError::Mismatch);
        }
        let t = raw.signature_timestamp();
        let (link_id, system, component) = (
            raw.signature_link_id(),
            raw.system_id() as u8,
            raw.component_id(),
        );
        self.timestamp = self.timestamp.max(wall_timestamp());
        // Refused before the stream table is looked at: a far-future frame moves nothing.
        if t > self.timestamp.saturating_add(FUTURE_WINDOW) {
            return Err(SignatureError::Future);
        }
        let known = self.streams[..self.used]
            .iter()
            .position(|s| (s.link_id, s.system, s.component) == (link_id, system, component));
        match known {
            Some(i) if t <= self.streams[i].last => return Err(SignatureError::Replayed),
            Some(i) => self.streams[i].last = t,
            None if t.saturating_add(NEW_STREAM_WINDOW) < self.timestamp => {
                return Err(SignatureError::Stale)
            }
            None if self.used == MAX_STREAMS => return Err(SignatureError::TooManyStreams),
            None => {
                self.streams[self.used] = Stream {
                    link_id,
                    system,
                    component,
                    last: t,
                };
                self.used += 1;
            }
        }
        self.timestamp = self.timestamp.max(t);
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::transport::udp::decode_frame;
    use mavlink::dialects::common::HEARTBEAT_DATA;

    fn signing(dir: &Path) -> Signing {
        Signing::new([7; KEY_LEN], 3, 1000, dir.join("ts"))
    }

    fn heartbeat(s: &mut Signing, system: u32) -> Vec<u8> {
        let mut buf = [0u8; 280];
        let h = MavHeader {
            system_id: system,
            component_id: 1,
            sequence: 0,
        };
        let n = s.encode(
            &mut buf,
            h,
            &MavMessage::HEARTBEAT(HEARTBEAT_DATA::default()),
        );
        buf[..n].to_vec()
    }

    fn tmp() -> PathBuf {
        let d = std::env::temp_dir().join(format!(
            "mac-signing-{}-{:?}",
            std::process::id(),
            std::thread::current().id()
        ));
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    #[test]
    fn our_frames_verify_once_and_a_replay_or_another_key_is_refused() {
        let d = tmp();
        let mut tx = signing(&d);
        let mut rx = signing(&d);
        let f1 = heartbeat(&mut tx, 1);
        let f2 = heartbeat(&mut tx, 1);
        assert!(decode_frame(&f1, Some(&mut rx)).is_ok());
        assert!(decode_frame(&f2, Some(&mut rx)).is_ok());
        assert_eq!(
            decode_frame(&f1, Some(&mut rx)).err(),
            Some(crate::transport::udp::DecodeError::Signature(
                SignatureError::Replayed
            ))
        );
        let mut other = Signing::new([8; KEY_LEN], 3, 1000, d.join("x"));
        let f3 = heartbeat(&mut other, 1);
        assert_eq!(
            decode_frame(&f3, Some(&mut rx)).err(),
            Some(crate::transport::udp::DecodeError::Signature(
                SignatureError::Mismatch
            ))
        );
        // Without a key a signed frame is not understood at all.
        assert!(decode_frame(&f2, None).is_err());
    }

    /// A heartbeat signed with `key` at signature timestamp `t` (encode() would take the
    /// wall clock).
    fn stamped(key: &[u8; KEY_LEN], t: u64) -> MAVLinkV2MessageRaw {
        let h = MavHeader {
            system_id: 9,
            component_id: 9,
            sequence: 0,
        };
        let mut raw = MAVLinkV2MessageRaw::new();
        raw.serialize_message_for_signing(h, &MavMessage::HEARTBEAT(HEARTBEAT_DATA::default()));
        raw.signature_timestamp_bytes_mut()
            .copy_from_slice(&t.to_le_bytes()[..6]);
        let mut sig = [0u8; 6];
        raw.calculate_signature(key, &mut sig);
        raw.signature_value_mut().copy_from_slice(&sig);
        raw
    }

    #[test]
    fn a_new_stream_more_than_a_minute_behind_is_stale_and_within_it_is_taken() {
        let d = tmp();
        let key = [7; KEY_LEN];
        let now = wall_timestamp();
        let mut rx = Signing::new(key, 0, now, d.join("b"));
        assert_eq!(
            rx.verify(&stamped(&key, now - NEW_STREAM_WINDOW - 1000)),
            Err(SignatureError::Stale)
        );
        assert_eq!(
            rx.verify(&stamped(&key, now - NEW_STREAM_WINDOW / 2)),
            Ok(())
        );
        // Known now: only newer frames of it count, however close to our time.
        assert_eq!(
            rx.verify(&stamped(&key, now - NEW_STREAM_WINDOW / 2)),
            Err(SignatureError::Replayed)
        );
    }

    impl Signing {
        fn verify_bytes(&mut self, f: &[u8]) -> Result<(), SignatureError> {
            let mut raw = MAVLinkV2MessageRaw::new();
            raw.as_mut_slice()[..f.len()].copy_from_slice(f);
            self.verify(&raw)
        }
    }

    #[test]
    fn timestamps_and_streams_survive_a_restart() {
        let d = tmp();
        let key = d.join("key");
        std::fs::write(&key, [5u8; KEY_LEN]).unwrap();
        std::fs::set_permissions(&key, std::os::unix::fs::PermissionsExt::from_mode(0o600))
            .unwrap();
        let cfg = SigningConfig {
            key_file: key.clone(),
            link_id: 1,
            accept_unsigned_telemetry: false,
            timestamp_file: None,
        };
        let _ = std::fs::remove_file(cfg.timestamp_path());
        let mut peer = Signing::new([5; KEY_LEN], 0, 0, d.join("peer"));
        let f = heartbeat(&mut peer, 42);
        let mut a = Signing::open(&cfg, "s").unwrap();
        let first = a.timestamp();
        a.verify_bytes(&f).unwrap();
        a.persist().unwrap();
        let b_text = std::fs::read_to_string(cfg.timestamp_path()).unwrap();
        assert!(b_text.contains("stream 0 42 1 "), "{b_text}");
        let mut b = Signing::open(&cfg, "s").unwrap();
        assert!(b.timestamp() >= first);
        let reserved = b.timestamp() + RESERVE;
        // The frame accepted before the restart is a replay after it.
        assert_eq!(b.verify_bytes(&f), Err(SignatureError::Replayed));
        // Killed after the start: the next start is past the reservation, and a frame of the
        // killed run (here the same one) is a minute behind it, whatever the table said.
        let mut c = Signing::open(&cfg, "s").unwrap();
        assert!(c.timestamp() >= reserved);
        assert_eq!(c.used, 0);
        assert_eq!(c.verify_bytes(&f), Err(SignatureError::Stale));
        // A cut file is refused, not taken as "start over".
        std::fs::write(cfg.timestamp_path(), "").unwrap();
        let e = Signing::open(&cfg, "s").unwrap_err();
        assert_eq!(e.field, "s.timestamp_file");
    }

    #[test]
    fn a_frame_more_than_a_minute_ahead_is_refused_and_moves_nothing() {
        let d = tmp();
        let key = [7; KEY_LEN];
        let now = wall_timestamp();
        let mut rx = Signing::new(key, 0, now, d.join("f"));
        // The key holder's far-future frame: refused, our timestamp and table untouched.
        assert_eq!(
            rx.verify(&stamped(&key, MAX_TIMESTAMP - 2)),
            Err(SignatureError::Future)
        );
        assert_eq!(rx.used, 0);
        assert!(rx.timestamp() < now + FUTURE_WINDOW, "{}", rx.timestamp());
        // The same stream within the window afterwards is new and taken.
        assert_eq!(rx.verify(&stamped(&key, now + FUTURE_WINDOW / 2)), Ok(()));
        assert!(rx.timestamp() >= now + FUTURE_WINDOW / 2);
    }

    #[test]
    fn at_the_end_of_48_bits_nothing_is_signed_and_nothing_wraps() {
        let d = tmp();
        let mut tx = Signing::new([7; KEY_LEN], 3, MAX_TIMESTAMP - 2, d.join("e"));
        let mut rx = Signing::new([7; KEY_LEN], 3, MAX_TIMESTAMP - 2, d.join("e2"));
        for _ in 0..2 {
            let f = heartbeat(&mut tx, 1);
            assert!(rx.verify_bytes(&f).is_ok());
        }
        assert!(tx.exhausted());
        let mut buf = [0u8; 280];
        let h = MavHeader::default();
        let msg = MavMessage::HEARTBEAT(HEARTBEAT_DATA::default());
        assert_eq!(tx.encode(&mut buf, h, &msg), 0, "signed past 2^48 - 1");
        assert_eq!(tx.timestamp(), MAX_TIMESTAMP);
        assert!(tx.exhausted_message().contains("2^48 - 1"));
        // Kept as it is: the file holds 2^48 - 1, and a start from it is refused.
        tx.persist().unwrap();
        let text = std::fs::read_to_string(d.join("e")).unwrap();
        assert!(
            text.contains(&format!("timestamp {MAX_TIMESTAMP}\n")),
            "{text}"
        );
        assert!(Signing::new([0; KEY_LEN], 0, 1 << 50, d.join("x")).exhausted());
    }

    #[test]
    fn a_timestamp_file_this_code_cannot_have_written_is_refused() {
        let d = tmp();
        let mut s = signing(&d);
        for bad in [
            "timestamp 281474976711259\n".to_string(),
            format!("timestamp {}\n", 1u64 << 48),
            "timestamp 10\ntimestamp 20\n".into(),
            "timestamp 100\nended\nstream 0 1 1 50\nstream 0 1 1 60\n".into(),
            "timestamp 100\nended\nstream 0 1 1 200\n".into(),
            format!("timestamp 100\nended\nstream 0 1 1 {}\n", 1u64 << 48),
        ] {
            s.used = 0;
            assert!(s.load(&bad).is_err(), "taken: {bad:?}");
        }
        s.used = 0;
        assert_eq!(s.load("timestamp 100\nended\nstream 0 1 1 100\n"), Ok(()));
        // An exhausted file is refused at the start, with the way out.
        let key = d.join("key3");
        std::fs::write(&key, [5u8; KEY_LEN]).unwrap();
        std::fs::set_permissions(&key, std::os::unix::fs::PermissionsExt::from_mode(0o600))
            .unwrap();
        let cfg = SigningConfig {
            key_file: key,
            link_id: 1,
            accept_unsigned_telemetry: false,
            timestamp_file: Some(d.join("exhausted")),
        };
        std::fs::write(d.join("exhausted"), format!("timestamp {MAX_TIMESTAMP}\n")).unwrap();
        let e = Signing::open(&cfg, "s").unwrap_err();
        assert!(e.message.contains("new key"), "{}", e.message);
        // Close to the end, the reservation written at the start stops at 2^48 - 1.
        std::fs::write(
            d.join("exhausted"),
            format!("timestamp {}\n", MAX_TIMESTAMP - 5),
        )
        .unwrap();
        let s = Signing::open(&cfg, "s").unwrap();
        assert_eq!(s.timestamp(), MAX_TIMESTAMP - 5);
        let text = std::fs::read_to_string(d.join("exhausted")).unwrap();
        assert!(
            text.contains(&format!("timestamp {MAX_TIMESTAMP}\n")),
            "{text}"
        );
    }

    #[test]
    fn a_key_others_can_read_or_of_the_wrong_size_is_refused() {
        let d = tmp();
        let key = d.join("key2");
        std::fs::write(&key, [5u8; KEY_LEN]).unwrap();
        let mode = |m| {
            std::fs::set_permissions(&key, std::os::unix::fs::PermissionsExt::from_mode(m)).unwrap()
        };
        mode(0o644);
        let e = read_key(&key, "k").unwrap_err();
        assert!(e.message.contains("chmod 600"), "{}", e.message);
        mode(0o640);
        assert!(read_key(&key, "k").is_err());
        mode(0o400);
        assert_eq!(read_key(&key, "k").unwrap(), [5u8; KEY_LEN]);
        mode(0o600);
        std::fs::write(&key, [5u8; 31]).unwrap();
        assert!(read_key(&key, "k")
            .unwrap_err()
            .message
            .contains("31 bytes"));
        std::fs::write(&key, format!("{}\n", "0a".repeat(32))).unwrap();
        assert_eq!(read_key(&key, "k").unwrap(), [10u8; KEY_LEN]);
    }
}
