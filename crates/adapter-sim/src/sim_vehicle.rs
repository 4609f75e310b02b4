//! The simulated vehicle: a [`PlantBackend`] with an arming switch and a clock. [`SimCore`] is
//! shared by the in-process [`SimVehicle`] (no sockets, deterministic) and by mac-sim-vehicle,
//! which serves it over MAVLink.

use crate::config::SimPhysics;
use crate::plant_backend::{self, PlantBackend};
use mac_adapter_core::vehicle::{LinkStats, ReadMode, ReadOutcome, Sample, Vehicle, VehicleError};
use mixing_adaptive::ConfigError;

/// Vehicle-side state: clock, arming, the plant.
pub struct SimCore {
    plant: Box<dyn PlantBackend>,
    dt: f64,
    k: u64,
    armed: bool,
    /// Physics is held until the first armed command when `hold_until_armed`.
    running: bool,
    pub last_pwm: [f64; 4],
}

impl SimCore {
    pub fn new(physics: &SimPhysics, dt: f64) -> Result<Self, ConfigError> {
        Ok(SimCore {
            plant: plant_backend::build(physics)?,
            dt,
            k: 0,
            armed: false,
            running: !physics.hold_until_armed.0,
            last_pwm: [0.0; 4],
        })
    }

    /// The current sample, stamped with the vehicle clock (µs).
    pub fn sample(&self) -> Sample {
        Sample {
            time_usec: self.time_usec(),
            measurements: self.plant.measurements(),
        }
    }

    pub fn time_usec(&self) -> u64 {
        (self.k as f64 * self.dt * 1e6).round() as u64
    }

    pub fn time(&self) -> f64 {
        self.k as f64 * self.dt
    }

    /// The vehicle's period (one plant step, one sample), s.
    pub fn dt(&self) -> f64 {
        self.dt
    }

    pub fn set_armed(&mut self, armed: bool) {
        self.armed = armed;
    }

    pub fn armed(&self) -> bool {
        self.armed
    }

    pub fn physics_running(&self) -> bool {
        self.running
    }

    pub fn thrusts(&self) -> [f64; 4] {
        self.plant.thrusts()
    }

    /// Applies a command for one period and advances the clock. A disarmed vehicle ignores
    /// thrust commands (the vehicle's own safety, independent of the adapter's).
    pub fn command(&mut self, pwm: &[f64; 4], armed_flag: bool) -> Result<(), String> {
        let pwm = if self.armed && armed_flag {
            *pwm
        } else {
            [0.0; 4]
        };
        if self.armed && armed_flag {
            self.running = true;
        }
        self.last_pwm = pwm;
        if self.running {
            self.plant.step(&pwm, self.dt)?;
        }
        self.k += 1;
        Ok(())
    }
}

/// The in-process vehicle: each `read` gives the plant's current sample, each `write` applies
/// the command and steps the plant by one period. Same result in real time and lockstep.
pub struct SimVehicle {
    physics: SimPhysics,
    dt: f64,
    core: Option<SimCore>,
    /// A sample is given once per write (the vehicle "sends one sample per period").
    pending: bool,
    /// A probe's answer: the plant's command delay, the only delay between this vehicle and
    /// the loop.
    round_trip: Option<f64>,
    stats: LinkStats,
}

impl SimVehicle {
    pub fn new(physics: &SimPhysics, dt: f64) -> Self {
        SimVehicle {
            physics: physics.clone(),
            dt,
            core: None,
            pending: true,
            round_trip: None,
            stats: LinkStats::default(),
        }
    }

    pub fn core(&self) -> Option<&SimCore> {
        self.core.as_ref()
    }

    fn core_mut(&mut self) -> Result<&mut SimCore, VehicleError> {
        self.core
            .as_mut()
            .ok_or_else(|| VehicleError::Io("simulation not configured".into()))
    }
}

impl Vehicle for SimVehicle {
    fn on_configure(&mut self, _lockstep: bool) -> Result<(), VehicleError> {
        let core =
            SimCore::new(&self.physics, self.dt).map_err(|e| VehicleError::Io(e.to_string()))?;
        self.core = Some(core);
        Ok(())
    }

    fn on_activate(&mut self) -> Result<(), VehicleError> {
        self.pending = true;
        Ok(())
    }

    fn on_deactivate(&mut self) -> Result<(), VehicleError> {
        Ok(())
    }

    fn read(&mut self, _t: f64, _dt: f64, _mode: ReadMode) -> Result<ReadOutcome, VehicleError> {
        if !std::mem::replace(&mut self.pending, false) {
            return Ok(ReadOutcome::Nothing);
        }
        self.stats.link.received += 1;
        Ok(ReadOutcome::New(self.core_mut()?.sample()))
    }

    fn send_pwm(
        &mut self,
        _t: f64,
        _dt: f64,
        pwm: &[f64; 4],
        armed: bool,
    ) -> Result<(), VehicleError> {
        self.core_mut()?
            .command(pwm, armed)
            .map_err(VehicleError::Io)?;
        self.stats.link.sent += 1;
        self.pending = true;
        Ok(())
    }

    fn request_arm(&mut self, arm: bool) -> Result<(), VehicleError> {
        self.core_mut()?.set_armed(arm);
        Ok(())
    }

    fn is_armed(&self) -> bool {
        self.core.as_ref().is_some_and(SimCore::armed)
    }

    fn stats(&self) -> LinkStats {
        self.stats
    }

    fn probe_round_trip(&mut self) -> Result<bool, VehicleError> {
        self.round_trip = Some(self.physics.plant.command_delay);
        Ok(true)
    }

    fn take_round_trip(&mut self) -> Option<f64> {
        self.round_trip.take()
    }
}
