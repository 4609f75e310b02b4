//! The one place where the paper's frame meets the wire's frame.
//!
//! Core (paper, eq. 2): world x, y, z with z up; attitude R = Rz(ψ)·Ry(θ)·Rx(φ) (θ pitch about y,
//! φ roll about x, ψ yaw about z); rates are Euler-angle rates (θ̇, φ̇, ψ̇).
//! Wire (MAVLink): world NED, body FRD, quaternion body→NED, body angular rates in FRD.
//!
//! Mapping (a rotation by π about x, applied to world and body alike; "NWU ↔ NED"):
//!   x_ned = x,  y_ned = −y,  z_ned = −z        (same for velocities)
//!   q_ned = (w, x, −y, −z) of the core quaternion
//!   roll_ned = φ,  pitch_ned = −θ,  yaw_ned = −ψ
//!   body FRD rates (p, q, r) = (p, −q, −r) of the core body (FLU) rates.
//! So the core's x axis is north, y is west, z is up. Motors: `controls[i] = u(i+1)` for i < 4.

use mac_adapter_core::config::GeoOrigin;
use mavlink::dialects::common::{
    HilActuatorControlsFlags, MavFrame, MavModeFlag, HIL_ACTUATOR_CONTROLS_DATA,
    HIL_STATE_QUATERNION_DATA, ODOMETRY_DATA,
};
use mixing_adaptive::Measurements;

/// Quaternion (w, x, y, z).
pub type Quat = [f64; 4];

/// Core Euler angles (θ, φ, ψ) → quaternion of R = Rz(ψ)Ry(θ)Rx(φ).
pub fn euler_to_quat(theta: f64, phi: f64, psi: f64) -> Quat {
    let (sr, cr) = (0.5 * phi).sin_cos();
    let (sp, cp) = (0.5 * theta).sin_cos();
    let (sy, cy) = (0.5 * psi).sin_cos();
    [
        cr * cp * cy + sr * sp * sy,
        sr * cp * cy - cr * sp * sy,
        cr * sp * cy + sr * cp * sy,
        cr * cp * sy - sr * sp * cy,
    ]
}

/// Quaternion → (θ, φ, ψ) of the same ZYX convention (normalises first).
pub fn quat_to_euler(q: Quat) -> (f64, f64, f64) {
    let n = (q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]).sqrt();
    let [w, x, y, z] = q.map(|c| c / n);
    let phi = (2.0 * (w * x + y * z)).atan2(1.0 - 2.0 * (x * x + y * y));
    let theta = (2.0 * (w * y - z * x)).clamp(-1.0, 1.0).asin();
    let psi = (2.0 * (w * z + x * y)).atan2(1.0 - 2.0 * (y * y + z * z));
    (theta, phi, psi)
}

/// Core ↔ NED quaternion (the map is its own inverse).
pub fn flip_quat(q: Quat) -> Quat {
    [q[0], q[1], -q[2], -q[3]]
}

/// Rotates vector `v` by unit quaternion `q` (body → world).
pub fn rotate(q: Quat, v: [f64; 3]) -> [f64; 3] {
    let [w, x, y, z] = q;
    let r = [
        [
            1.0 - 2.0 * (y * y + z * z),
            2.0 * (x * y - w * z),
            2.0 * (x * z + w * y),
        ],
        [
            2.0 * (x * y + w * z),
            1.0 - 2.0 * (x * x + z * z),
            2.0 * (y * z - w * x),
        ],
        [
            2.0 * (x * z - w * y),
            2.0 * (y * z + w * x),
            1.0 - 2.0 * (x * x + y * y),
        ],
    ];
    [0, 1, 2].map(|i| r[i][0] * v[0] + r[i][1] * v[1] + r[i][2] * v[2])
}

fn conj(q: Quat) -> Quat {
    [q[0], -q[1], -q[2], -q[3]]
}

/// Euler-angle rates → body (FLU) angular rates p, q, r for R = Rz(ψ)Ry(θ)Rx(φ).
pub fn euler_rates_to_body(theta: f64, phi: f64, rates: [f64; 3]) -> [f64; 3] {
    let [theta_dot, phi_dot, psi_dot] = rates;
    let (st, ct) = theta.sin_cos();
    let (sf, cf) = phi.sin_cos();
    [
        phi_dot - psi_dot * st,
        theta_dot * cf + psi_dot * ct * sf,
        -theta_dot * sf + psi_dot * ct * cf,
    ]
}

