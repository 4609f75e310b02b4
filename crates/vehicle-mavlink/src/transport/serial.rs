//! MAVLink 2 over a serial port. The `serialport` crate opens the device and sets termios (raw
//! 8N1, the baud rate, no flow control); the reads and writes then go straight to the file
//! descriptor with poll(2), so a period neither allocates (the crate's timeout errors would)
//! nor blocks longer than asked. Frames come out of a [`StreamFramer`].

use crate::protocol::signing::{Auth, Signing};
use crate::transport::count_signature_refusal;
use crate::transport::stream_framer::StreamFramer;
use crate::transport::udp::{DecodeError, Outgoing, Received};
use mac_adapter_core::vehicle::LinkCounters;
use mavlink::dialects::common::MavMessage;
use serialport::TTYPort;
use std::io;
use std::os::fd::{AsRawFd, RawFd};
use std::time::Duration;

/// A write that cannot go on within this long drops the rest of the frame (counted).
const WRITE_WAIT_MS: i32 = 5;

pub struct SerialLink {
    /// Owns the descriptor (closed on drop).
    port: TTYPort,
    fd: RawFd,
    /// poll(2) timeout of a read, ms (0: do not wait).
    wait_ms: i32,
    framer: StreamFramer,
    out: Outgoing,
    pub counters: LinkCounters,
    last_auth: Auth,
}

impl SerialLink {
    /// Opens `device` at `baud` (raw 8N1, exclusive).
    pub fn open(device: &str, baud: u32, system_id: u8, component_id: u8) -> io::Result<Self> {
        let port = serialport::new(device, baud)
            .flow_control(serialport::FlowControl::None)
            .open_native()?;
        Self::from_port(port, system_id, component_id)
    }

    /// Uses a port that is already open (e.g. the master end of a pseudo-terminal pair).
    pub fn from_port(port: TTYPort, system_id: u8, component_id: u8) -> io::Result<Self> {
        let fd = port.as_raw_fd();
        // SAFETY: fcntl on a descriptor we own, with plain integer flags.
        unsafe {
            let flags = libc::fcntl(fd, libc::F_GETFL);
            if flags < 0 || libc::fcntl(fd, libc::F_SETFL, flags | libc::O_NONBLOCK) < 0 {
                return Err(io::Error::last_os_error());
            }
        }
        Ok(SerialLink {
            port,
            fd,
            wait_ms: 0,
            framer: StreamFramer::default(),
            out: Outgoing::new(system_id, component_id),
            counters: LinkCounters::default(),
            last_auth: Auth::Unsigned,
        })
    }

    pub fn port(&self) -> &TTYPort {
        &self.port
    }

    /// `None`: reads never wait; `Some(d)`: a read waits at most `d` for bytes.
    pub fn set_wait(&mut self, wait: Option<Duration>) {
        self.wait_ms = wait.map_or(0, |d| d.as_millis().clamp(1, i32::MAX as u128) as i32);
    }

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

    /// Sends `msg`; nothing once the signature timestamps are exhausted (counted).
    pub fn send(&mut self, msg: &MavMessage) {
        let (buf, n) = self.frame(msg);
        if n == 0 {
            self.counters.signing_exhausted += 1;
            return;
        }
        self.send_raw(&buf[..n]);
    }

    /// Writes all of `bytes`, waiting up to `WRITE_WAIT_MS` whenever the output is full.
    pub fn send_raw(&mut self, bytes: &[u8]) {
        let mut off = 0;
        while off < bytes.len() {
            let rest = &bytes[off..];
            // SAFETY: `rest` is a valid buffer of `rest.len()` bytes.
            let n = unsafe { libc::write(self.fd, rest.as_ptr().cast(), rest.len()) };
            if n > 0 {
                off += n as usize;
                continue;
            }
            match io::Error::last_os_error().kind() {
                io::ErrorKind::Interrupted => self.counters.interrupted += 1,
                io::ErrorKind::WouldBlock if poll(self.fd, libc::POLLOUT, WRITE_WAIT_MS) => {}
                _ => {
                    self.counters.send_errors += 1;
                    return;
                }
            }
        }
        self.counters.sent += 1;
    }

    /// Reads what the port has (after waiting up to the set wait); false if nothing came.
    fn read_some(&mut self) -> io::Result<bool> {
        if self.wait_ms > 0 && !poll(self.fd, libc::POLLIN, self.wait_ms) {
            return Ok(false);
        }
        loop {
            let room = self.framer.free();
            // SAFETY: `room` is a valid, writable buffer of `room.len()` bytes.
            let n = unsafe { libc::read(self.fd, room.as_mut_ptr().cast(), room.len()) };
            if n > 0 {
                self.framer.filled(n as usize);
                return Ok(true);
            }
            if n == 0 {
                return Ok(false);
            }
            let e = io::Error::last_os_error();
            match e.kind() {
                io::ErrorKind::Interrupted => self.counters.interrupted += 1,
                io::ErrorKind::WouldBlock => return Ok(false),
                _ => return Err(e),
            }
        }
    }

    /// The next frame: from the bytes already read, else after one read. A candidate that was
    /// not a valid frame is counted and reported as dropped, so a reader goes on draining.
    pub fn recv(&mut self) -> io::Result<Received> {
        let mut read = false;
        loop {
            match self.framer.next_frame_signed(self.out.signing.as_mut()) {
                Some(Ok((h, m, auth))) => {
                    self.counters.received += 1;
                    self.last_auth = auth;
                    return Ok(Received::Message(h, m));
                }
                Some(Err(DecodeError::Signature(why))) => {
                    count_signature_refusal(&mut self.counters, why);
                    return Ok(Received::Dropped);
                }
                Some(Err(_)) => {
                    self.counters.corrupt += 1;
                    return Ok(Received::Dropped);
                }
                None if read => return Ok(Received::Empty),
                None => {
                    if !self.read_some()? {
                        return Ok(Received::Empty);
                    }
                    read = true;
                }
            }
        }
    }

    pub fn counters(&self) -> LinkCounters {
        LinkCounters {
            skipped_bytes: self.framer.skipped_bytes,
            ..self.counters
        }
    }
}

/// Waits up to `ms` for `events` on `fd`; true if they came.
fn poll(fd: RawFd, events: libc::c_short, ms: i32) -> bool {
    let mut p = libc::pollfd {
        fd,
        events,
        revents: 0,
    };
    // SAFETY: one valid pollfd. EINTR reads as "not yet": the caller's loop comes back.
    unsafe { libc::poll(&mut p, 1, ms) == 1 && p.revents & events != 0 }
}
