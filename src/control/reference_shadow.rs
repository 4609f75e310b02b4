//! The noise-free shadow of the closed loop that gives the instrumental-variable estimator
//! its instruments.
//!
//! Its input is the reference alone: a model of the vehicle (one candidate's α and gain, the
//! outer loop, the actuator) flies the same reference the controller flies, and its modelled
//! actuator states are what the estimator correlates with. No measurement enters it, so its
//! signals cannot be correlated with the sensor noise that biases least squares (see
//! `crate::control::instrumental`). It only has to move like the real loop, not match it: a
//! poorer model costs the estimate variance, never bias.
//!
//! The shadow keeps its own (θ, θ̇, v) per axis under the exact zero-order hold of
//! [`sampled_axis`], the controller's forward-Euler integrator, and a trapezoidal step of the
//! small-angle translational dynamics that the outer loop inverts. Yaw is taken at its
//! reference. Every state is conditioned into the signal envelope, so the shadow stays
//! bounded whatever the reference does.

use super::axis_model::{sampled_axis, Gain};
use super::outer_loop::attitude_references;
use crate::config::{Design, OuterLoopConfig};
use crate::limits;
use crate::reference::References;
use crate::signals::Measurements;
use serde::{Deserialize, Serialize};

/// One attitude axis of the shadow: `[∫(η−ηd), η, η̇, v]`.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
struct ShadowAxis {
    integral: f64,
    angle: f64,
    rate: f64,
    actuator: f64,
}

/// What the shadow derives from its model once.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ShadowConstants {
    outer: OuterLoopConfig,
    g: f64,
    ts: f64,
    gain: Gain,
    /// Zero-order hold of (η, η̇, v) over a sample, and its input column.
    phi: [[f64; 3]; 3],
    gamma: [f64; 3],
    /// (1 − e^{−w Ts})/w: turns v and the held command into ∫v dt over the sample.
    relax: f64,
    /// The largest axis command the rotors can give (half the PWM range).
    command_limit: f64,
}

/// The shadow loop of both attitude axes and their translations.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ReferenceShadow {
    constants: ShadowConstants,
    pitch: ShadowAxis,
    roll: ShadowAxis,
    /// Position (x, y) and velocity (vx, vy).
    position: [f64; 2],
    velocity: [f64; 2],
    started: bool,
}

/// Everything the shadow is built from: the loop it imitates.
#[derive(Debug, Clone, Copy)]
pub struct ShadowModel {
    /// σ = 2Kl·α of the modelled vehicle.
    pub sigma: f64,
    /// The attitude gain on `[∫e, e, ė, v]`.
    pub gain: Gain,
    pub actuator_bandwidth: f64,
    pub outer: OuterLoopConfig,
    pub g: f64,
    pub sample_period: f64,
    /// PWM range of one rotor; an axis command is half a rotor difference.
    pub pwm_span: f64,
}

impl ShadowModel {
    /// The loop the controller's shadow imitates: the fixed candidate's gain on the vehicle of
    /// its subset's centre (the design's own nominal loop).
    pub fn nominal(design: &Design) -> Self {
        let c = &design.config;
        let j = c.fixed_candidate - 1;
        ShadowModel {
            sigma: c.vehicle.sigma_per_alpha() * design.candidates.centre(j),
            gain: *design.candidates.gain(j),
            actuator_bandwidth: c.vehicle.w,
            outer: c.outer,
            g: c.vehicle.g,
            sample_period: c.sample_period,
            pwm_span: c.pwm_max - c.pwm_min,
        }
    }
}

impl ReferenceShadow {
    pub fn new(model: &ShadowModel) -> Self {
        let ts = model.sample_period;
        let w = model.actuator_bandwidth;
        let (phi4, gamma4) = sampled_axis(model.sigma, w, ts);
        let mut phi = [[0.0; 3]; 3];
        let mut gamma = [0.0; 3];
        for i in 0..3 {
            for j in 0..3 {
                phi[i][j] = phi4[(i + 1, j + 1)];
            }
            gamma[i] = gamma4[i + 1];
        }
        ReferenceShadow {
            constants: ShadowConstants {
                outer: model.outer,
                g: model.g,
                ts,
                gain: model.gain,
                phi,
                gamma,
                relax: (1.0 - (-w * ts).exp()) / w,
                command_limit: 0.5 * model.pwm_span.abs(),
            },
            pitch: ShadowAxis::default(),
            roll: ShadowAxis::default(),
            position: [0.0; 2],
            velocity: [0.0; 2],
            started: false,
        }
    }

    /// Back to rest; the next step starts the shadow at that step's reference position.
    pub fn reset(&mut self) {
        self.pitch = ShadowAxis::default();
        self.roll = ShadowAxis::default();
        self.position = [0.0; 2];
        self.velocity = [0.0; 2];
        self.started = false;
    }

    /// One sample with reference `r` (already conditioned into the envelope): the shadow's
    /// ∫v dt over the coming sample for (pitch, roll), then its state moves on.
    #[inline]
    pub fn step(&mut self, r: &References) -> (f64, f64) {
        if !self.started {
            // At rest on the reference, as the vehicle hovers before take-over.
            self.position = [r.x, r.y];
            self.started = true;
        }
        let seen = Measurements {
            x: self.position[0],
            y: self.position[1],
            vx: self.velocity[0],
            vy: self.velocity[1],
            theta: self.pitch.angle,
            phi: self.roll.angle,
            psi: r.psi,
            ..Measurements::default()
        };
        let c = &self.constants;
        let (theta_ref, phi_ref) = attitude_references(&c.outer, c.g, &seen, r);
        let pitch = self.advance_axis(Axis::Pitch, theta_ref);
        let roll = self.advance_axis(Axis::Roll, phi_ref);
        self.advance_translation(r.psi, pitch.1, roll.1);
        (pitch.0, roll.0)
    }