/// Inverse of [`euler_rates_to_body`] (singular at θ = ±π/2, which the controller never nears).
pub fn body_to_euler_rates(theta: f64, phi: f64, body: [f64; 3]) -> [f64; 3] {
    let [p, q, r] = body;
    let (st, ct) = theta.sin_cos();
    let (sf, cf) = phi.sin_cos();
    let a = q * sf + r * cf;
    [q * cf - r * sf, p + a * st / ct, a / ct]
}

/// A wire message that cannot be turned into a measurement.
#[derive(Debug, Clone, PartialEq)]
pub enum FrameError {
    UnsupportedFrame {
        field: &'static str,
        frame: MavFrame,
    },
}

impl std::fmt::Display for FrameError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            FrameError::UnsupportedFrame { field, frame } => {
                write!(f, "ODOMETRY.{field} = {frame:?} is not supported")
            }
        }
    }
}

/// Core measurement → ODOMETRY (frame LOCAL_NED, child BODY_FRD: velocity in body FRD).
pub fn to_odometry(m: &Measurements, time_usec: u64) -> ODOMETRY_DATA {
    let q_core = euler_to_quat(m.theta, m.phi, m.psi);
    let q_ned = flip_quat(q_core);
    let v_ned = [m.vx, -m.vy, -m.vz];
    let v_frd = rotate(conj(q_ned), v_ned);
    let w = euler_rates_to_body(m.theta, m.phi, [m.theta_dot, m.phi_dot, m.psi_dot]);
    ODOMETRY_DATA {
        time_usec,
        x: m.x as f32,
        y: -m.y as f32,
        z: -m.z as f32,
        q: q_ned.map(|c| c as f32),
        vx: v_frd[0] as f32,
        vy: v_frd[1] as f32,
        vz: v_frd[2] as f32,
        rollspeed: w[0] as f32,
        pitchspeed: -w[1] as f32,
        yawspeed: -w[2] as f32,
        pose_covariance: [f32::NAN; 21],
        velocity_covariance: [f32::NAN; 21],
        frame_id: MavFrame::MAV_FRAME_LOCAL_NED,
        child_frame_id: MavFrame::MAV_FRAME_BODY_FRD,
        ..ODOMETRY_DATA::default()
    }
}

/// From the wire's attitude, world-NED position/velocity and FRD rates to core measurements.
fn from_ned(q_ned: [f32; 4], pos: [f64; 3], v_ned: [f64; 3], frd: [f32; 3]) -> Measurements {
    let q = flip_quat(q_ned.map(f64::from));
    let (theta, phi, psi) = quat_to_euler(q);
    let body = [frd[0] as f64, -(frd[1] as f64), -(frd[2] as f64)];
    let [theta_dot, phi_dot, psi_dot] = body_to_euler_rates(theta, phi, body);
    Measurements {
        x: pos[0],
        y: -pos[1],
        z: -pos[2],
        vx: v_ned[0],
        vy: -v_ned[1],
        vz: -v_ned[2],
        theta,
        phi,
        psi,
        theta_dot,
        phi_dot,
        psi_dot,
    }
}

/// ODOMETRY → core measurement. Position must be LOCAL_NED; velocity BODY_FRD or LOCAL_NED.
/// The result may hold NaN if the message did: the caller checks before control.
pub fn from_odometry(o: &ODOMETRY_DATA) -> Result<Measurements, FrameError> {
    if o.frame_id != MavFrame::MAV_FRAME_LOCAL_NED {
        return Err(FrameError::UnsupportedFrame {
            field: "frame_id",
            frame: o.frame_id,
        });
    }
    let v = [o.vx, o.vy, o.vz].map(f64::from);
    let v_ned = match o.child_frame_id {
        MavFrame::MAV_FRAME_BODY_FRD => rotate(o.q.map(f64::from), v),
        MavFrame::MAV_FRAME_LOCAL_NED => v,
        frame => {
            return Err(FrameError::UnsupportedFrame {
                field: "child_frame_id",
                frame,
            })
        }
    };
    let pos = [o.x, o.y, o.z].map(f64::from);
    Ok(from_ned(
        o.q,
        pos,
        v_ned,
        [o.rollspeed, o.pitchspeed, o.yawspeed],
    ))
}

const EARTH_RADIUS: f64 = 6_378_137.0;

