//! The toy model: x' = gain * sin(u) - rate * x, y = x, count = steps taken.

use std::path::{Path, PathBuf};

use fmi2::{FmuModel, Interface, ModelError, VariableInfo};
use serde::{Deserialize, Serialize};

pub mod iface {
    use super::Toy;

    /// A fixed GUID: the toy has no model description file.
    pub const GUID: &str = "{b075ea88-2adb-51c3-aaae-05634bdf5d97}";

    // Value references overlap across types on purpose (FMI allows it).
    fmi2::declare! {
        /// Test model of crate fmi2: a first-order system with one integer counter.
        model Toy("toy") as s, config s.config, experiment(0.0, 1.0, 0.01);

        /// must be > 0
        VR_GAIN = 0 "gain": Real parameter fixed => s.gain;
        VR_RATE = 1 "rate": Real parameter tunable ["1/s"] => s.rate;
        VR_U = 2 "u": Real input continuous => s.u;
        VR_Y = 3 "y": Real output continuous after[VR_GAIN, VR_U] => s.x;
        VR_TWICE_GAIN = 4 "twice_gain": Real calculatedParameter fixed after[VR_GAIN]
            => s.twice_gain;
        VR_COUNT = 0 "count": Integer output discrete initial(exact) => s.count;
        /// do_step panics at this count
        VR_PANIC_AT = 1 "panic_at": Integer parameter tunable => s.panic_at;
        VR_ENABLED = 0 "enabled": Boolean parameter fixed => s.enabled;
        VR_LABEL = 0 "label": String parameter fixed;
    }
}
pub use iface::*;

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Toy {
    pub gain: f64,
    pub rate: f64,
    pub u: f64,
    pub x: f64,
    pub twice_gain: f64,
    pub count: i32,
    pub panic_at: i32,
    pub enabled: bool,
    pub resources: Option<PathBuf>,
}

fn finite(name: &str, v: f64) -> Result<f64, ModelError> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(ModelError::new(format!("{name} = {v}: must be finite")))
    }
}

impl Interface for Toy {
    const GUID: &'static str = GUID;
    const MODEL_IDENTIFIER: &'static str = MODEL_IDENTIFIER;

    fn variables() -> &'static [VariableInfo] {
        VARIABLES
    }

    fn get_real(&self, vr: u32) -> Result<f64, ModelError> {
        match vr {
            VR_GAIN => Ok(self.gain),
            VR_RATE => Ok(self.rate),
            VR_U => Ok(self.u),
            VR_Y => Ok(self.x),
            VR_TWICE_GAIN => Ok(self.twice_gain),
            _ => Err(ModelError::unknown_vr(vr)),
        }
    }

    fn set_real(&mut self, vr: u32, v: f64) -> Result<(), ModelError> {
        match vr {
            VR_GAIN => self.gain = finite("gain", v)?,
            VR_RATE => self.rate = finite("rate", v)?,
            VR_U => self.u = finite("u", v)?,
            _ => return Err(ModelError::unknown_vr(vr)),
        }
        Ok(())
    }

    /// The same judgement as `set_real`, so that a multi-value fmi2SetReal is all or nothing.
    fn check_real(&self, vr: u32, v: f64) -> Result<(), ModelError> {
        match vr {
            VR_GAIN => finite("gain", v).map(drop),
            VR_RATE => finite("rate", v).map(drop),
            VR_U => finite("u", v).map(drop),
            _ => Err(ModelError::unknown_vr(vr)),
        }
    }

    fn get_integer(&self, vr: u32) -> Result<i32, ModelError> {
        match vr {
            VR_COUNT => Ok(self.count),
            VR_PANIC_AT => Ok(self.panic_at),
            _ => Err(ModelError::unknown_vr(vr)),
        }
    }

    fn set_integer(&mut self, vr: u32, v: i32) -> Result<(), ModelError> {
        match vr {
            VR_PANIC_AT => self.panic_at = v,
            _ => return Err(ModelError::unknown_vr(vr)),
        }
        Ok(())
    }

    fn get_boolean(&self, vr: u32) -> Result<bool, ModelError> {
        match vr {
            VR_ENABLED => Ok(self.enabled),
            _ => Err(ModelError::unknown_vr(vr)),
        }
    }

    fn set_boolean(&mut self, vr: u32, v: bool) -> Result<(), ModelError> {
        match vr {
            VR_ENABLED => self.enabled = v,
            _ => return Err(ModelError::unknown_vr(vr)),
        }
        Ok(())
    }
}

impl FmuModel for Toy {
    fn instantiate(resources: Option<&Path>) -> Self {
        Toy {
            gain: 2.0,
            rate: 0.5,
            u: 0.25,
            x: 0.0,
            twice_gain: 4.0,
            count: 0,
            panic_at: -1,
            enabled: true,
            resources: resources.map(Path::to_path_buf),
        }
    }

    /// A toy that has stepped is past Initialization Mode: a restored state saying otherwise
    /// was tampered with.
    fn validate_restored(&self, phase: fmi2::Phase) -> Result<(), ModelError> {
        if phase == fmi2::Phase::InitializationMode && self.count > 0 {
            return Err(ModelError::new(format!(
                "count = {}: a state in InitializationMode has not stepped",
                self.count
            )));
        }
        Ok(())
    }

    fn exit_initialization(&mut self) -> Result<(), ModelError> {
        if self.gain <= 0.0 {
            return Err(ModelError::new(format!(
                "gain = {}: must be > 0",
                self.gain
            )));
        }
        self.twice_gain = 2.0 * self.gain;
        Ok(())
    }

    fn do_step(&mut self, t: f64, h: f64) -> Result<(), ModelError> {
        if self.count == self.panic_at {
            panic!("toy model panics at count {}", self.count);
        }
        if self.u.abs() > 100.0 {
            return Err(ModelError::new(format!(
                "u = {}: must be within [-100, 100] when stepping",
                self.u
            )));
        }
        if self.enabled {
            // Nonlinear and time-dependent so that any change of state shows in the bits.
            self.x +=
                h * (self.gain * self.u.sin() - self.rate * self.x) + 1e-3 * (t * self.x).cos();
        }
        self.count += 1;
        Ok(())
    }
}
