//! From the paper's four rotor commands to the target's motor outputs, and back (for the
//! simulated vehicle that plays the target).
//!
//! The paper's "+" layout (eq. 2 and 5; core frame x fore, y port, z up): u1 aft and u2 fore
//! (pitch, θ̈ ∝ T1 − T2), u3 port and u4 starboard (roll, φ̈ ∝ T3 − T4), u1/u2 clockwise and
//! u3/u4 counter-clockwise seen from above (ψ̈ ∝ T1 + T2 − T3 − T4). Each u is the rotor's
//! steady thrust as a fraction of K (T = K·u).
//!
//! Per motor, four steps: (1) the layout gives each target motor its thrust fraction t;
//! (2) the thrust curve gives the normalised command c with t = f·c² + (1 − f)·c (PX4's
//! THR_MDL_FAC = f; f = 0 is the paper's linear T = K·u); (3) idle: c' = idle + (1 − idle)·c, so
//! an armed motor never stops; (4) the range: [0, 1] as is, or [−1, 1] as 2c' − 1. A motors-off
//! command is the range's minimum (no idle). The defaults (paper layout, f = 0, idle 0, [0, 1])
//! send u unchanged.

use mixing_adaptive::control::pwm::{mix, unmix};
// The core's field error, which the configuration calls `FieldError`: taken from the core so
// that the motor mapping does not import the configuration that holds it.
use mixing_adaptive::ConfigError;
use serde::{Deserialize, Serialize};

/// The order (and geometry) of the target's motors.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum MotorLayout {
    /// Outputs 1..4 = u1..u4 (the Qball-X4 and the simulated vehicle).
    #[default]
    Paper,
    /// PX4 quad "+" (geometry quad_plus.toml): 1 right, 2 left, 3 front, 4 rear
    /// (1, 2 counter-clockwise; 3, 4 clockwise) = u4, u3, u2, u1.
    Px4QuadPlus,
    /// PX4 quad "X" (geometry quad_x.toml): 1 front-right, 2 rear-left (counter-clockwise),
    /// 3 front-left, 4 rear-right (clockwise), arms at 45° of the same length l: the paper's
    /// virtual inputs re-mixed so each axis gets the same torque as on the "+" frame.
    Px4QuadX,
}

/// The target's command range.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum OutputRange {
    /// [0, 1] (HIL_ACTUATOR_CONTROLS as PX4 sends motors, PX4 actuator_motors).
    #[default]
    Unit,
    /// [−1, 1] (the MAVLink HIL_ACTUATOR_CONTROLS description).
    Symmetric,
}

#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct MotorConfig {
    pub layout: MotorLayout,
    /// f of the thrust curve t = f·c² + (1 − f)·c, in [0, 1] (PX4's THR_MDL_FAC).
    pub thrust_model_factor: f64,
    /// Normalised command of an armed motor at zero thrust, in [0, 1).
    pub idle: f64,
    pub range: OutputRange,
}

const S: f64 = std::f64::consts::FRAC_1_SQRT_2;

impl MotorConfig {
    pub fn validate(&self, prefix: &str) -> Result<(), ConfigError> {
        let bad = |field: &str, message: String| {
            Err(ConfigError {
                field: format!("{prefix}.{field}"),
                message,
            })
        };
        let f = self.thrust_model_factor;
        if !(0.0..=1.0).contains(&f) {
            return bad("thrust_model_factor", format!("{f} must be in [0, 1]"));
        }
        if !(0.0..1.0).contains(&self.idle) {
            return bad("idle", format!("{} must be in [0, 1)", self.idle));
        }
        Ok(())
    }

    /// Target outputs 1..4 for the paper's u1..u4 (`armed` false: motors off).
    pub fn to_target(&self, u: &[f64; 4], armed: bool) -> [f64; 4] {
        if !armed {
            return [self.range_min(); 4];
        }
        self.layout_thrusts(u).map(|t| {
            let c = self.command_for(t.clamp(0.0, 1.0));
            let c = self.idle + (1.0 - self.idle) * c;
            match self.range {
                OutputRange::Unit => c,
                OutputRange::Symmetric => 2.0 * c - 1.0,
            }
        })
    }

    /// The paper's u1..u4 that target outputs 1..4 stand for (the inverse of
    /// [`MotorConfig::to_target`] within the range; zeros when not armed).
    pub fn from_target(&self, out: &[f64; 4], armed: bool) -> [f64; 4] {
        if !armed {
            return [0.0; 4];
        }
        let t = out.map(|o| {
            let c = match self.range {
                OutputRange::Unit => o,
                OutputRange::Symmetric => 0.5 * (o + 1.0),
            };
            let c = ((c - self.idle) / (1.0 - self.idle)).max(0.0);
            let f = self.thrust_model_factor;
            f * c * c + (1.0 - f) * c
        });
        self.paper_commands(&t)
    }

    fn range_min(&self) -> f64 {
        match self.range {
            OutputRange::Unit => 0.0,
            OutputRange::Symmetric => -1.0,
        }
    }

    /// Step 2 inverted: the command c in [0, 1] that gives thrust fraction t.
    fn command_for(&self, t: f64) -> f64 {
        let f = self.thrust_model_factor;
        if f == 0.0 {
            return t;
        }
        let b = 1.0 - f;
        (-b + (b * b + 4.0 * f * t).sqrt()) / (2.0 * f)
    }

