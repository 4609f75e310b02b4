//! The simulated vehicle: nonlinear quadrotor dynamics (eq. 2, optionally eq. 1's extra terms),
//! first-order actuators (eq. 3), fixed-step RK4, seeded measurement noise.

mod delay_line;
mod dynamics;
mod noise;

pub use delay_line::{DelayLine, MAX_IN_FLIGHT};
pub use dynamics::{derivative, derivative_in_wind, Coefficients, State, STATE_LEN};
pub use noise::{MeasurementNoise, NoiseConfig};

use crate::config::ConfigError;
use crate::params::VehicleParams;
use crate::signals::Measurements;
use serde::{Deserialize, Serialize};

/// Options beyond the simplified model of eq. 2 (all off by default, as in the paper's design).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ModelOptions {
    /// Rigid-body gyroscopic/inertial coupling of eq. 1, e.g. (Jy − Jz)ψ̇φ̇/Jx in θ̈.
    pub inertial_coupling: bool,
    /// Drag coefficients of eq. 1 [dθ, dφ, dψ, dx, dy, dz] in 1/s (0 = off).
    pub drag: [f64; 6],
}

/// Initial condition; thrusts default to hover (m g / 4 each).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct InitialState {
    pub position: [f64; 3],
    pub velocity: [f64; 3],
    /// [θ, φ, ψ] in rad.
    pub attitude: [f64; 3],
    pub rates: [f64; 3],
    /// Rotor thrusts in N; `None` means hover thrust.
    pub thrust: Option<[f64; 4]>,
}

impl Default for InitialState {
    fn default() -> Self {
        InitialState {
            position: [-0.5, -0.5, 0.45],
            velocity: [0.0; 3],
            attitude: [0.0; 3],
            rates: [0.0; 3],
            thrust: None,
        }
    }
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PlantConfig {
    /// The true vehicle (inertias here are the truth the controller does not know).
    pub vehicle: VehicleParams,
    pub options: ModelOptions,
    pub initial: InitialState,
    /// Longest RK4 sub-step, s; each `step` is split into equal sub-steps no longer than this.
    pub max_substep: f64,
    pub noise: NoiseConfig,
    /// Each command acts this long (s) after it is given, from the first step that starts
    /// then: the link, flight stack and ESCs between a controller and the rotors (0: at once).
    pub command_delay: f64,
}

impl Default for PlantConfig {
    fn default() -> Self {
        PlantConfig {
            vehicle: VehicleParams::default(),
            options: ModelOptions::default(),
            initial: InitialState::default(),
            max_substep: 5e-4,
            noise: NoiseConfig::default(),
            command_delay: 0.0,
        }
    }
}

impl PlantConfig {
    /// Every parameter in its range (`crate::limits`), naming the field.
    pub fn validate(&self) -> Result<(), ConfigError> {
        use crate::limits::*;
        self.vehicle.validate("vehicle")?;
        for (i, d) in self.options.drag.iter().enumerate() {
            DRAG.check(&format!("options.drag[{i}]"), *d)?;
        }
        let i = &self.initial;
        let groups = [
            ("position", i.position, POSITION),
            ("velocity", i.velocity, VELOCITY),
            ("attitude", i.attitude, ANGLE),
            ("rates", i.rates, RATE),
        ];
        for (name, values, range) in groups {
            for (k, v) in values.iter().enumerate() {
                range.check(&format!("initial.{name}[{k}]"), *v)?;
            }
        }
        if let Some(t) = i.thrust {
            for (k, v) in t.iter().enumerate() {
                THRUST.check(&format!("initial.thrust[{k}]"), *v)?;
            }
        }
        MAX_SUBSTEP.check("max_substep", self.max_substep)?;
        COMMAND_DELAY.check("command_delay", self.command_delay)?;
        self.noise.validate()
    }
}

/// Most RK4 sub-steps one [`Plant::try_step`] may take.
pub const MAX_SUBSTEPS: usize = 1_000_000;

/// The plant: state, parameters, held inputs, and the noisy measurement of the last step.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Plant {
    config: PlantConfig,
    coefficients: Coefficients,
    state: State,
    time: f64,
    noise: MeasurementNoise,
    measured: Measurements,
    /// Air velocity (world frame, m/s) held over each step; drag acts on v − wind.
    #[serde(default)]
    wind: [f64; 3],
    /// The commands given but not yet acting (`config.command_delay`).
    commands: DelayLine,
}

impl Plant {
    pub fn new(config: &PlantConfig) -> Result<Self, ConfigError> {
        config.validate()?;
        let mut p = Plant {
            state: dynamics::initial_state(config),
            coefficients: Coefficients::new(config),
            config: config.clone(),
            time: 0.0,
            noise: MeasurementNoise::new(&config.noise),
            measured: Measurements::default(),
            wind: [0.0; 3],
            commands: DelayLine::new(config.command_delay, [config.vehicle.hover_pwm(); 4]),
        };
        p.measured = p.noise.apply(&dynamics::true_measurements(&p.state));
        Ok(p)
    }

    pub fn config(&self) -> &PlantConfig {
        &self.config
    }

    pub fn state(&self) -> &State {
        &self.state
    }

