//! MAVLink 2 frames out of a byte stream (a serial port): a frame may arrive split across reads,
//! and bytes between frames (line noise, a MAVLink 1 peer, a boot banner) are skipped and
//! counted. A candidate frame that fails its CRC is dropped one byte at a time, so a false start
//! byte inside garbage cannot hide the real frame behind it. Fixed buffer, no allocation.

use crate::protocol::signing::{Auth, Signing};
use crate::transport::udp::{decode_frame, frame_len, DecodeError};
use mavlink::dialects::common::MavMessage;
use mavlink::MavHeader;

const STX_V2: u8 = 0xFD;
/// STX + 9 header bytes.
const HEADER_LEN: usize = 10;
/// Four of the largest frames (280 bytes).
const CAPACITY: usize = 1120;

pub struct StreamFramer {
    buf: [u8; CAPACITY],
    start: usize,
    end: usize,
    /// Bytes skipped while looking for a frame start.
    pub skipped_bytes: u64,
}

impl Default for StreamFramer {
    fn default() -> Self {
        StreamFramer {
            buf: [0; CAPACITY],
            start: 0,
            end: 0,
            skipped_bytes: 0,
        }
    }
}

impl StreamFramer {
    /// Room for the next [`StreamFramer::push`] (after moving the unread bytes to the front).
    pub fn free(&mut self) -> &mut [u8] {
        self.compact();
        &mut self.buf[self.end..]
    }

    /// Marks `n` bytes written into [`StreamFramer::free`] as received.
    pub fn filled(&mut self, n: usize) {
        self.end = (self.end + n).min(CAPACITY);
    }

    /// Appends bytes (as many as fit; returns how many).
    pub fn push(&mut self, data: &[u8]) -> usize {
        let room = self.free();
        let n = data.len().min(room.len());
        room[..n].copy_from_slice(&data[..n]);
        self.filled(n);
        n
    }

    fn compact(&mut self) {
        if self.start > 0 {
            self.buf.copy_within(self.start..self.end, 0);
            self.end -= self.start;
            self.start = 0;
        }
    }

    /// The next frame in the buffer: `None` until a whole one is there; `Some(Err)` for a
    /// candidate that was not a valid frame (its start byte is dropped, the rest rescanned).
    pub fn next_frame(&mut self) -> Option<Result<(MavHeader, MavMessage), DecodeError>> {
        self.next_frame_signed(None)
            .map(|r| r.map(|(h, m, _)| (h, m)))
    }

