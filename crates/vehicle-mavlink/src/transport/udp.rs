//! MAVLink 2 over one UDP socket, one message per datagram, shared by the adapter's vehicle and
//! the simulated vehicle. Encoding and decoding work on stack buffers: nothing allocates per
//! message. A datagram that is not a whole, CRC-valid MAVLink 2 frame is counted and dropped;
//! with [`Signing`] on, so is a signed frame whose signature fails (the verdict on the frames
//! let through is [`MavSocket::last_auth`]).

use crate::protocol::signing::{Auth, SignatureError, Signing};
use crate::transport::count_signature_refusal;
use mac_adapter_core::config::SIGNATURE_LEN;
use mac_adapter_core::vehicle::LinkCounters;
use mavlink::dialects::common::MavMessage;
use mavlink::{MAVLinkV2MessageRaw, MavHeader, MavlinkVersion, Message};
use std::io;
use std::net::{SocketAddr, UdpSocket};
use std::time::Duration;

const STX_V2: u8 = 0xFD;
/// STX + 9 header bytes.
const HEADER_LEN: usize = 10;
const CRC_LEN: usize = 2;
/// MAVLink 2's "signed" incompatibility flag.
const IFLAG_SIGNED: u8 = 0x01;

/// One receive attempt.
// Boxing the message would allocate per datagram; the value lives on the stack for one call.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone, PartialEq)]
pub enum Received {
    /// A valid frame from the peer.
    Message(MavHeader, MavMessage),
    /// A datagram arrived and was counted and dropped (corrupt or foreign): more may follow.
    Dropped,
    /// Nothing there (would block, or the wait timed out).
    Empty,
}

/// Why a datagram was rejected.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DecodeError {
    NotMavlink2,
    Truncated,
    Unsupported,
    BadCrc,
    Unparsable,
    /// A signed frame whose signature does not hold.
    Signature(SignatureError),
}

/// The length of the frame that starts `data` (its first 3 bytes), signature included.
pub fn frame_len(data: &[u8]) -> usize {
    let signature = if data.get(2).is_some_and(|f| f & IFLAG_SIGNED != 0) {
        SIGNATURE_LEN
    } else {
        0
    };
    HEADER_LEN + data.get(1).map_or(0, |&n| n as usize) + CRC_LEN + signature
}

/// Parses exactly one unsigned MAVLink 2 frame from `data`.
pub fn decode(data: &[u8]) -> Result<(MavHeader, MavMessage), DecodeError> {
    decode_frame(data, None).map(|(h, m, _)| (h, m))
}

/// Parses exactly one MAVLink 2 frame from `data`. With `signing`, a signed frame must verify;
/// without, a signed frame is not understood (Unsupported).
pub fn decode_frame(
    data: &[u8],
    signing: Option<&mut Signing>,
) -> Result<(MavHeader, MavMessage, Auth), DecodeError> {
    if data.len() < HEADER_LEN + CRC_LEN || data[0] != STX_V2 {
        return Err(DecodeError::NotMavlink2);
    }
    // Of the incompatibility flags only signing is used on this link (no 32-bit system ids).
    let signed = match (data[2], signing.is_some()) {
        (0, _) => false,
        (IFLAG_SIGNED, true) => true,
        _ => return Err(DecodeError::Unsupported),
    };
    let len = frame_len(data);
    if data.len() != len {
        return Err(DecodeError::Truncated);
    }
    let mut raw = MAVLinkV2MessageRaw::new();
    raw.as_mut_slice()[..len].copy_from_slice(data);
    if !raw.has_valid_crc::<MavMessage>() {
        return Err(DecodeError::BadCrc);
    }
    let auth = match signing {
        Some(s) if signed => {
            s.verify(&raw).map_err(DecodeError::Signature)?;
            Auth::Signed
        }
        _ => Auth::Unsigned,
    };
    let header = MavHeader {
        system_id: raw.system_id(),
        component_id: raw.component_id(),
        sequence: raw.sequence(),
    };
    MavMessage::parse(MavlinkVersion::V2, raw.message_id(), raw.payload())
        .map(|m| (header, m, auth))
        .map_err(|_| DecodeError::Unparsable)
}

/// Serialises `msg` into `buf`, returning the frame length.
pub fn encode(buf: &mut [u8; 280], header: MavHeader, msg: &MavMessage) -> usize {
    let mut w: &mut [u8] = &mut buf[..];
    // 280 bytes hold the largest MAVLink 2 frame, so the write cannot fail.
    mavlink::write_v2_msg(&mut w, header, msg).unwrap_or(0)
}

/// This end's identity on the wire and its frame sequence: encodes outgoing messages.
pub struct Outgoing {
    system_id: u8,
    component_id: u8,
    sequence: u8,
    tx: [u8; 280],
    /// Signs every frame sent and checks every signed frame received.
    pub signing: Option<Signing>,
}

impl Outgoing {
    pub fn new(system_id: u8, component_id: u8) -> Self {
        Outgoing {
            system_id,
            component_id,
            sequence: 0,
            tx: [0; 280],
            signing: None,
        }
    }

    /// Encodes `msg` with this end's header and the next sequence number.
    pub fn frame(&mut self, msg: &MavMessage) -> ([u8; 280], usize) {
        let header = MavHeader {
            system_id: self.system_id as u32,
            component_id: self.component_id,
            sequence: self.sequence,
        };
        self.sequence = self.sequence.wrapping_add(1);
        let n = match self.signing.as_mut() {
            Some(s) => s.encode(&mut self.tx, header, msg),
            None => encode(&mut self.tx, header, msg),
        };
        (self.tx, n)
    }
}

