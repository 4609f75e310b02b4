//! PX4's frames to the core's and PWM to ActuatorMotors. The frame algebra is the adapter's
//! ([`vehicle_mavlink::protocol::frames`]): world NED ↔ core z-up by a rotation of π about x, body FRD ↔ the
//! core's body axes likewise.

use crate::msgs::{
    VehicleOdometry, NUM_CONTROLS, POSE_FRAME_FRD, POSE_FRAME_NED, VELOCITY_FRAME_BODY_FRD,
    VELOCITY_FRAME_FRD, VELOCITY_FRAME_NED,
};
use mac_adapter_core::motors::{MotorConfig, MotorLayout, OutputRange};
use mixing_adaptive::Measurements;
use vehicle_mavlink::protocol::frames::{body_to_euler_rates, flip_quat, quat_to_euler, rotate};

/// Why an odometry sample cannot be used.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Unsupported {
    PoseFrame(u8),
    VelocityFrame(u8),
}

/// VehicleOdometry → core measurement. Pose must be NED or FRD (FRD: a world frame with a fixed
/// heading offset; the hold point and the square then share that heading); velocity in the
/// world frame or body FRD. NaN passes through: the caller checks before control.
pub fn from_odometry(o: &VehicleOdometry) -> Result<Measurements, Unsupported> {
    if o.pose_frame != POSE_FRAME_NED && o.pose_frame != POSE_FRAME_FRD {
        return Err(Unsupported::PoseFrame(o.pose_frame));
    }
    let q_wire = o.q.map(f64::from);
    let v = o.velocity.map(f64::from);
    let v_world = match o.velocity_frame {
        VELOCITY_FRAME_NED | VELOCITY_FRAME_FRD => v,
        VELOCITY_FRAME_BODY_FRD => rotate(q_wire, v),
        other => return Err(Unsupported::VelocityFrame(other)),
    };
    let (theta, phi, psi) = quat_to_euler(flip_quat(q_wire));
    let w = o.angular_velocity.map(f64::from);
    let [theta_dot, phi_dot, psi_dot] = body_to_euler_rates(theta, phi, [w[0], -w[1], -w[2]]);
    let p = o.position.map(f64::from);
    Ok(Measurements {
        x: p[0],
        y: -p[1],
        z: -p[2],
        vx: v_world[0],
        vy: -v_world[1],
        vz: -v_world[2],
        theta,
        phi,
        psi,
        theta_dot,
        phi_dot,
        psi_dot,
    })
}

/// The adapter's motor mapping as PX4 needs it: only the layout is ours to choose. PX4 takes
/// ActuatorMotors.control as relative thrust in [0, 1] and does the rest itself: it applies
/// its own thrust curve (THR_MDL_FAC) and maps 0..1 onto the output's minimum (the idle spin)
/// and maximum (`FunctionMotors::updateValues` in PX4's mixer module). Applying a curve or an
/// idle here as well would apply it twice.
pub fn px4_motors(layout: MotorLayout) -> MotorConfig {
    MotorConfig {
        layout,
        thrust_model_factor: 0.0,
        idle: 0.0,
        range: OutputRange::Unit,
    }
}

/// Hover thrust fractions outside this range mean K is not the rotor's full thrust: PX4 would
/// get near-idle (or near-full) commands for hover. Multirotors are built to hover at 20–70 %.
pub const PLAUSIBLE_HOVER: std::ops::RangeInclusive<f64> = 0.1..=0.8;

/// A warning when the controller's vehicle hovers at an implausible fraction of full thrust:
/// PX4 takes u as relative thrust, so `controller.vehicle.k_thrust` must be the rotor's maximum
/// thrust (N). The paper's Qball-X4 (K = 120 N) hovers at u = 0.029.
pub fn implausible_hover(hover_u: f64) -> Option<String> {
    (!PLAUSIBLE_HOVER.contains(&hover_u)).then(|| {
        format!(
            "hover needs u = {hover_u:.3} of each rotor's full thrust (m g / (4 K)); PX4 takes u as relative thrust, so controller.vehicle.k_thrust must be the rotor's maximum thrust in N (hover is usually {:.1}–{:.1})",
            PLAUSIBLE_HOVER.start(),
            PLAUSIBLE_HOVER.end()
        )
    })
}

/// PWM u1..u4 (each rotor's thrust as a fraction of K) → ActuatorMotors.control: the
/// airframe's motors 1..4 at controls 0..3 ([`MotorConfig::to_target`] with [`px4_motors`]),
/// every other control NaN (unused). Motors-off is NaN everywhere: PX4 stops a motor on NaN.
pub fn to_controls(pwm: &[f64; 4], armed: bool, motors: &MotorConfig) -> [f32; NUM_CONTROLS] {
    let mut c = [f32::NAN; NUM_CONTROLS];
    if armed {
        for (c, t) in c.iter_mut().zip(motors.to_target(pwm, true)) {
            *c = t as f32;
        }
    }
    c
}

#[cfg(test)]
mod tests {
    use super::*;
    use mavlink::dialects::common::MavFrame;
    use vehicle_mavlink::protocol::frames::to_odometry;

