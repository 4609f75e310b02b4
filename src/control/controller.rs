//! The mixing adaptive controller: one call of [`Controller::step`] is one sample period.
//!
//! Per sample: references (inputs or built-in square) → outer loop → θd, φd; pitch and roll by
//! blended candidate gains driven by their own α̂; altitude and yaw by fixed LQR gains; eq. 5
//! mixing with saturation; then the internal actuator model, estimators and integrators advance.
//! Everything lives in fixed-size fields: the step never allocates.
//!
//! Invariants (README, "Safety invariants"): for every accepted configuration and any input,
//! the PWM outputs are finite and within [pwm_min, pwm_max], and the estimator, filter,
//! actuator-model and integrator states stay finite and within their bounds. The step
//! conditions its inputs into the envelope of `crate::limits` first, which bounds every
//! product; [`Controller::validate`] checks a restored controller against the same invariants.

use super::axis_estimator::{AxisEstimator, EstimatorInputs};
use super::axis_model::Gain;
use super::delay::MAX_DELAY_SAMPLES;
use super::mixing::MAX_CANDIDATES;
use super::outer_loop::attitude_references;
use super::pwm::{mix, unmix};
use super::reference_shadow::{ReferenceShadow, ShadowModel};
use crate::config::{ConfigError, ControllerConfig, Design, ReferenceSource};
use crate::limits::{self, Range};
use crate::reference::References;
use crate::signals::{ControllerOutput, Measurements};
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

#[inline]
fn dot(k: &Gain, x: [f64; 4]) -> f64 {
    k[0] * x[0] + k[1] * x[1] + k[2] * x[2] + k[3] * x[3]
}

/// Angle difference wrapped to (−π, π], so a yaw error never takes the long way round.
#[inline]
fn wrap_angle(a: f64) -> f64 {
    let w = (a + PI).rem_euclid(2.0 * PI) - PI;
    if w == -PI {
        PI
    } else {
        w
    }
}

/// Axis order used for integrators: pitch, roll, altitude, yaw.
const PITCH: usize = 0;
const ROLL: usize = 1;
const ALT: usize = 2;
const YAW: usize = 3;

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Controller {
    design: Design,
    /// Seconds since start (drives the built-in reference).
    time: f64,
    /// ∫(η − ηd) per axis.
    integral: [f64; 4],
    /// Internal model of the rotor actuator states vᵢ = Tᵢ/K (not measured on the vehicle).
    v_hat: [f64; 4],
    /// e^{−w Ts}, precomputed for the actuator model.
    actuator_decay: f64,
    /// The PWM commands issued but not yet acting on the plant (`design.delay_samples` of
    /// them, a ring with the oldest, the one acting now, at `in_flight_head`).
    in_flight: [[f64; 4]; MAX_DELAY_SAMPLES],
    in_flight_head: usize,
    pitch_estimator: AxisEstimator,
    roll_estimator: AxisEstimator,
    /// The noise-free loop on the reference whose actuator gives the instrumental estimator
    /// its instruments (stepped only for that estimator).
    shadow: ReferenceShadow,
    /// The conditioned measurement of the last sample: the instrumental estimator waits for a
    /// fresh one (a master may hold one measurement over several samples).
    last_measured: Option<Measurements>,
    output: ControllerOutput,
    /// The reference the last sample used (hosts report it without computing it again).
    reference_used: References,
    /// What the samples since the last [`Controller::take_conditioning`] had to condition.
    conditioned: Conditioning,
}

/// The conditions the controller applied to keep its invariants (README, "Safety invariants"):
/// accepted and conditioned, so hosts can warn. A set of flags; cheap to keep in the step.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct Conditioning(u8);

impl Conditioning {
    /// A measurement or reference outside the signal envelope (or NaN) was clamped into it.
    pub const INPUT_CLAMPED: Conditioning = Conditioning(1);
    /// An estimator's covariance reached p_max and is held there.
    pub const COVARIANCE_AT_BOUND: Conditioning = Conditioning(2);
    /// An integrator reached its bound and is held there.
    pub const INTEGRATOR_AT_BOUND: Conditioning = Conditioning(4);

    pub fn is_empty(self) -> bool {
        self.0 == 0
    }

    pub fn contains(self, other: Conditioning) -> bool {
        self.0 & other.0 == other.0
    }

