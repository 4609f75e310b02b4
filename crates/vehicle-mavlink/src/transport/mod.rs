//! The link a MAVLink end talks over: one datagram per message (UDP) or a byte stream (serial).
//! Both give the same [`Received`] per call, so the vehicle and the simulated vehicle do not
//! care which it is.

pub mod serial;
pub mod stream_framer;
pub mod udp;

use crate::protocol::signing::{Auth, SignatureError, Signing};
use crate::transport::serial::SerialLink;
use crate::transport::udp::{MavSocket, Received};
use mac_adapter_core::vehicle::LinkCounters;
use mavlink::dialects::common::MavMessage;
use std::io;
use std::time::Duration;

/// Counts a signed frame refused, and among them those from the future.
pub fn count_signature_refusal(counters: &mut LinkCounters, why: SignatureError) {
    counters.bad_signatures += 1;
    if why == SignatureError::Future {
        counters.future_signatures += 1;
    }
}

// Both variants are built once, at configure; their size never moves in a period.
#[allow(clippy::large_enum_variant)]
pub enum Transport {
    Udp(MavSocket),
    Serial(SerialLink),
}

impl Transport {
    /// `None`: receives never wait; `Some(d)`: each waits at most `d`.
    pub fn set_wait(&mut self, wait: Option<Duration>) -> io::Result<()> {
        match self {
            Transport::Udp(s) => s.set_wait(wait),
            Transport::Serial(s) => {
                s.set_wait(wait);
                Ok(())
            }
        }
    }

    pub fn recv(&mut self) -> io::Result<Received> {
        match self {
            Transport::Udp(s) => s.recv(),
            Transport::Serial(s) => s.recv(),
        }
    }

    pub fn send(&mut self, msg: &MavMessage) {
        match self {
            Transport::Udp(s) => s.send(msg),
            Transport::Serial(s) => s.send(msg),
        }
    }

    /// Encodes `msg` with this end's header (no send): for fault injection on the raw bytes.
    pub fn frame(&mut self, msg: &MavMessage) -> ([u8; 280], usize) {
        match self {
            Transport::Udp(s) => s.frame(msg),
            Transport::Serial(s) => s.frame(msg),
        }
    }

    pub fn send_raw(&mut self, bytes: &[u8]) {
        match self {
            Transport::Udp(s) => s.send_raw(bytes),
            Transport::Serial(s) => s.send_raw(bytes),
        }
    }

    /// Signs what is sent and checks what is received from now on.
    pub fn set_signing(&mut self, signing: Signing) {
        match self {
            Transport::Udp(s) => s.set_signing(signing),
            Transport::Serial(s) => s.set_signing(signing),
        }
    }

    pub fn signing(&self) -> Option<&Signing> {
        match self {
            Transport::Udp(s) => s.signing(),
            Transport::Serial(s) => s.signing(),
        }
    }

    /// Whether the last message received was signed (with the key, in time).
    pub fn last_auth(&self) -> Auth {
        match self {
            Transport::Udp(s) => s.last_auth(),
            Transport::Serial(s) => s.last_auth(),
        }
    }

    /// Whether there is someone to send to (a UDP end learns its peer; a serial line has one).
    pub fn has_peer(&self) -> bool {
        match self {
            Transport::Udp(s) => s.peer().is_some(),
            Transport::Serial(_) => true,
        }
    }

    /// Whether bytes arrive as a stream (frames may split, garbage may sit between them).
    pub fn is_stream(&self) -> bool {
        matches!(self, Transport::Serial(_))
    }

    pub fn counters(&self) -> LinkCounters {
        match self {
            Transport::Udp(s) => s.counters,
            Transport::Serial(s) => s.counters(),
        }
    }
}