    /// One axis over a sample towards `reference`: (∫v dt, the angle's mean over the sample).
    #[inline]
    fn advance_axis(&mut self, which: Axis, reference: f64) -> (f64, f64) {
        let c = &self.constants;
        let (k, ts, phi, gamma) = (c.gain, c.ts, &c.phi, &c.gamma);
        let (relax, limit) = (c.relax, c.command_limit);
        let a = match which {
            Axis::Pitch => &mut self.pitch,
            Axis::Roll => &mut self.roll,
        };
        let error = a.angle - reference;
        let u = -(k[0] * a.integral + k[1] * error + k[2] * a.rate + k[3] * a.actuator);
        let u = u.clamp(-limit, limit);
        let v_integral = ts * u + relax * (a.actuator - u);
        let x = [a.angle, a.rate, a.actuator];
        let next = |i: usize| phi[i][0] * x[0] + phi[i][1] * x[1] + phi[i][2] * x[2] + gamma[i] * u;
        let (angle, rate, actuator) = (next(0), next(1), next(2));
        let mean_angle = 0.5 * (a.angle + angle);
        a.integral = limits::INTEGRAL.condition(a.integral + ts * error, 0.0);
        a.angle = limits::ANGLE.condition(angle, 0.0);
        a.rate = limits::RATE.condition(rate, 0.0);
        a.actuator = actuator.clamp(-limit, limit);
        (v_integral, mean_angle)
    }

    /// The small-angle translational dynamics the outer loop inverts:
    /// ẍ = g(cψ·θ + sψ·φ), ÿ = g(sψ·θ − cψ·φ).
    #[inline]
    fn advance_translation(&mut self, psi: f64, theta: f64, phi: f64) {
        let (g, ts) = (self.constants.g, self.constants.ts);
        let (s, c) = psi.sin_cos();
        let accel = [g * (c * theta + s * phi), g * (s * theta - c * phi)];
        let axes = self.position.iter_mut().zip(&mut self.velocity).zip(accel);
        for ((x, v), a) in axes {
            let v_next = *v + ts * a;
            let x_next = *x + 0.5 * ts * (*v + v_next);
            *v = limits::VELOCITY.condition(v_next, 0.0);
            *x = limits::POSITION.condition(x_next, 0.0);
        }
    }

    /// Whether every state is finite and within the envelope (it always is: each step
    /// conditions it); `Err` names the field.
    pub fn check(&self) -> Result<(), &'static str> {
        let limit = self.constants.command_limit;
        let command = limits::Range::new(-limit, limit);
        for a in [&self.pitch, &self.roll] {
            if !limits::INTEGRAL.contains(a.integral)
                || !limits::ANGLE.contains(a.angle)
                || !limits::RATE.contains(a.rate)
                || !command.contains(a.actuator)
            {
                return Err("shadow (an attitude state outside the envelope)");
            }
        }
        if !self.position.iter().all(|&x| limits::POSITION.contains(x))
            || !self.velocity.iter().all(|&v| limits::VELOCITY.contains(v))
        {
            return Err("shadow (a translational state outside the envelope)");
        }
        Ok(())
    }

    /// The largest |∫v dt| one sample can give (the instrument's input bound).
    pub fn v_integral_bound(&self) -> f64 {
        self.constants.command_limit * self.constants.ts
    }

    /// What the shadow was built from (a restored state must carry the design's).
    pub fn params(&self) -> &ShadowConstants {
        &self.constants
    }
}

#[derive(Clone, Copy)]
enum Axis {
    Pitch,
    Roll,
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::ControllerConfig;

    /// The default design's nominal loop.
    fn model() -> ShadowModel {
        ShadowModel::nominal(&ControllerConfig::default().validated().unwrap())
    }

    #[test]
    fn a_constant_reference_at_its_start_gives_no_instrument() {
        let mut s = ReferenceShadow::new(&model());
        let r = References {
            x: 0.3,
            y: -0.2,
            ..Default::default()
        };
        for _ in 0..1000 {
            assert_eq!(s.step(&r), (0.0, 0.0));
        }
    }

    #[test]
    fn a_step_of_the_reference_is_flown_to_and_excites_only_its_axis() {
        let mut s = ReferenceShadow::new(&model());
        let start = References::default();
        s.step(&start);
        let moved = References {
            x: 0.5,
            ..Default::default()
        };
        let mut pitch_energy = 0.0;
        for _ in 0..(20.0 / 5e-4) as usize {
            let (p, q) = s.step(&moved);
            pitch_energy += p * p;
            assert_eq!(q, 0.0);
        }
        assert!(pitch_energy > 0.0);
        assert!((s.position[0] - 0.5).abs() < 0.01, "x = {}", s.position[0]);
        assert!(s.pitch.angle.abs() < 1e-3, "θ = {}", s.pitch.angle);
    }

    #[test]
    fn an_absurd_reference_keeps_the_shadow_in_the_envelope() {
        let mut m = model();
        m.gain = [-1e6, 1e6, -1e6, 1e6];
        let mut s = ReferenceShadow::new(&m);
        for k in 0..10_000 {
            let r = References {
                x: if k % 2 == 0 { 1e4 } else { -1e4 },
                psi: k as f64,
                ..Default::default()
            };
            let (p, q) = s.step(&r);
            assert!(p.abs() <= s.v_integral_bound() * (1.0 + 1e-12), "{p}");
            assert!(q.abs() <= s.v_integral_bound() * (1.0 + 1e-12), "{q}");
            assert_eq!(s.check(), Ok(()));
        }
    }
}