    /// [`StreamFramer::next_frame`], with signed frames checked by `signing`.
    pub fn next_frame_signed(
        &mut self,
        signing: Option<&mut Signing>,
    ) -> Option<Result<(MavHeader, MavMessage, Auth), DecodeError>> {
        while self.start < self.end && self.buf[self.start] != STX_V2 {
            self.start += 1;
            self.skipped_bytes += 1;
        }
        let avail = self.end - self.start;
        if avail < HEADER_LEN {
            return None;
        }
        let len = frame_len(&self.buf[self.start..self.end]);
        if avail < len {
            return None;
        }
        match decode_frame(&self.buf[self.start..self.start + len], signing) {
            Ok(frame) => {
                self.start += len;
                Some(Ok(frame))
            }
            // A whole, CRC-valid frame that is not authentic: gone as a whole.
            Err(e @ DecodeError::Signature(_)) => {
                self.start += len;
                Some(Err(e))
            }
            Err(e) => {
                self.start += 1;
                self.skipped_bytes += 1;
                Some(Err(e))
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::transport::udp::encode;
    use mavlink::dialects::common::HEARTBEAT_DATA;

    fn heartbeat(seq: u8) -> Vec<u8> {
        let mut buf = [0u8; 280];
        let h = MavHeader {
            system_id: 1,
            component_id: 1,
            sequence: seq,
        };
        let n = encode(
            &mut buf,
            h,
            &MavMessage::HEARTBEAT(HEARTBEAT_DATA::default()),
        );
        buf[..n].to_vec()
    }

    fn sequences(f: &mut StreamFramer) -> Vec<u8> {
        let mut out = Vec::new();
        while let Some(r) = f.next_frame() {
            if let Ok((h, _)) = r {
                out.push(h.sequence);
            }
        }
        out
    }

    #[test]
    fn a_frame_split_at_every_byte_is_found_once() {
        let frame = heartbeat(7);
        for cut in 1..frame.len() {
            let mut f = StreamFramer::default();
            f.push(&frame[..cut]);
            assert!(f.next_frame().is_none(), "frame found after {cut} bytes");
            f.push(&frame[cut..]);
            assert_eq!(sequences(&mut f), vec![7], "cut at {cut}");
            assert_eq!(f.skipped_bytes, 0);
        }
    }

    #[test]
    fn garbage_between_frames_is_skipped_and_counted() {
        let garbage = [0x00u8, 0x55, 0xFE, 0x10, 0x42];
        let mut stream = garbage.to_vec();
        stream.extend(heartbeat(1));
        stream.extend(garbage);
        stream.extend(heartbeat(2));
        let mut f = StreamFramer::default();
        f.push(&stream);
        assert_eq!(sequences(&mut f), vec![1, 2]);
        assert_eq!(f.skipped_bytes, 10);
    }

    #[test]
    fn a_false_start_byte_does_not_hide_the_next_frame() {
        // 0xFD with a "length" that swallows the real frame behind it: the CRC fails, the start
        // byte goes, and the real frame is found in the bytes already read.
        let mut stream = vec![0xFD, 0x05, 0x00];
        stream.extend(heartbeat(3));
        let mut f = StreamFramer::default();
        f.push(&stream);
        assert!(matches!(f.next_frame(), Some(Err(_))));
        assert_eq!(sequences(&mut f), vec![3]);
        assert_eq!(f.skipped_bytes, 3);
    }

    #[test]
    fn a_signed_frame_split_at_every_byte_is_verified_once() {
        let key = [9u8; 32];
        let mut tx = Signing::new(key, 0, 1000, std::env::temp_dir().join("unused"));
        let mut buf = [0u8; 280];
        let h = MavHeader {
            system_id: 1,
            component_id: 1,
            sequence: 4,
        };
        let n = tx.encode(
            &mut buf,
            h,
            &MavMessage::HEARTBEAT(HEARTBEAT_DATA::default()),
        );
        let frame = &buf[..n];
        for cut in 1..n {
            let mut rx = Signing::new(key, 0, 1000, std::env::temp_dir().join("unused"));
            let mut f = StreamFramer::default();
            f.push(&frame[..cut]);
            assert!(f.next_frame_signed(Some(&mut rx)).is_none(), "cut at {cut}");
            f.push(&frame[cut..]);
            let got = f.next_frame_signed(Some(&mut rx));
            assert!(
                matches!(got, Some(Ok((_, _, Auth::Signed)))),
                "cut at {cut}: {got:?}"
            );
            // The same bytes again: a replay, dropped as a whole frame.
            f.push(frame);
            assert!(matches!(
                f.next_frame_signed(Some(&mut rx)),
                Some(Err(DecodeError::Signature(_)))
            ));
            assert!(f.next_frame_signed(Some(&mut rx)).is_none());
            assert_eq!(f.skipped_bytes, 0);
        }
    }

    #[test]
    fn a_long_stream_through_a_small_window_keeps_every_frame() {
        let mut stream = Vec::new();
        for s in 0..100u8 {
            stream.extend(heartbeat(s));
            stream.push(0x00);
        }
        let mut f = StreamFramer::default();
        let mut got = Vec::new();
        // 37-byte reads, consuming as frames complete.
        for chunk in stream.chunks(37) {
            assert_eq!(f.push(chunk), chunk.len());
            got.extend(sequences(&mut f));
        }
        assert_eq!(got, (0..100).collect::<Vec<u8>>());
        assert_eq!(f.skipped_bytes, 100);
    }
}
