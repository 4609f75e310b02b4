//! `[delay]`: the link's round trip and the design delay; `[reference]`: the hold point.

use super::error::{err, positive, FieldError};
use serde::{Deserialize, Serialize};

/// The link's round trip, measured before arming and watched in flight (`crate::link_delay`).
/// With `controller.command_delay = "auto"` (the default in a file) the controller is designed
/// for what it measures.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct DelayConfig {
    /// The delay no round trip shows, s: the flight stack's output path and the ESCs' update.
    pub actuation_s: f64,
    /// Round-trip probes (MAVLink TIMESYNC) per second in flight (every period before).
    pub probe_hz: f64,
    /// The quantile of the wait's replies taken as the link's round trip.
    pub percentile: f64,
    /// Replies the wait must bring before an arm with `command_delay = "auto"`.
    pub min_replies: u32,
    /// In flight, this many replies in a row later than the design stands are a failsafe.
    pub late_replies_for_failsafe: u32,
}

impl Default for DelayConfig {
    fn default() -> Self {
        DelayConfig {
            actuation_s: 0.0,
            probe_hz: 50.0,
            percentile: 0.95,
            min_replies: 5,
            late_replies_for_failsafe: 5,
        }
    }
}

impl DelayConfig {
    pub(super) fn validate(&self, ts: f64) -> Result<(), FieldError> {
        if !(0.0..=1.0).contains(&self.actuation_s) {
            return err(
                "delay.actuation_s",
                format!("{} must be in [0, 1] s", self.actuation_s),
            );
        }
        positive("delay.probe_hz", self.probe_hz)?;
        if self.probe_hz * ts > 1.0 {
            return err(
                "delay.probe_hz",
                format!(
                    "{} Hz is faster than the loop ({} Hz)",
                    self.probe_hz,
                    1.0 / ts
                ),
            );
        }
        if !(self.percentile > 0.0 && self.percentile <= 1.0) {
            return err(
                "delay.percentile",
                format!("{} must be in (0, 1]", self.percentile),
            );
        }
        let window = crate::link_delay::WINDOW as u32;
        if !(1..=window).contains(&self.min_replies) {
            return err("delay.min_replies", format!("must be in 1..={window}"));
        }
        if self.late_replies_for_failsafe == 0 {
            return err("delay.late_replies_for_failsafe", "must be ≥ 1");
        }
        Ok(())
    }
}

/// Setpoint used when `controller.reference = "inputs"`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct HoldReference {
    pub x: f64,
    pub y: f64,
    pub z: f64,
    pub psi: f64,
}

impl Default for HoldReference {
    fn default() -> Self {
        HoldReference {
            x: -0.5,
            y: -0.5,
            z: 0.45,
            psi: 0.0,
        }
    }
}
