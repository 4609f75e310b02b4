//! Monotonic time, absolute-deadline sleeps and the real-time requests (SCHED_FIFO, mlockall,
//! CPU pinning). Absolute deadlines (TIMER_ABSTIME) keep the period exact: a late wake-up does
//! not push every later deadline back.

use std::io;

/// Nanoseconds on CLOCK_MONOTONIC.
// time_t / c_long are i64 here but not on every target.
#[allow(clippy::unnecessary_cast)]
pub fn now_ns() -> i64 {
    let mut ts = libc::timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: `ts` is a valid out-pointer; CLOCK_MONOTONIC always exists on Linux.
    unsafe { libc::clock_gettime(libc::CLOCK_MONOTONIC, &mut ts) };
    ts.tv_sec as i64 * 1_000_000_000 + ts.tv_nsec as i64
}

/// Sleeps until the monotonic clock reads `deadline_ns` (returns at once if it has passed).
pub fn sleep_until(deadline_ns: i64) {
    let ts = libc::timespec {
        tv_sec: (deadline_ns / 1_000_000_000) as libc::time_t,
        tv_nsec: (deadline_ns % 1_000_000_000) as libc::c_long,
    };
    loop {
        // SAFETY: `ts` is a valid timespec; the remainder pointer may be null with TIMER_ABSTIME.
        let rc = unsafe {
            libc::clock_nanosleep(
                libc::CLOCK_MONOTONIC,
                libc::TIMER_ABSTIME,
                &ts,
                std::ptr::null_mut(),
            )
        };
        // EINTR (a signal): sleep again towards the same absolute deadline.
        if rc != libc::EINTR {
            break;
        }
    }
}

/// What the real-time requests achieved, for the start-up message and the report.
#[derive(Debug, Clone, PartialEq)]
pub struct RealtimeStatus {
    pub fifo: Result<i32, String>,
    pub mlock: Result<(), String>,
    pub cpu: Result<Option<usize>, String>,
}

#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct RealtimeRequest {
    pub fifo_priority: i32,
    pub lock_memory: bool,
    pub cpu: Option<usize>,
}

impl std::fmt::Display for RealtimeStatus {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match &self.fifo {
            Ok(0) => write!(f, "SCHED_FIFO not requested")?,
            Ok(p) => write!(f, "SCHED_FIFO priority {p}")?,
            Err(e) => write!(f, "SCHED_FIFO refused ({e}); running SCHED_OTHER")?,
        }
        match &self.mlock {
            Ok(()) => write!(f, ", memory locked")?,
            Err(e) => write!(f, ", mlockall refused ({e})")?,
        }
        match &self.cpu {
            Ok(Some(c)) => write!(f, ", pinned to CPU {c}"),
            Ok(None) => Ok(()),
            Err(e) => write!(f, ", CPU pinning refused ({e})"),
        }
    }
}

/// Applies the requests to the calling thread; each may be refused (no privilege, container).
/// The timer slack is always cut to 1 ns: the default 50 µs would be a tenth of a period.
pub fn enter_realtime(req: &RealtimeRequest) -> RealtimeStatus {
    // SAFETY: PR_SET_TIMERSLACK takes one integer argument.
    unsafe { libc::prctl(libc::PR_SET_TIMERSLACK, 1 as libc::c_ulong) };
    let fifo = if req.fifo_priority > 0 {
        let param = libc::sched_param {
            sched_priority: req.fifo_priority,
        };
        // SAFETY: pid 0 = the calling thread; `param` is valid.
        let rc = unsafe { libc::sched_setscheduler(0, libc::SCHED_FIFO, &param) };
        if rc == 0 {
            Ok(req.fifo_priority)
        } else {
            Err(io::Error::last_os_error().to_string())
        }
    } else {
        Ok(0)
    };
    let mlock = if req.lock_memory {
        // SAFETY: plain syscall with flag arguments.
        let rc = unsafe { libc::mlockall(libc::MCL_CURRENT | libc::MCL_FUTURE) };
        if rc == 0 {
            Ok(())
        } else {
            Err(io::Error::last_os_error().to_string())
        }
    } else {
        Err("not requested".into())
    };
    let cpu = match req.cpu {
        None => Ok(None),
        Some(c) => {
            // SAFETY: cpu_set_t is plain data; CPU_SET bounds-checks against its size.
            unsafe {
                let mut set: libc::cpu_set_t = std::mem::zeroed();
                libc::CPU_SET(c, &mut set);
                if libc::sched_setaffinity(0, std::mem::size_of::<libc::cpu_set_t>(), &set) == 0 {
                    Ok(Some(c))
                } else {
                    Err(io::Error::last_os_error().to_string())
                }
            }
        }
    };
    RealtimeStatus { fifo, mlock, cpu }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn absolute_sleep_reaches_its_deadline() {
        let t0 = now_ns();
        let deadline = t0 + 2_000_000;
        sleep_until(deadline);
        assert!(now_ns() >= deadline);
        // A deadline in the past returns at once.
        let t1 = now_ns();
        sleep_until(t0);
        assert!(now_ns() - t1 < 50_000_000);
    }
}
