//! PX4's frames to the core's and PWM to ActuatorMotors. The frame algebra is the adapter's
//! ([`mac_adapter::frames`]): world NED ↔ core z-up by a rotation of π about x, body FRD ↔ the
//! core's body axes likewise.

use crate::msgs::{
    VehicleOdometry, NUM_CONTROLS, POSE_FRAME_FRD, POSE_FRAME_NED, VELOCITY_FRAME_BODY_FRD,
    VELOCITY_FRAME_FRD, VELOCITY_FRAME_NED,
};
use mac_adapter::frames::{body_to_euler_rates, flip_quat, quat_to_euler, rotate};
use mixing_adaptive::Measurements;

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

/// PWM u1..u4 → ActuatorMotors.control: `u(i+1)` at `motor_order[i]`, every other control NaN
/// (unused). Motors-off is NaN everywhere: PX4 stops (disarms) a motor on NaN.
pub fn to_controls(pwm: &[f64; 4], armed: bool, motor_order: &[usize; 4]) -> [f32; NUM_CONTROLS] {
    let mut c = [f32::NAN; NUM_CONTROLS];
    if armed {
        for (u, &i) in pwm.iter().zip(motor_order) {
            c[i] = *u as f32;
        }
    }
    c
}

#[cfg(test)]
mod tests {
    use super::*;
    use mac_adapter::frames::to_odometry;
    use mavlink::dialects::common::MavFrame;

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
    fn controls_follow_the_motor_order_and_nan_means_off() {
        let c = to_controls(&[0.1, 0.2, 0.3, 0.4], true, &[3, 2, 1, 0]);
        assert_eq!(&c[..4], &[0.4, 0.3, 0.2, 0.1]);
        assert!(c[4..].iter().all(|x| x.is_nan()));
        assert!(to_controls(&[0.1; 4], false, &[0, 1, 2, 3])
            .iter()
            .all(|x| x.is_nan()));
    }
}