    /// The flags of `self` that are not in `other`.
    pub fn without(self, other: Conditioning) -> Conditioning {
        Conditioning(self.0 & !other.0)
    }

    pub fn union(self, other: Conditioning) -> Conditioning {
        Conditioning(self.0 | other.0)
    }

    /// One line per flag, for a host's warning.
    pub fn describe(self) -> String {
        let mut parts = Vec::new();
        if self.contains(Self::INPUT_CLAMPED) {
            parts.push("an input outside the signal envelope was clamped into it");
        }
        if self.contains(Self::COVARIANCE_AT_BOUND) {
            parts.push(
                "the estimator covariance reached p_max and is held there (forgetting without \
                 excitation)",
            );
        }
        if self.contains(Self::INTEGRATOR_AT_BOUND) {
            parts.push("an integrator reached its bound and is held there");
        }
        parts.join("; ")
    }
}

impl Controller {
    /// Validates the configuration (including discrete-time stability of every loop at its
    /// sample period) and starts in hover: rotor model at hover thrust, altitude integrator
    /// preset so the first command is the hover command (bumpless take-over).
    pub fn new(config: &ControllerConfig) -> Result<Self, ConfigError> {
        Ok(Self::from_design(config.validated()?))
    }

    /// A controller flying `design` as it is: [`Controller::new`] validates it first; tests
    /// that show why a refused design is refused build it unchecked.
    pub(crate) fn from_design(design: Design) -> Self {
        let config = &design.config;
        let ts = config.sample_period;
        let mut c = Controller {
            pitch_estimator: AxisEstimator::new(design.pitch_estimator, ts, config.vehicle.w),
            roll_estimator: AxisEstimator::new(design.roll_estimator, ts, config.vehicle.w),
            shadow: ReferenceShadow::new(&ShadowModel::nominal(&design)),
            last_measured: None,
            actuator_decay: (-config.vehicle.w * ts).exp(),
            in_flight: [[0.0; 4]; MAX_DELAY_SAMPLES],
            in_flight_head: 0,
            design,
            time: 0.0,
            integral: [0.0; 4],
            v_hat: [0.0; 4],
            output: ControllerOutput::default(),
            reference_used: References::default(),
            conditioned: Conditioning::default(),
        };
        c.reset();
        c
    }

    /// Back to the hover start state with the same design.
    pub fn reset(&mut self) {
        let d = &self.design;
        let ts = d.config.sample_period;
        let hover = d.config.vehicle.hover_pwm();
        self.time = 0.0;
        self.reference_used = References::default();
        self.conditioned = Conditioning::default();
        self.v_hat = [hover; 4];
        // Hover is in flight too: the first commands to act are the ones before take-over.
        self.in_flight = [[hover; 4]; MAX_DELAY_SAMPLES];
        self.in_flight_head = 0;
        let k = &d.altitude_delayed.state;
        let in_flight: f64 = d.altitude_delayed.in_flight[..d.delay_samples].iter().sum();
        let preset = if d.delay_samples == 0 {
            -(1.0 + k[3]) * hover / k[0]
        } else {
            -(1.0 + k[3] + in_flight) * hover / k[0]
        };
        let preset = limits::INTEGRAL.condition(preset, 0.0);
        self.integral = [0.0, 0.0, preset, 0.0];
        let w = d.config.vehicle.w;
        self.pitch_estimator = AxisEstimator::new(d.pitch_estimator, ts, w);
        self.roll_estimator = AxisEstimator::new(d.roll_estimator, ts, w);
        self.last_measured = None;
        self.shadow.reset();
        self.output = ControllerOutput {
            pwm: [hover; 4],
            u_z: hover,
            alpha_hat_pitch: self.pitch_estimator.alpha_hat(),
            alpha_hat_roll: self.roll_estimator.alpha_hat(),
            ..ControllerOutput::default()
        };
        let fixed = self.fixed_weights();
        self.output.beta_pitch = fixed;
        self.output.beta_roll = fixed;
        if d.config.adaptive {
            let set = &d.candidates;
            set.weights(self.output.alpha_hat_pitch, &mut self.output.beta_pitch);
            set.weights(self.output.alpha_hat_roll, &mut self.output.beta_roll);
        }
    }