    /// Step 1: the thrust fraction of each target motor.
    fn layout_thrusts(&self, u: &[f64; 4]) -> [f64; 4] {
        match self.layout {
            MotorLayout::Paper => *u,
            MotorLayout::Px4QuadPlus => [u[3], u[2], u[1], u[0]],
            MotorLayout::Px4QuadX => {
                let (th, ph, z, ps) = unmix(u);
                [
                    z - S * th - S * ph - ps,
                    z + S * th + S * ph - ps,
                    z - S * th + S * ph + ps,
                    z + S * th - S * ph + ps,
                ]
            }
        }
    }

    /// Step 1 inverted.
    fn paper_commands(&self, t: &[f64; 4]) -> [f64; 4] {
        match self.layout {
            MotorLayout::Paper => *t,
            MotorLayout::Px4QuadPlus => [t[3], t[2], t[1], t[0]],
            MotorLayout::Px4QuadX => {
                let z = 0.25 * (t[0] + t[1] + t[2] + t[3]);
                let ps = 0.25 * (t[2] + t[3] - t[0] - t[1]);
                let th = (t[1] + t[3] - t[0] - t[2]) / (4.0 * S);
                let ph = (t[1] + t[2] - t[0] - t[3]) / (4.0 * S);
                mix(th, ph, z, ps)
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: [f64; 4], b: [f64; 4]) -> bool {
        a.iter().zip(b).all(|(x, y)| (x - y).abs() < 1e-12)
    }

    fn cfg(layout: MotorLayout) -> MotorConfig {
        MotorConfig {
            layout,
            ..MotorConfig::default()
        }
    }

    #[test]
    fn the_default_sends_u_unchanged_and_zero_when_off() {
        let m = MotorConfig::default();
        let u = [0.1, 0.2, 0.3, 0.4];
        assert_eq!(m.to_target(&u, true), u);
        assert_eq!(m.to_target(&u, false), [0.0; 4]);
    }

    #[test]
    fn px4_quad_plus_order_is_right_left_front_rear() {
        // u1 aft, u2 fore, u3 port (left), u4 starboard (right).
        let m = cfg(MotorLayout::Px4QuadPlus);
        assert_eq!(
            m.to_target(&[0.1, 0.2, 0.3, 0.4], true),
            [0.4, 0.3, 0.2, 0.1]
        );
    }

    #[test]
    fn px4_quad_x_splits_a_pitch_command_over_the_fore_and_aft_pairs() {
        // uθ = 0.02 at uz = 0.3: u = (0.32, 0.28, 0.30, 0.30). On the X frame the two rear
        // motors (2, 4) get +0.02/√2 = +0.0141421356 and the two front ones (1, 3) −0.0141421356.
        let m = cfg(MotorLayout::Px4QuadX);
        let out = m.to_target(&[0.32, 0.28, 0.30, 0.30], true);
        let d = 0.014_142_135_623_730_95;
        assert!(close(out, [0.3 - d, 0.3 + d, 0.3 - d, 0.3 + d]), "{out:?}");
        // A yaw command (u1, u2 clockwise up): the clockwise motors 3, 4 up, 1, 2 down.
        let out = m.to_target(&[0.31, 0.31, 0.29, 0.29], true);
        assert!(close(out, [0.29, 0.29, 0.31, 0.31]), "{out:?}");
        // A roll command (u3 port up): the left motors 2, 3 up by 0.01/√2.
        let out = m.to_target(&[0.30, 0.30, 0.31, 0.29], true);
        let d = 0.007_071_067_811_865_475;
        assert!(close(out, [0.3 - d, 0.3 + d, 0.3 + d, 0.3 - d]), "{out:?}");
    }

    #[test]
    fn thrust_curve_idle_and_range() {
        // f = 0.5, t = 0.3: 0.5c² + 0.5c = 0.3 → c = −0.5 + √0.85 = 0.4219544457.
        let m = MotorConfig {
            thrust_model_factor: 0.5,
            ..MotorConfig::default()
        };
        let c = m.to_target(&[0.3; 4], true)[0];
        assert!((c - 0.421_954_445_729_288_7).abs() < 1e-12, "{c}");
        // idle 0.1 on [−1, 1]: zero thrust → 2·0.1 − 1 = −0.8; full → 1; off → −1.
        let m = MotorConfig {
            idle: 0.1,
            range: OutputRange::Symmetric,
            ..MotorConfig::default()
        };
        assert!(close(
            m.to_target(&[0.0, 1.0, 0.5, 0.0], true),
            [-0.8, 1.0, 0.1, -0.8]
        ));
        assert_eq!(m.to_target(&[0.5; 4], false), [-1.0; 4]);
    }

    #[test]
    fn from_target_inverts_to_target() {
        let u = [0.32, 0.27, 0.31, 0.29];
        for layout in [
            MotorLayout::Paper,
            MotorLayout::Px4QuadPlus,
            MotorLayout::Px4QuadX,
        ] {
            let m = MotorConfig {
                layout,
                thrust_model_factor: 0.3,
                idle: 0.05,
                range: OutputRange::Symmetric,
            };
            let back = m.from_target(&m.to_target(&u, true), true);
            assert!(close(back, u), "{layout:?}: {back:?}");
            assert_eq!(m.from_target(&m.to_target(&u, false), false), [0.0; 4]);
        }
    }

    #[test]
    fn out_of_range_settings_are_refused_by_name() {
        let m = MotorConfig {
            idle: 1.0,
            ..MotorConfig::default()
        };
        assert_eq!(
            m.validate("vehicle.motors").unwrap_err().field,
            "vehicle.motors.idle"
        );
        let m = MotorConfig {
            thrust_model_factor: -0.1,
            ..MotorConfig::default()
        };
        assert_eq!(
            m.validate("vehicle.motors").unwrap_err().field,
            "vehicle.motors.thrust_model_factor"
        );
    }
}