/// HIL_STATE_QUATERNION → core measurement. Its integer fields quantise position to ~1 cm and
/// velocity to 1 cm/s, so ODOMETRY is the better source when the vehicle offers both.
pub fn from_hil_state_quaternion(h: &HIL_STATE_QUATERNION_DATA, o: &GeoOrigin) -> Measurements {
    let rad = std::f64::consts::PI / 180.0;
    let north = (h.lat as f64 * 1e-7 - o.lat_deg) * rad * EARTH_RADIUS;
    let east = (h.lon as f64 * 1e-7 - o.lon_deg) * rad * EARTH_RADIUS * (o.lat_deg * rad).cos();
    let down = -(h.alt as f64 * 1e-3 - o.alt_m);
    let v = [h.vx, h.vy, h.vz].map(|c| c as f64 * 0.01);
    from_ned(
        h.attitude_quaternion,
        [north, east, down],
        v,
        [h.rollspeed, h.pitchspeed, h.yawspeed],
    )
}

/// Core measurement → HIL_STATE_QUATERNION (inverse of [`from_hil_state_quaternion`]).
pub fn to_hil_state_quaternion(
    m: &Measurements,
    time_usec: u64,
    o: &GeoOrigin,
) -> HIL_STATE_QUATERNION_DATA {
    let rad = std::f64::consts::PI / 180.0;
    let q_ned = flip_quat(euler_to_quat(m.theta, m.phi, m.psi));
    let w = euler_rates_to_body(m.theta, m.phi, [m.theta_dot, m.phi_dot, m.psi_dot]);
    let lat = o.lat_deg + m.x / EARTH_RADIUS / rad;
    let lon = o.lon_deg + (-m.y) / (EARTH_RADIUS * (o.lat_deg * rad).cos()) / rad;
    let cm = |v: f64| (v * 100.0).round().clamp(i16::MIN as f64, i16::MAX as f64) as i16;
    HIL_STATE_QUATERNION_DATA {
        time_usec,
        attitude_quaternion: q_ned.map(|c| c as f32),
        rollspeed: w[0] as f32,
        pitchspeed: -w[1] as f32,
        yawspeed: -w[2] as f32,
        lat: (lat * 1e7).round() as i32,
        lon: (lon * 1e7).round() as i32,
        alt: ((o.alt_m + m.z) * 1e3).round() as i32,
        vx: cm(m.vx),
        vy: cm(-m.vy),
        vz: cm(-m.vz),
        ..Default::default()
    }
}

/// Motor outputs 1..4 → HIL_ACTUATOR_CONTROLS controls[0..4] (rest zero); the outputs are
/// u1..u4 unless [`mac_adapter_core::motors`] maps them.
pub fn to_actuator_controls(
    pwm: &[f64; 4],
    time_usec: u64,
    armed: bool,
    lockstep: bool,
) -> HIL_ACTUATOR_CONTROLS_DATA {
    let mut controls = [0.0f32; 16];
    for (c, u) in controls.iter_mut().zip(pwm) {
        *c = *u as f32;
    }
    HIL_ACTUATOR_CONTROLS_DATA {
        time_usec,
        flags: if lockstep {
            HilActuatorControlsFlags::HIL_ACTUATOR_CONTROLS_FLAGS_LOCKSTEP
        } else {
            HilActuatorControlsFlags::empty()
        },
        controls,
        mode: if armed {
            MavModeFlag::MAV_MODE_FLAG_SAFETY_ARMED
        } else {
            MavModeFlag::empty()
        },
    }
}