    pub fn time(&self) -> f64 {
        self.time
    }

    /// Advances by `dt` with PWM `u` given (acting at once, or `command_delay` later), in
    /// ⌈dt / max_substep⌉ equal RK4 sub-steps, then samples the (noisy) measurement. A delay
    /// line too long for its storage holds the last acting command (see [`Plant::try_step`]).
    pub fn step(&mut self, u: &[f64; 4], dt: f64) {
        let acting = self.commands.pass(self.time, u, dt);
        let u = acting.unwrap_or(*self.commands.acting());
        self.advance(&u, dt);
    }

    fn advance(&mut self, u: &[f64; 4], dt: f64) {
        let n = (dt / self.config.max_substep).ceil().max(1.0);
        let h = dt / n;
        for _ in 0..n as usize {
            self.state = dynamics::rk4(&self.coefficients, &self.state, u, &self.wind, h);
        }
        self.time += dt;
        self.measured = self.noise.apply(&dynamics::true_measurements(&self.state));
    }

    /// [`Plant::step`] for hosts that take arbitrary steps and parameters (FMU, simulators):
    /// refuses a step that needs more than [`MAX_SUBSTEPS`] RK4 sub-steps, and reports a state
    /// that became non-finite (explicit RK4 diverges on absurdly stiff parameters).
    pub fn try_step(&mut self, u: &[f64; 4], dt: f64) -> Result<(), String> {
        let n = (dt / self.config.max_substep).ceil();
        let feasible = dt.is_finite() && dt > 0.0 && n <= MAX_SUBSTEPS as f64;
        if !feasible {
            return Err(format!(
                "a step of {dt:?} s with max_substep = {:?} s needs {n:e} RK4 sub-steps (at most {MAX_SUBSTEPS})",
                self.config.max_substep
            ));
        }
        let acting = self.commands.pass(self.time, u, dt)?;
        self.advance(&acting, dt);
        let measured_finite = self.measured.first_non_finite().is_none();
        if let Some(i) = self.state.iter().position(|v| !v.is_finite()) {
            return Err(format!(
                "the plant state became non-finite at t = {:?} s (state index {i}): the integration \
                 diverged; reduce max_substep or check stiff parameters (w, drag)",
                self.time
            ));
        }
        if !measured_finite {
            return Err(format!(
                "the measurement became non-finite at t = {:?} s",
                self.time
            ));
        }
        Ok(())
    }

    /// Checks that this plant (e.g. restored from a saved state) meets the invariants of one
    /// built by [`Plant::new`] and stepped by [`Plant::try_step`]: a valid configuration,
    /// the coefficients and noise settings it gives, and a finite state, time and measurement.
    /// The error names the field.
    pub fn validate(&self) -> Result<(), ConfigError> {
        let fail = |field: &str, message: &str| {
            Err(ConfigError {
                field: field.into(),
                message: message.into(),
            })
        };
        self.config.validate()?;
        if self.coefficients != Coefficients::new(&self.config) {
            return fail("coefficients", "differ from those the configuration gives");
        }
        if !self.noise.settings_are(&self.config.noise) {
            return fail("noise", "settings differ from the configuration");
        }
        if let Some(i) = self.state.iter().position(|v| !v.is_finite()) {
            return fail(&format!("state[{i}]"), "must be finite");
        }
        if !self.time.is_finite() {
            return fail("time", "must be finite");
        }
        for (i, w) in self.wind.iter().enumerate() {
            crate::limits::VELOCITY.check(&format!("wind[{i}]"), *w)?;
        }
        if self.commands.delay() != self.config.command_delay {
            return fail("commands", "delay differs from command_delay");
        }
        if let Err(e) = self.commands.check() {
            return fail("commands", &e);
        }
        if let Some(i) = self.measured.first_non_finite() {
            return fail(
                &format!("measured.{}", Measurements::NAMES[i]),
                "must be finite",
            );
        }
        Ok(())
    }

    /// Sets the air velocity (world frame, m/s) held over the next steps; each component must
    /// lie in `limits::VELOCITY`. Wind acts through the translational drag `options.drag[3..6]`
    /// only, so with those at 0 it has no effect.
    pub fn set_wind(&mut self, wind: [f64; 3]) -> Result<(), ConfigError> {
        // Formats the field name only on refusal: a host sets the wind every step.
        for (i, w) in wind.iter().enumerate() {
            if !crate::limits::VELOCITY.contains(*w) {
                crate::limits::VELOCITY.check(&format!("wind[{i}]"), *w)?;
            }
        }
        self.wind = wind;
        Ok(())
    }

    pub fn wind(&self) -> [f64; 3] {
        self.wind
    }

    /// Measurement taken at the end of the last step (with noise if configured).
    pub fn measurements(&self) -> &Measurements {
        &self.measured
    }

    /// Noise-free measurement of the current state.
    pub fn true_measurements(&self) -> Measurements {
        dynamics::true_measurements(&self.state)
    }

    /// Rotor thrusts T1..T4 in N.
    pub fn thrusts(&self) -> [f64; 4] {
        [
            self.state[12],
            self.state[13],
            self.state[14],
            self.state[15],
        ]
    }
}
