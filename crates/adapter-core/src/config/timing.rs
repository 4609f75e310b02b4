//! `[loop]` (how the loop is clocked and how long it runs) and `[realtime]`.

use super::error::{err, positive, FieldError};
use serde::{Deserialize, Serialize};

/// How the loop is clocked.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Clocking {
    /// Fixed rate, absolute deadlines on the monotonic clock.
    #[default]
    Realtime,
    /// One period per vehicle sample, as fast as the vehicle goes.
    Lockstep,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct LoopConfig {
    pub mode: Clocking,
    /// Optional; if given it must equal 1 / controller.sample_period.
    pub rate_hz: Option<f64>,
    /// Stop after this much flight (controller time since arming), s; none = until a signal.
    pub flight_s: Option<f64>,
    /// Stop after this much loop time in any state, s (a bound for unattended runs).
    pub max_run_s: Option<f64>,
    /// Lockstep: wall time to wait for the next sample before the stream counts as stale.
    pub lockstep_timeout_s: f64,
}

impl Default for LoopConfig {
    fn default() -> Self {
        LoopConfig {
            mode: Clocking::Realtime,
            rate_hz: None,
            flight_s: None,
            max_run_s: None,
            lockstep_timeout_s: 0.2,
        }
    }
}

impl LoopConfig {
    pub(super) fn validate(&self, ts: f64) -> Result<(), FieldError> {
        if let Some(rate) = self.rate_hz {
            positive("loop.rate_hz", rate)?;
            if (rate * ts - 1.0).abs() > 1e-9 {
                return err(
                    "loop.rate_hz",
                    format!(
                        "{rate} Hz does not match controller.sample_period = {ts} s ({} Hz)",
                        1.0 / ts
                    ),
                );
            }
        }
        if let Some(d) = self.flight_s {
            positive("loop.flight_s", d)?;
        }
        if let Some(d) = self.max_run_s {
            positive("loop.max_run_s", d)?;
        }
        positive("loop.lockstep_timeout_s", self.lockstep_timeout_s)
    }
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RealtimeConfig {
    /// SCHED_FIFO priority for the control thread (1–99); 0 = do not ask.
    pub fifo_priority: i32,
    /// mlockall(MCL_CURRENT | MCL_FUTURE) so page faults do not hit the loop.
    pub lock_memory: bool,
    /// Pin the control thread to this CPU.
    pub cpu: Option<usize>,
}

impl Default for RealtimeConfig {
    fn default() -> Self {
        RealtimeConfig {
            fifo_priority: 80,
            lock_memory: true,
            cpu: None,
        }
    }
}

impl RealtimeConfig {
    pub(super) fn validate(&self) -> Result<(), FieldError> {
        if !(0..=99).contains(&self.fifo_priority) {
            return err(
                "realtime.fifo_priority",
                "must be in 0..=99 (0 = do not ask)",
            );
        }
        Ok(())
    }
}
