//! Physical parameters of the Qball-X4 (paper section IV), shared by controller and plant.

use crate::error::ConfigError;
use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct VehicleParams {
    /// Pitch inertia (eq. 2 pairs θ with Jx), kg m².
    pub jx: f64,
    /// Roll inertia, kg m².
    pub jy: f64,
    /// Yaw inertia, kg m².
    pub jz: f64,
    /// Actuator gain K, N per unit PWM.
    pub k_thrust: f64,
    /// Thrust-to-moment gain Kψ, N m per N.
    pub k_yaw: f64,
    /// Actuator bandwidth w, rad/s.
    pub w: f64,
    /// Arm length l, m.
    pub l: f64,
    /// Mass m, kg.
    pub m: f64,
    /// Gravity g, m/s².
    pub g: f64,
}

impl Default for VehicleParams {
    fn default() -> Self {
        VehicleParams {
            jx: 0.03,
            jy: 0.03,
            jz: 0.04,
            k_thrust: 120.0,
            k_yaw: 4.0,
            w: 15.0,
            l: 0.2,
            m: 1.4,
            g: 9.81,
        }
    }
}

impl VehicleParams {
    /// σ / α for pitch and roll: σ = 2Kl/J = 2Kl·α.
    pub fn sigma_per_alpha(&self) -> f64 {
        2.0 * self.k_thrust * self.l
    }

    pub fn sigma_altitude(&self) -> f64 {
        4.0 * self.k_thrust / self.m
    }

    pub fn sigma_yaw(&self) -> f64 {
        4.0 * self.k_thrust * self.k_yaw / self.jz
    }

    /// Per-rotor PWM that holds hover: K u = m g / 4.
    pub fn hover_pwm(&self) -> f64 {
        self.m * self.g / (4.0 * self.k_thrust)
    }

    /// Every parameter must lie in its physical range (`crate::limits`); `prefix` names the
    /// struct in errors.
    pub fn validate(&self, prefix: &str) -> Result<(), ConfigError> {
        use crate::limits::*;
        let fields = [
            ("jx", self.jx, INERTIA),
            ("jy", self.jy, INERTIA),
            ("jz", self.jz, INERTIA),
            ("k_thrust", self.k_thrust, THRUST_GAIN),
            ("k_yaw", self.k_yaw, YAW_GAIN),
            ("w", self.w, BANDWIDTH),
            ("l", self.l, ARM_LENGTH),
            ("m", self.m, MASS),
            ("g", self.g, GRAVITY),
        ];
        for (name, v, range) in fields {
            range.check(&format!("{prefix}.{name}"), v)?;
        }
        Ok(())
    }
}