/// One end of the link.
pub struct MavSocket {
    socket: UdpSocket,
    peer: Option<SocketAddr>,
    out: Outgoing,
    pub counters: LinkCounters,
    rx: [u8; 512],
    last_auth: Auth,
}

impl MavSocket {
    /// Binds `local`; `peer` None means "learn it from the first valid datagram".
    pub fn bind(
        local: SocketAddr,
        peer: Option<SocketAddr>,
        system_id: u8,
        component_id: u8,
    ) -> io::Result<Self> {
        let socket = UdpSocket::bind(local)?;
        Ok(MavSocket {
            socket,
            peer,
            out: Outgoing::new(system_id, component_id),
            counters: LinkCounters::default(),
            rx: [0; 512],
            last_auth: Auth::Unsigned,
        })
    }

    pub fn local_addr(&self) -> io::Result<SocketAddr> {
        self.socket.local_addr()
    }

    pub fn peer(&self) -> Option<SocketAddr> {
        self.peer
    }

    /// `None`: non-blocking; `Some(d)`: each receive blocks at most `d`.
    pub fn set_wait(&self, wait: Option<Duration>) -> io::Result<()> {
        match wait {
            None => self.socket.set_nonblocking(true),
            Some(d) => {
                self.socket.set_nonblocking(false)?;
                self.socket.set_read_timeout(Some(d))
            }
        }
    }

    /// Encodes `msg` with this end's header (no send): for fault injection on the raw bytes.
    pub fn frame(&mut self, msg: &MavMessage) -> ([u8; 280], usize) {
        self.out.frame(msg)
    }

    /// Signs what is sent and checks what is received from now on.
    pub fn set_signing(&mut self, signing: Signing) {
        self.out.signing = Some(signing);
    }

    pub fn signing(&self) -> Option<&Signing> {
        self.out.signing.as_ref()
    }

    /// Whether the last [`Received::Message`] was signed.
    pub fn last_auth(&self) -> Auth {
        self.last_auth
    }

    /// Sends raw bytes to the peer (silently nothing while the peer is unknown).
    pub fn send_raw(&mut self, bytes: &[u8]) {
        if let Some(peer) = self.peer {
            match self.socket.send_to(bytes, peer) {
                Ok(_) => self.counters.sent += 1,
                Err(_) => self.counters.send_errors += 1,
            }
        }
    }

    /// Sends `msg`; nothing once the signature timestamps are exhausted (counted).
    pub fn send(&mut self, msg: &MavMessage) {
        let (buf, n) = self.frame(msg);
        if n == 0 {
            self.counters.signing_exhausted += 1;
            return;
        }
        self.send_raw(&buf[..n]);
    }

    /// Receives one datagram. A dropped datagram is told apart from an empty socket, so a
    /// reader can go on draining; a signal (EINTR) retries the receive.
    pub fn recv(&mut self) -> io::Result<Received> {
        let (n, from) = loop {
            match self.socket.recv_from(&mut self.rx) {
                Ok(r) => break r,
                Err(e) if e.kind() == io::ErrorKind::Interrupted => self.counters.interrupted += 1,
                Err(e)
                    if e.kind() == io::ErrorKind::WouldBlock
                        || e.kind() == io::ErrorKind::TimedOut =>
                {
                    return Ok(Received::Empty)
                }
                // Linux reports an earlier ICMP "port unreachable" here; the peer may come back.
                Err(e) if e.kind() == io::ErrorKind::ConnectionRefused => {
                    return Ok(Received::Empty)
                }
                Err(e) => return Err(e),
            }
        };
        // A datagram from another address is dropped before its signature is checked: it
        // must not move the timestamps of the peer's streams.
        if self.peer.is_some_and(|p| p != from) {
            return Ok(match decode_frame(&self.rx[..n], None) {
                Err(DecodeError::Unsupported) | Ok(_) => {
                    self.counters.foreign += 1;
                    Received::Dropped
                }
                Err(_) => {
                    self.counters.corrupt += 1;
                    Received::Dropped
                }
            });
        }
        match decode_frame(&self.rx[..n], self.out.signing.as_mut()) {
            Err(DecodeError::Signature(why)) => {
                count_signature_refusal(&mut self.counters, why);
                Ok(Received::Dropped)
            }
            Err(_) => {
                self.counters.corrupt += 1;
                Ok(Received::Dropped)
            }
            Ok((h, m, auth)) => {
                self.peer = Some(from);
                self.counters.received += 1;
                self.last_auth = auth;
                Ok(Received::Message(h, m))
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use mavlink::dialects::common::HEARTBEAT_DATA;

    #[test]
    fn every_single_byte_corruption_is_rejected() {
        let mut buf = [0u8; 280];
        let header = MavHeader {
            system_id: 1,
            component_id: 1,
            sequence: 3,
        };
        let msg = MavMessage::HEARTBEAT(HEARTBEAT_DATA::default());
        let n = encode(&mut buf, header, &msg);
        assert!(decode(&buf[..n]).is_ok());
        for i in 0..n {
            for flip in [0x01u8, 0x80, 0xFF] {
                let mut bad = buf;
                bad[i] ^= flip;
                assert!(decode(&bad[..n]).is_err(), "byte {i} ^ {flip:#x} accepted");
            }
        }
        assert_eq!(decode(&buf[..n - 1]), Err(DecodeError::Truncated));
    }
}
