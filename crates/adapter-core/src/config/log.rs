//! `[log]`: the flight log's file and queue.

use super::error::{err, positive, FieldError};
use serde::{Deserialize, Serialize};
use std::path::PathBuf;

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum OnFull {
    /// Count and drop the record (never stall a real-time loop).
    Drop,
    /// Wait for the writer (lockstep: there is no deadline to miss).
    Wait,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct LogConfig {
    /// CSV file; none = no flight log.
    pub path: Option<PathBuf>,
    /// Records the queue holds (≈ 0.5 kB each).
    pub queue_capacity: usize,
    pub flush_interval_s: f64,
    /// Default: drop in real time, wait in lockstep.
    pub on_full: Option<OnFull>,
}

impl Default for LogConfig {
    fn default() -> Self {
        LogConfig {
            path: None,
            queue_capacity: 16384,
            flush_interval_s: 0.25,
            on_full: None,
        }
    }
}

impl LogConfig {
    pub(super) fn validate(&self) -> Result<(), FieldError> {
        if !(2..=MAX_QUEUE_CAPACITY).contains(&self.queue_capacity) {
            return err(
                "log.queue_capacity",
                format!(
                    "{} must be in 2..={MAX_QUEUE_CAPACITY} (records of ≈ 0.5 kB each)",
                    self.queue_capacity
                ),
            );
        }
        positive("log.flush_interval_s", self.flush_interval_s)
    }
}

/// Largest flight-log queue (records of ≈ 0.5 kB: ≈ 130 MB, 2 min at 2 kHz).
pub const MAX_QUEUE_CAPACITY: usize = 1 << 18;
