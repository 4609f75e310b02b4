//! One end of the adapter–host socket pair: `AF_UNIX`, `SOCK_SEQPACKET`, so a message is one
//! datagram (never split, never merged) and the end whose peer process is gone reads a
//! hang-up. Sending and receiving work in the caller's buffers.

use std::io;
use std::os::fd::{AsRawFd, FromRawFd, OwnedFd, RawFd};
use std::time::Duration;

/// What a bounded wait for a datagram saw.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Readiness {
    /// A datagram is waiting (possibly the last one of a peer that is gone since).
    Ready,
    /// The peer's end is closed: its process ended.
    HungUp,
    /// Nothing within the time, or a signal interrupted the wait.
    Quiet,
}

pub struct Channel {
    fd: OwnedFd,
}

fn retry_eintr(mut f: impl FnMut() -> isize) -> io::Result<usize> {
    loop {
        let n = f();
        if n >= 0 {
            return Ok(n as usize);
        }
        let e = io::Error::last_os_error();
        if e.kind() != io::ErrorKind::Interrupted {
            return Err(e);
        }
    }
}

impl Channel {
    /// A connected pair, both ends close-on-exec.
    pub fn pair() -> io::Result<(Channel, Channel)> {
        let mut fds = [0; 2];
        // SAFETY: socketpair writes two descriptors into the array it is given.
        let r = unsafe {
            libc::socketpair(
                libc::AF_UNIX,
                libc::SOCK_SEQPACKET | libc::SOCK_CLOEXEC,
                0,
                fds.as_mut_ptr(),
            )
        };
        if r != 0 {
            return Err(io::Error::last_os_error());
        }
        // SAFETY: the two descriptors are fresh and owned by nothing else.
        let own = |fd| Channel {
            fd: unsafe { OwnedFd::from_raw_fd(fd) },
        };
        Ok((own(fds[0]), own(fds[1])))
    }

    /// The end a process inherited as descriptor `fd`.
    ///
    /// # Safety
    /// `fd` must be an open socket of a pair that nothing else in the process owns.
    pub unsafe fn inherited(fd: RawFd) -> Channel {
        Channel {
            // SAFETY: the caller's promise.
            fd: unsafe { OwnedFd::from_raw_fd(fd) },
        }
    }

    pub fn raw(&self) -> RawFd {
        self.fd.as_raw_fd()
    }

    /// Sends `buf` as one datagram (no SIGPIPE when the peer is gone: an error).
    pub fn send(&self, buf: &[u8]) -> io::Result<()> {
        let n = retry_eintr(|| {
            // SAFETY: a valid descriptor and a live buffer of buf.len() bytes.
            unsafe {
                libc::send(
                    self.raw(),
                    buf.as_ptr().cast(),
                    buf.len(),
                    libc::MSG_NOSIGNAL,
                )
            }
        })?;
        if n != buf.len() {
            return Err(io::Error::other("a datagram was sent short"));
        }
        Ok(())
    }

    /// Receives one datagram into `buf`, waiting for it: its whole length (longer than `buf`
    /// when it was cut), 0 when the peer is gone.
    pub fn recv(&self, buf: &mut [u8]) -> io::Result<usize> {
        retry_eintr(|| {
            // SAFETY: a valid descriptor and a live buffer of buf.len() bytes.
            unsafe {
                libc::recv(
                    self.raw(),
                    buf.as_mut_ptr().cast(),
                    buf.len(),
                    libc::MSG_TRUNC,
                )
            }
        })
    }

    /// Waits at most `timeout` for a datagram or the peer's hang-up (ppoll: sub-millisecond).
    pub fn wait(&self, timeout: Duration) -> io::Result<Readiness> {
        let mut p = libc::pollfd {
            fd: self.raw(),
            events: libc::POLLIN,
            revents: 0,
        };
        let ts = libc::timespec {
            tv_sec: timeout.as_secs() as libc::time_t,
            tv_nsec: timeout.subsec_nanos() as libc::c_long,
        };
        // SAFETY: one live pollfd, a live timespec, no signal mask change.
        let n = unsafe { libc::ppoll(&mut p, 1, &ts, std::ptr::null()) };
        if n < 0 {
            let e = io::Error::last_os_error();
            return match e.kind() {
                io::ErrorKind::Interrupted => Ok(Readiness::Quiet),
                _ => Err(e),
            };
        }
        Ok(if p.revents & libc::POLLIN != 0 {
            Readiness::Ready
        } else if p.revents & (libc::POLLHUP | libc::POLLERR | libc::POLLNVAL) != 0 {
            Readiness::HungUp
        } else {
            Readiness::Quiet
        })
    }
}