    fn fixed_weights(&self) -> [f64; MAX_CANDIDATES] {
        let mut beta = [0.0; MAX_CANDIDATES];
        beta[self.design.config.fixed_candidate - 1] = 1.0;
        beta
    }

    pub fn config(&self) -> &ControllerConfig {
        &self.design.config
    }

    pub fn design(&self) -> &Design {
        &self.design
    }

    pub fn time(&self) -> f64 {
        self.time
    }

    /// Sets the controller clock (used by hosts whose simulation does not start at 0).
    pub fn set_time(&mut self, t: f64) {
        self.time = t;
    }

    pub fn output(&self) -> &ControllerOutput {
        &self.output
    }

    /// The reference in force at the controller's current time.
    #[inline]
    pub fn reference(&self, given: &References) -> References {
        match self.design.config.reference {
            ReferenceSource::Inputs => *given,
            ReferenceSource::PaperSquare => self.design.config.square.sample(self.time),
        }
    }

    /// One sample period: measurements and references in, saturated PWM out.
    /// Inputs are conditioned into the envelope of `crate::limits` (NaN counts as 0); hosts
    /// should refuse values outside it and report which, as the FMU does.
    pub fn step(&mut self, measured: &Measurements, given: &References) -> &ControllerOutput {
        self.step_with_collective(measured, given, |out| out.u_z)
    }

