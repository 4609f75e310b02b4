//! `[safety]` (arming, staleness, failsafe, recovery) and `[envelope]`.

use super::error::{err, non_negative, positive, FieldError};
use mixing_adaptive::ControllerConfig;
use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FailsafeAction {
    /// Motors to zero at once and disarm.
    Cut,
    /// Land: closed-loop on altitude at `descend_rate_mps` while the state is valid; open-loop
    /// equal PWM (a duration planned from the last known altitude) once it is lost; then cut.
    Descend,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Recovery {
    /// A failsafe lasts until the adapter is restarted.
    Latch,
    /// Control resumes once the stream is healthy again for `recover_after_healthy_s`
    /// (after a cut, through the arming sequence again).
    Resume,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SafetyConfig {
    /// Arm only after the stream has been healthy this long, s.
    pub arm_after_healthy_s: f64,
    /// The stream is stale when no new valid sample came for more than this many periods.
    pub stale_after_periods: u32,
    pub failsafe: FailsafeAction,
    /// Closed-loop descent: the altitude reference falls at this rate, m/s.
    pub descend_rate_mps: f64,
    /// Altitude of the ground in the core frame (z up), m.
    pub ground_z: f64,
    /// Closed-loop descent: landed (motors cut) within this height of the ground at rest, m.
    pub landed_height_m: f64,
    /// Open-loop descent (state lost): PWM fraction of hover while speeding up to
    /// `descend_rate_mps`; then hover PWM until the last known altitude is covered; then cut.
    pub descend_pwm_fraction: f64,
    pub recovery: Recovery,
    pub recover_after_healthy_s: f64,
    /// Re-send the arm request this often until the vehicle confirms, s.
    pub arm_retry_s: f64,
    /// Arm requests before giving up (then motors stay off until an operator re-arms).
    pub arm_max_attempts: u32,
}

impl Default for SafetyConfig {
    fn default() -> Self {
        SafetyConfig {
            arm_after_healthy_s: 0.5,
            stale_after_periods: 20,
            failsafe: FailsafeAction::Descend,
            descend_rate_mps: 0.5,
            ground_z: 0.0,
            landed_height_m: 0.05,
            descend_pwm_fraction: 0.95,
            recovery: Recovery::Latch,
            recover_after_healthy_s: 0.5,
            arm_retry_s: 0.2,
            arm_max_attempts: 10,
        }
    }
}

impl SafetyConfig {
    /// `controller`: the open-loop descent's PWM is a fraction of its hover PWM.
    pub(super) fn validate(&self, controller: &ControllerConfig) -> Result<(), FieldError> {
        non_negative("safety.arm_after_healthy_s", self.arm_after_healthy_s)?;
        if self.stale_after_periods == 0 {
            return err("safety.stale_after_periods", "must be ≥ 1");
        }
        let fraction = self.descend_pwm_fraction;
        non_negative("safety.descend_pwm_fraction", fraction)?;
        if fraction * controller.vehicle.hover_pwm() > controller.pwm_max {
            return err(
                "safety.descend_pwm_fraction",
                format!("{fraction} × hover PWM exceeds pwm_max"),
            );
        }
        if fraction >= 1.0 {
            return err(
                "safety.descend_pwm_fraction",
                format!("{fraction} must be < 1 (below hover, or it would not descend)"),
            );
        }
        positive("safety.descend_rate_mps", self.descend_rate_mps)?;
        if !self.ground_z.is_finite() {
            return err("safety.ground_z", "must be finite");
        }
        non_negative("safety.landed_height_m", self.landed_height_m)?;
        non_negative(
            "safety.recover_after_healthy_s",
            self.recover_after_healthy_s,
        )?;
        positive("safety.arm_retry_s", self.arm_retry_s)?;
        if self.arm_max_attempts == 0 {
            return err("safety.arm_max_attempts", "must be ≥ 1");
        }
        Ok(())
    }
}

/// The flight envelope: a sample outside it never reaches the controller, and in flight it
/// starts the failsafe (a tilt beyond `max_tilt_rad` cuts the motors: equal thrust would drive
/// a tipped-over vehicle into the ground).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct EnvelopeConfig {
    pub enabled: bool,
    /// Position box in the core frame (x north, y west, z up), [min, max] m.
    pub x: [f64; 2],
    pub y: [f64; 2],
    pub z: [f64; 2],
    /// |θ| and |φ| limit, rad.
    pub max_tilt_rad: f64,
    /// Limit on each velocity component, m/s.
    pub max_speed_mps: f64,
    /// Limit on each Euler-angle rate, rad/s.
    pub max_rate_rad_s: f64,
}

impl Default for EnvelopeConfig {
    fn default() -> Self {
        EnvelopeConfig {
            enabled: true,
            x: [-10.0, 10.0],
            y: [-10.0, 10.0],
            z: [-1.0, 20.0],
            max_tilt_rad: 0.8,
            max_speed_mps: 5.0,
            max_rate_rad_s: 8.0,
        }
    }
}

impl EnvelopeConfig {
    pub(super) fn validate(&self) -> Result<(), FieldError> {
        for (name, [lo, hi]) in [
            ("envelope.x", self.x),
            ("envelope.y", self.y),
            ("envelope.z", self.z),
        ] {
            if !(lo.is_finite() && hi.is_finite() && lo < hi) {
                return err(name, format!("[{lo}, {hi}] must be finite with min < max"));
            }
        }
        positive("envelope.max_tilt_rad", self.max_tilt_rad)?;
        positive("envelope.max_speed_mps", self.max_speed_mps)?;
        positive("envelope.max_rate_rad_s", self.max_rate_rad_s)
    }
}