/// HIL_ACTUATOR_CONTROLS → (PWM u1..u4, armed flag).
pub fn from_actuator_controls(a: &HIL_ACTUATOR_CONTROLS_DATA) -> ([f64; 4], bool) {
    let pwm = [0, 1, 2, 3].map(|i| a.controls[i] as f64);
    (
        pwm,
        a.mode.contains(MavModeFlag::MAV_MODE_FLAG_SAFETY_ARMED),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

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

    fn close(a: &Measurements, b: &Measurements, tol: f64) {
        for (i, (x, y)) in a.to_array().iter().zip(b.to_array()).enumerate() {
            assert!(
                (x - y).abs() < tol,
                "{} differs: {x} vs {y}",
                Measurements::NAMES[i]
            );
        }
    }

    #[test]
    fn quaternion_euler_round_trip() {
        for &(t, p, s) in &[(0.0, 0.0, 0.0), (0.12, -0.08, 0.7), (-1.2, 2.5, -3.0)] {
            let (t2, p2, s2) = quat_to_euler(euler_to_quat(t, p, s));
            assert!((t - t2).abs() < 1e-12 && (p - p2).abs() < 1e-12 && (s - s2).abs() < 1e-12);
        }
    }

    #[test]
    fn ned_euler_angles_are_roll_minus_pitch_minus_yaw() {
        let (theta, phi, psi) = (0.12, -0.08, 0.7);
        let (pitch_ned, roll_ned, yaw_ned) =
            quat_to_euler(flip_quat(euler_to_quat(theta, phi, psi)));
        assert!((roll_ned - phi).abs() < 1e-12);
        assert!((pitch_ned + theta).abs() < 1e-12);
        assert!((yaw_ned + psi).abs() < 1e-12);
    }

    #[test]
    fn thrust_direction_matches_the_paper() {
        // Eq. 2: ẍ ∝ sinψ sinφ + cosφ sinθ cosψ, ÿ ∝ −sinφ cosψ + cosφ sinθ sinψ, z̈ ∝ cosφ cosθ.
        let (t, p, s): (f64, f64, f64) = (0.12, -0.08, 0.7);
        let e3 = rotate(euler_to_quat(t, p, s), [0.0, 0.0, 1.0]);
        let want = [
            s.sin() * p.sin() + p.cos() * t.sin() * s.cos(),
            -p.sin() * s.cos() + p.cos() * t.sin() * s.sin(),
            p.cos() * t.cos(),
        ];
        for i in 0..3 {
            assert!((e3[i] - want[i]).abs() < 1e-12);
        }
    }

    #[test]
    fn body_rates_round_trip() {
        let w = euler_rates_to_body(0.12, -0.08, [0.3, -0.2, 0.1]);
        let r = body_to_euler_rates(0.12, -0.08, w);
        for (a, b) in r.iter().zip([0.3, -0.2, 0.1]) {
            assert!((a - b).abs() < 1e-12);
        }
    }

    #[test]
    fn odometry_round_trip_body_and_world_velocity() {
        let m = sample();
        let o = to_odometry(&m, 1234);
        assert_eq!(o.time_usec, 1234);
        // NED on the wire: z down, y mirrored.
        assert!((o.z + 0.45).abs() < 1e-6 && (o.y - 0.42).abs() < 1e-6);
        close(&from_odometry(&o).unwrap(), &m, 1e-6);
        let mut world = o.clone();
        let v = rotate(world.q.map(f64::from), [o.vx, o.vy, o.vz].map(f64::from));
        world.child_frame_id = MavFrame::MAV_FRAME_LOCAL_NED;
        [world.vx, world.vy, world.vz] = v.map(|c| c as f32);
        close(&from_odometry(&world).unwrap(), &m, 1e-6);
    }

    #[test]
    fn odometry_in_an_unknown_frame_is_refused() {
        let mut o = to_odometry(&sample(), 0);
        o.frame_id = MavFrame::MAV_FRAME_GLOBAL;
        assert!(matches!(
            from_odometry(&o),
            Err(FrameError::UnsupportedFrame {
                field: "frame_id",
                ..
            })
        ));
    }

    #[test]
    fn hil_state_quaternion_round_trip_within_quantisation() {
        let m = sample();
        let o = GeoOrigin::default();
        let back = from_hil_state_quaternion(&to_hil_state_quaternion(&m, 5, &o), &o);
        let a = m.to_array();
        let b = back.to_array();
        for i in 0..3 {
            assert!((a[i] - b[i]).abs() < 0.012, "{}", Measurements::NAMES[i]);
        }
        for i in 3..6 {
            assert!((a[i] - b[i]).abs() < 0.006, "{}", Measurements::NAMES[i]);
        }
        for i in 6..12 {
            assert!((a[i] - b[i]).abs() < 1e-6, "{}", Measurements::NAMES[i]);
        }
    }

    #[test]
    fn actuator_round_trip() {
        let pwm = [0.1, 0.2, 0.3, 0.4];
        let a = to_actuator_controls(&pwm, 7, true, true);
        let (back, armed) = from_actuator_controls(&a);
        assert!(armed);
        for (x, y) in back.iter().zip(pwm) {
            assert!((x - y).abs() < 1e-7);
        }
        assert!(!from_actuator_controls(&to_actuator_controls(&pwm, 7, false, false)).1);
    }
}