    /// [`Controller::step`] with the collective chosen by the host from the output so far
    /// (a failsafe descent's speed loop): whatever it returns is what is mixed, applied, and
    /// remembered as in flight, so the delay line and the actuator model stay true.
    #[inline]
    pub fn step_with_collective(
        &mut self,
        measured: &Measurements,
        given: &References,
        collective: impl FnOnce(&ControllerOutput) -> f64,
    ) -> &ControllerOutput {
        let m = &conditioned_measurements(measured);
        let wanted = self.reference(given);
        let r = conditioned_references(&wanted);
        if *m != *measured || r != wanted {
            // (A NaN input differs from its conditioned value too.)
            self.conditioned = self.conditioned.union(Conditioning::INPUT_CLAMPED);
        }
        let d = &self.design;
        let cfg = &d.config;
        let ts = cfg.sample_period;
        self.reference_used = r;
        let (theta_ref, phi_ref) = attitude_references(&cfg.outer, cfg.vehicle.g, m, &r);

        // Axis actuator states from the rotor model (same transform as eq. 5's inverse).
        let (v_theta, v_phi, v_z, v_psi) = unmix(&self.v_hat);
        let out = &mut self.output;
        if cfg.adaptive {
            let fresh = match self.pitch_estimator.inputs() {
                EstimatorInputs::CommandAndShadow => {
                    let fresh = self.last_measured != Some(*m);
                    self.last_measured = Some(*m);
                    fresh
                }
                _ => true,
            };
            out.alpha_hat_pitch = self.pitch_estimator.update(m.theta_dot, v_theta, fresh);
            out.alpha_hat_roll = self.roll_estimator.update(m.phi_dot, v_phi, fresh);
            if self.pitch_estimator.covariance_at_bound()
                || self.roll_estimator.covariance_at_bound()
            {
                self.conditioned = self.conditioned.union(Conditioning::COVARIANCE_AT_BOUND);
            }
            d.candidates
                .weights(out.alpha_hat_pitch, &mut out.beta_pitch);
            d.candidates.weights(out.alpha_hat_roll, &mut out.beta_roll);
        }
        let k_pitch = d.candidates.blend(&out.beta_pitch);
        let k_roll = d.candidates.blend(&out.beta_roll);

        let e = [
            m.theta - theta_ref,
            m.phi - phi_ref,
            m.z - r.z,
            wrap_angle(m.psi - r.psi),
        ];
        let i = &self.integral;
        out.u_theta = -dot(&k_pitch, [i[PITCH], e[PITCH], m.theta_dot, v_theta]);
        out.u_phi = -dot(&k_roll, [i[ROLL], e[ROLL], m.phi_dot, v_phi]);
        out.u_z = -dot(&d.altitude_delayed.state, [i[ALT], e[ALT], m.vz, v_z]);
        out.u_psi = -dot(&d.yaw_delayed.state, [i[YAW], e[YAW], m.psi_dot, v_psi]);
        let delay = d.delay_samples;
        if delay > 0 {
            let k_pitch = d.candidates.blend_in_flight(&out.beta_pitch, delay);
            let k_roll = d.candidates.blend_in_flight(&out.beta_roll, delay);
            let (k_alt, k_yaw) = (&d.altitude_delayed, &d.yaw_delayed);
            for age in 0..delay {
                let slot = &self.in_flight[(self.in_flight_head + age) % delay];
                let (b_theta, b_phi, b_z, b_psi) = unmix(slot);
                out.u_theta -= k_pitch[age] * b_theta;
                out.u_phi -= k_roll[age] * b_phi;
                out.u_z -= k_alt.in_flight[age] * b_z;
                out.u_psi -= k_yaw.in_flight[age] * b_psi;
            }
        }
        out.theta_ref = theta_ref;
        out.phi_ref = phi_ref;
        out.u_z = collective(out);

        let raw = mix(out.u_theta, out.u_phi, out.u_z, out.u_psi);
        out.saturated = false;
        let pwm_range = Range::new(cfg.pwm_min, cfg.pwm_max);
        for (p, u) in out.pwm.iter_mut().zip(raw) {
            // NaN-proof (a NaN command becomes pwm_min and counts as saturated).
            *p = pwm_range.condition(u, cfg.pwm_min);
            out.saturated |= *p != u;
        }

        // The command acting over the coming sample: this one, or the oldest in flight (which
        // this one replaces in the ring).
        let acting = if delay == 0 {
            out.pwm
        } else {
            let oldest = self.in_flight_head;
            let acting = std::mem::replace(&mut self.in_flight[oldest], out.pwm);
            self.in_flight_head = (oldest + 1) % delay;
            acting
        };
        // The rotor model follows the acting (saturated) commands, exactly discretised.
        let a = self.actuator_decay;
        match self.pitch_estimator.inputs() {
            _ if !cfg.adaptive => {}
            EstimatorInputs::None => {}
            EstimatorInputs::ActuatorIntegral => {
                // ∫v dt over the coming sample, v relaxing from v̂ to the held command u.
                let relax = (1.0 - a) / cfg.vehicle.w;
                let mut integral = [0.0; 4];
                for ((i, v), u) in integral.iter_mut().zip(self.v_hat).zip(acting) {
                    *i = ts * u + relax * (v - u);
                }
                let (i_theta, i_phi, _, _) = unmix(&integral);
                self.pitch_estimator.advance(i_theta);
                self.roll_estimator.advance(i_phi);
            }
            EstimatorInputs::CommandAndShadow => {
                let (s_theta, s_phi) = self.shadow.step(&r);
                let (u_theta, u_phi, _, _) = unmix(&acting);
                self.pitch_estimator.issue(u_theta, s_theta);
                self.roll_estimator.issue(u_phi, s_phi);
            }
        }
        for (v, u) in self.v_hat.iter_mut().zip(acting) {
            *v = a * *v + (1.0 - a) * u;
        }
        // Conditional integration: while a rotor is saturated the integrators hold (anti-windup).
        if !out.saturated {
            for (acc, err) in self.integral.iter_mut().zip(e) {
                let next = *acc + ts * err;
                *acc = limits::INTEGRAL.condition(next, *acc);
                if *acc != next {
                    self.conditioned = self.conditioned.union(Conditioning::INTEGRATOR_AT_BOUND);
                }
            }
        }
        self.time += ts;
        &self.output
    }

    /// The reference in force at the last [`Controller::step`].
    pub fn reference_used(&self) -> &References {
        &self.reference_used
    }

    pub fn integrals(&self) -> &[f64; 4] {
        &self.integral
    }

    pub fn actuator_model(&self) -> &[f64; 4] {
        &self.v_hat
    }

    /// The commands in flight, oldest (acting now) first.
    pub fn in_flight(&self) -> impl Iterator<Item = &[f64; 4]> {
        let d = self.design.delay_samples;
        (0..d).map(move |age| &self.in_flight[(self.in_flight_head + age) % d])
    }

    /// What the samples since the last call had to condition; clears it.
    pub fn take_conditioning(&mut self) -> Conditioning {
        std::mem::take(&mut self.conditioned)
    }

    /// The (pitch, roll) estimators.
    pub fn estimators(&self) -> (&AxisEstimator, &AxisEstimator) {
        (&self.pitch_estimator, &self.roll_estimator)
    }