    fn sample() -> Measurements {
        Measurements {
            x: 0.31,
            y: -0.42,
            z: 0.45,
            vx: 0.2,
            vy: -0.1,
            vz: 0.05,
            theta: 0.12,
            phi: -0.08,
            psi: 0.7,
            theta_dot: 0.3,
            phi_dot: -0.2,
            psi_dot: 0.1,
        }
    }

    /// The MAVLink ODOMETRY (LOCAL_NED, BODY_FRD) of the same state, field for field.
    fn px4_odometry(m: &Measurements) -> VehicleOdometry {
        let o = to_odometry(m, 5);
        assert_eq!(o.child_frame_id, MavFrame::MAV_FRAME_BODY_FRD);
        VehicleOdometry {
            timestamp_sample: o.time_usec,
            pose_frame: POSE_FRAME_NED,
            position: [o.x, o.y, o.z],
            q: o.q,
            velocity_frame: VELOCITY_FRAME_BODY_FRD,
            velocity: [o.vx, o.vy, o.vz],
            angular_velocity: [o.rollspeed, o.pitchspeed, o.yawspeed],
            ..Default::default()
        }
    }

    fn close(a: &Measurements, b: &Measurements) {
        for (i, (x, y)) in a.to_array().iter().zip(b.to_array()).enumerate() {
            assert!(
                (x - y).abs() < 1e-6,
                "{}: {x} vs {y}",
                Measurements::NAMES[i]
            );
        }
    }

    #[test]
    fn body_velocity_odometry_round_trips() {
        let m = sample();
        close(&from_odometry(&px4_odometry(&m)).unwrap(), &m);
    }

    #[test]
    fn world_velocity_odometry_gives_the_same_state() {
        let m = sample();
        let mut o = px4_odometry(&m);
        o.velocity = [m.vx as f32, -m.vy as f32, -m.vz as f32];
        o.velocity_frame = VELOCITY_FRAME_NED;
        close(&from_odometry(&o).unwrap(), &m);
    }

    #[test]
    fn ned_position_is_z_down_and_y_mirrored() {
        let o = VehicleOdometry {
            pose_frame: POSE_FRAME_NED,
            position: [1.0, 2.0, -3.0],
            q: [1.0, 0.0, 0.0, 0.0],
            velocity_frame: VELOCITY_FRAME_NED,
            ..Default::default()
        };
        let m = from_odometry(&o).unwrap();
        assert_eq!((m.x, m.y, m.z), (1.0, -2.0, 3.0));
    }

    #[test]
    fn unknown_frames_are_refused() {
        let mut o = px4_odometry(&sample());
        o.pose_frame = 0;
        assert_eq!(from_odometry(&o), Err(Unsupported::PoseFrame(0)));
        let mut o = px4_odometry(&sample());
        o.velocity_frame = 0;
        assert_eq!(from_odometry(&o), Err(Unsupported::VelocityFrame(0)));
    }

    #[test]
    fn controls_follow_the_airframe_layout_and_nan_means_off() {
        let u = [0.1, 0.2, 0.3, 0.4];
        let paper = to_controls(&u, true, &px4_motors(MotorLayout::Paper));
        assert_eq!(&paper[..4], &[0.1, 0.2, 0.3, 0.4]);
        // PX4 quad +: motor 1 right (u4), 2 left (u3), 3 front (u2), 4 rear (u1).
        let plus = to_controls(&u, true, &px4_motors(MotorLayout::Px4QuadPlus));
        assert_eq!(&plus[..4], &[0.4, 0.3, 0.2, 0.1]);
        assert!(plus[4..].iter().all(|x| x.is_nan()));
        let off = to_controls(&u, false, &px4_motors(MotorLayout::Px4QuadPlus));
        assert!(off.iter().all(|x| x.is_nan()));
    }

    #[test]
    fn the_papers_thrust_constant_is_flagged_for_px4() {
        let paper = mixing_adaptive::VehicleParams::default();
        let w = implausible_hover(paper.hover_pwm()).expect("Qball-X4 hovers at 0.029");
        assert!(w.contains("u = 0.029") && w.contains("k_thrust"), "{w}");
        assert_eq!(implausible_hover(0.45), None);
    }

    #[test]
    fn controls_are_relative_thrust_without_curve_or_idle() {
        // Hover on the paper's vehicle is u = m g / (4 K); PX4 gets exactly that, in [0, 1]:
        // no second thrust curve, no idle offset, a saturating command clamped to 1.
        let x = px4_motors(MotorLayout::Px4QuadX);
        let hover = to_controls(&[0.3; 4], true, &x);
        assert!(
            hover[..4].iter().all(|c| (c - 0.3).abs() < 1e-7),
            "{hover:?}"
        );
        let full = to_controls(&[1.5, 1.5, 1.5, 1.5], true, &x);
        assert_eq!(&full[..4], &[1.0; 4]);
        let zero = to_controls(&[0.0; 4], true, &x);
        assert_eq!(&zero[..4], &[0.0; 4]);
    }
}
