//! The host process's life on the adapter's side: started from the adapter's own executable
//! with [`HOST_ARG`], its end of the channel as descriptor [`CHANNEL_FD`], killed by the
//! kernel when the adapter's thread that started it ends (`PR_SET_PDEATHSIG`), with no core
//! dump; killed (SIGKILL) and reaped by the adapter when it fails or when the adapter is done.

use super::channel::Channel;
use super::host::{CHANNEL_FD, HOST_ARG};
use std::io::{self, Write};
use std::os::unix::process::CommandExt;
use std::path::Path;
use std::process::{Child, Command, ExitStatus, Stdio};
use std::time::Duration;

pub struct HostProcess {
    child: Child,
    pub channel: Channel,
    /// The host's CPU-time clock (all its threads).
    cpu_clock: libc::clockid_t,
    ended: Option<ExitStatus>,
}

impl HostProcess {
    /// Starts `exe` as the FMU host and writes `setup` (its JSON) to its standard input.
    pub fn spawn(exe: &Path, setup: &str) -> io::Result<HostProcess> {
        let (ours, theirs) = Channel::pair()?;
        let fd = theirs.raw();
        // SAFETY: getpid has no preconditions.
        let parent = unsafe { libc::getpid() };
        let mut cmd = Command::new(exe);
        cmd.arg(HOST_ARG)
            .stdin(Stdio::piped())
            // The adapter's standard output is the run report's: the FMU's prints go to stderr.
            .stdout(Stdio::from(io::stderr()))
            .stderr(Stdio::inherit());
        // SAFETY: between fork and exec only async-signal-safe calls (prctl, getppid,
        // setrlimit, dup2, fcntl, _exit), on no memory but the stack.
        unsafe {
            cmd.pre_exec(move || {
                if libc::prctl(libc::PR_SET_PDEATHSIG, libc::SIGKILL) != 0 {
                    return Err(io::Error::last_os_error());
                }
                // The adapter may have died before the prctl took effect.
                if libc::getppid() != parent {
                    libc::_exit(1);
                }
                let none = libc::rlimit {
                    rlim_cur: 0,
                    rlim_max: 0,
                };
                libc::setrlimit(libc::RLIMIT_CORE, &none);
                if fd == CHANNEL_FD {
                    // dup2 onto itself would keep close-on-exec.
                    if libc::fcntl(fd, libc::F_SETFD, 0) != 0 {
                        return Err(io::Error::last_os_error());
                    }
                } else if libc::dup2(fd, CHANNEL_FD) < 0 {
                    return Err(io::Error::last_os_error());
                }
                Ok(())
            });
        }
        let child = cmd.spawn()?;
        drop(theirs);
        let mut cpu_clock: libc::clockid_t = 0;
        // SAFETY: a live child's pid and a pointer to a live clockid_t.
        let r = unsafe { libc::clock_getcpuclockid(child.id() as libc::pid_t, &mut cpu_clock) };
        let mut host = HostProcess {
            child,
            channel: ours,
            cpu_clock,
            ended: None,
        };
        if r != 0 {
            host.kill();
            return Err(io::Error::from_raw_os_error(r));
        }
        // The pipe holds the setup (a few kB) whether or not the host reads it yet.
        let mut stdin = host.child.stdin.take().expect("stdin is piped");
        if let Err(e) = stdin.write_all(setup.as_bytes()) {
            host.kill();
            return Err(e);
        }
        Ok(host)
    }

    /// The host's CPU time, ns (one system call).
    pub fn cpu_time_ns(&self) -> u128 {
        let mut t = libc::timespec {
            tv_sec: 0,
            tv_nsec: 0,
        };
        // SAFETY: a clock id from clock_getcpuclockid and a pointer to a live timespec.
        unsafe { libc::clock_gettime(self.cpu_clock, &mut t) };
        t.tv_sec as u128 * 1_000_000_000 + t.tv_nsec as u128
    }

    pub fn id(&self) -> u32 {
        self.child.id()
    }

    /// SIGKILL (nothing the FMU does survives it) and a reap if it is already over.
    pub fn kill(&mut self) {
        if self.ended.is_none() {
            let _ = self.child.kill();
            self.ended = self.child.try_wait().ok().flatten();
        }
    }

    /// How the host ended, after its channel hung up: the kernel closes the descriptors just
    /// before the process becomes reapable, so this waits for that a bounded while (1 ms).
    pub fn ending(&mut self) -> String {
        for _ in 0..10 {
            if let Ok(Some(s)) = self.child.try_wait() {
                self.ended = Some(s);
                return s.to_string();
            }
            std::thread::sleep(Duration::from_micros(100));
        }
        "its status is not known yet".into()
    }
}

impl Drop for HostProcess {
    fn drop(&mut self) {
        self.kill();
        if self.ended.is_none() {
            // After SIGKILL the wait is the kernel's teardown, not the FMU's.
            let _ = self.child.wait();
        }
    }
}