    /// Checks that this controller (e.g. restored from a saved state) meets exactly the
    /// invariants of one built by [`Controller::new`] and stepped on any inputs: a valid
    /// configuration, the design it gives, and every dynamic state finite and within its
    /// bounds. The error names the field.
    pub fn validate(&self) -> Result<(), ConfigError> {
        let fail = |field: &str, message: String| {
            Err(ConfigError {
                field: field.into(),
                message,
            })
        };
        let cfg = &self.design.config;
        let design = cfg.validated()?;
        if design != self.design {
            return fail(
                "design",
                "differs from the design its configuration gives".into(),
            );
        }
        let ts = cfg.sample_period;
        if self.actuator_decay != (-cfg.vehicle.w * ts).exp() {
            return fail("actuator_decay", "differs from e^(−w Ts)".into());
        }
        if !self.time.is_finite() {
            return fail("time", format!("{:?} must be finite", self.time));
        }
        for (i, v) in self.integral.iter().enumerate() {
            limits::INTEGRAL.check(&format!("integral[{i}]"), *v)?;
        }
        let pwm = Range::new(cfg.pwm_min, cfg.pwm_max);
        for (i, v) in self.v_hat.iter().enumerate() {
            pwm.check(&format!("v_hat[{i}]"), *v)?;
        }
        let delay = self.design.delay_samples;
        if self.in_flight_head >= delay.max(1) {
            return fail(
                "in_flight_head",
                format!(
                    "{} is not below the delay, {delay} samples",
                    self.in_flight_head
                ),
            );
        }
        for (j, slot) in self.in_flight.iter().enumerate() {
            for (i, v) in slot.iter().enumerate() {
                pwm.check(&format!("in_flight[{j}][{i}]"), *v)?;
            }
        }
        let v_bound = cfg.pwm_min.abs().max(cfg.pwm_max.abs());
        let estimators = [
            (
                "pitch_estimator",
                &self.pitch_estimator,
                &design.pitch_estimator,
            ),
            (
                "roll_estimator",
                &self.roll_estimator,
                &design.roll_estimator,
            ),
        ];
        let shadow_bound = self.shadow.v_integral_bound();
        for (name, est, params) in estimators {
            if let Err(what) = est.check(params, ts, limits::RATE.max, v_bound, shadow_bound) {
                return fail(name, what.to_string());
            }
        }
        if *self.shadow.params() != *ReferenceShadow::new(&ShadowModel::nominal(&design)).params() {
            return fail("shadow", "parameters (differ from the design)".into());
        }
        if let Err(what) = self.shadow.check() {
            return fail("shadow", what.to_string());
        }
        if let Some(m) = &self.last_measured {
            if conditioned_measurements(m) != *m {
                return fail("last_measured", "outside the signal envelope".into());
            }
        }
        self.validate_output(&pwm)?;
        let r = &self.reference_used;
        if conditioned_references(r) != *r {
            return fail("reference_used", "outside the signal envelope".into());
        }
        Ok(())
    }

    fn validate_output(&self, pwm: &Range) -> Result<(), ConfigError> {
        let o = &self.output;
        for (i, v) in o.pwm.iter().enumerate() {
            pwm.check(&format!("output.pwm[{i}]"), *v)?;
        }
        let e = &self.design.config.estimator;
        let omega = Range::new(e.alpha_min, e.alpha_max);
        omega.check("output.alpha_hat_pitch", o.alpha_hat_pitch)?;
        omega.check("output.alpha_hat_roll", o.alpha_hat_roll)?;
        let unit = Range::new(0.0, 1.0);
        for (j, (bp, br)) in o.beta_pitch.iter().zip(&o.beta_roll).enumerate() {
            unit.check(&format!("output.beta_pitch[{j}]"), *bp)?;
            unit.check(&format!("output.beta_roll[{j}]"), *br)?;
        }
        let rest = [o.u_theta, o.u_phi, o.u_z, o.u_psi, o.theta_ref, o.phi_ref];
        if rest.iter().any(|v| !v.is_finite()) {
            return Err(ConfigError {
                field: "output".into(),
                message: format!("virtual inputs and attitude references {rest:?} must be finite"),
            });
        }
        Ok(())
    }
}

/// Measurements conditioned into the envelope; NaN becomes 0.
#[inline]
fn conditioned_measurements(m: &Measurements) -> Measurements {
    let (p, v, a, w) = (
        limits::POSITION,
        limits::VELOCITY,
        limits::ANGLE,
        limits::RATE,
    );
    Measurements {
        x: p.condition(m.x, 0.0),
        y: p.condition(m.y, 0.0),
        z: p.condition(m.z, 0.0),
        vx: v.condition(m.vx, 0.0),
        vy: v.condition(m.vy, 0.0),
        vz: v.condition(m.vz, 0.0),
        theta: a.condition(m.theta, 0.0),
        phi: a.condition(m.phi, 0.0),
        psi: a.condition(m.psi, 0.0),
        theta_dot: w.condition(m.theta_dot, 0.0),
        phi_dot: w.condition(m.phi_dot, 0.0),
        psi_dot: w.condition(m.psi_dot, 0.0),
    }
}

/// References conditioned into the envelope; NaN becomes 0.
#[inline]
fn conditioned_references(r: &References) -> References {
    let (p, v, acc) = (limits::POSITION, limits::VELOCITY, limits::ACCELERATION);
    References {
        x: p.condition(r.x, 0.0),
        y: p.condition(r.y, 0.0),
        z: p.condition(r.z, 0.0),
        psi: limits::ANGLE.condition(r.psi, 0.0),
        vx: v.condition(r.vx, 0.0),
        vy: v.condition(r.vy, 0.0),
        ax: acc.condition(r.ax, 0.0),
        ay: acc.condition(r.ay, 0.0),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wrap_angle_takes_the_short_way() {
        assert!((wrap_angle(2.0 * PI - 0.1) + 0.1).abs() < 1e-12);
        assert!((wrap_angle(-2.0 * PI + 0.1) - 0.1).abs() < 1e-12);
        assert_eq!(wrap_angle(PI), PI);
        assert_eq!(wrap_angle(-PI), PI);
    }

    /// At rest at the start corner of the square, with the reference there too.
    fn hover_at_the_corner() -> (Measurements, References) {
        let m = Measurements {
            x: -0.5,
            y: -0.5,
            z: 0.45,
            ..Default::default()
        };
        let r = References {
            x: -0.5,
            y: -0.5,
            z: 0.45,
            ..Default::default()
        };
        (m, r)
    }

    #[test]
    fn conditioning_is_reported_once_per_take_and_only_when_it_happens() {
        let (hover_corner, r) = hover_at_the_corner();
        let mut c = Controller::new(&ControllerConfig::default()).unwrap();
        for _ in 0..2000 {
            c.step(&hover_corner, &r);
        }
        assert!(
            c.take_conditioning().is_empty(),
            "nothing to condition in hover"
        );
        // Forgetting without excitation: p grows by 1.005 per sample from 1e9 to p_max = 1e12.
        let mut cfg = ControllerConfig::default();
        cfg.estimator.forgetting = 10.0;
        let mut c = Controller::new(&cfg).unwrap();
        for _ in 0..1300 {
            c.step(&hover_corner, &r);
        }
        assert!(c.take_conditioning().is_empty(), "p is still below p_max");
        for _ in 0..200 {
            c.step(&hover_corner, &r);
        }
        assert_eq!(c.take_conditioning(), Conditioning::COVARIANCE_AT_BOUND);
        assert!(c.take_conditioning().is_empty(), "taking clears it");
        // A measurement outside the envelope (and a NaN) is clamped, and said so.
        let far = Measurements {
            x: 1e308,
            vy: f64::NAN,
            ..hover_corner
        };
        c.step(&far, &r);
        let taken = c.take_conditioning();
        assert!(taken.contains(Conditioning::INPUT_CLAMPED), "{taken:?}");
        assert!(taken.describe().contains("clamped"));
    }

    #[test]
    fn hover_start_is_bumpless() {
        let cfg = ControllerConfig::default();
        let mut c = Controller::new(&cfg).unwrap();
        let (m, r) = hover_at_the_corner();
        let hover = cfg.vehicle.hover_pwm();
        let out = *c.step(&m, &r);
        for p in out.pwm {
            assert!((p - hover).abs() < 1e-12, "{p} vs {hover}");
        }
    }
}
