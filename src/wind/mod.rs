//! Wind disturbance for the plant: steady wind, Dryden turbulence and discrete 1−cos gusts,
//! summed into one velocity of the air in the world frame (x, y, z up, m/s), sampled on a fixed
//! grid t_k = k Ts. Seeded: the same configuration gives the same samples on every machine.

pub mod dryden;
pub mod gust;

pub use dryden::{Dryden, Scales};
pub use gust::Gust;

use crate::config::ConfigError;
use serde::{Deserialize, Serialize};

/// 1 knot in m/s.
pub const KNOT: f64 = 0.514444;

/// Wind speed at 6 m (W20) of the handbook's turbulence levels, m/s: light, moderate, severe
/// (15, 30, 45 kn; MIL-F-8785C fig. 10 at low altitude).
pub const PRESET_W20: [f64; 3] = [15.0 * KNOT, 30.0 * KNOT, 45.0 * KNOT];

/// Most samples one [`Wind::try_advance_to`] may take.
pub const MAX_SAMPLES_PER_CALL: u64 = 1_000_000;

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct WindConfig {
    /// Steady wind, world frame, m/s.
    pub steady: [f64; 3],
    /// 0: W20 as given by `w20`; 1, 2, 3: light, moderate, severe ([`PRESET_W20`]).
    pub turbulence_level: i32,
    /// Wind speed at 6 m for level 0, m/s (0 = no turbulence).
    pub w20: f64,
    /// Direction of the turbulence's longitudinal axis in the x-y plane, rad from +x.
    pub heading: f64,
    pub seed: u64,
    /// Ts, s.
    pub sample_period: f64,
    /// Gusts along x, y, z.
    pub gusts: [Gust; 3],
}

impl Default for WindConfig {
    fn default() -> Self {
        WindConfig {
            steady: [0.0; 3],
            turbulence_level: 0,
            w20: 0.0,
            heading: 0.0,
            seed: 0,
            sample_period: 1e-3,
            gusts: [Gust::default(); 3],
        }
    }
}

impl WindConfig {
    pub fn validate(&self) -> Result<(), ConfigError> {
        use crate::limits::*;
        for (i, v) in self.steady.iter().enumerate() {
            WIND_SPEED.check(&format!("steady[{i}]"), *v)?;
        }
        if !(0..=3).contains(&self.turbulence_level) {
            return Err(ConfigError {
                field: "turbulence_level".into(),
                message: format!(
                    "{} is outside the allowed range [0, 3]",
                    self.turbulence_level
                ),
            });
        }
        W20.check("w20", self.w20)?;
        ANGLE.check("heading", self.heading)?;
        SAMPLE_PERIOD.check("sample_period", self.sample_period)?;
        for (i, g) in self.gusts.iter().enumerate() {
            g.validate(&format!("gusts[{i}]"))?;
        }
        Ok(())
    }

    /// The W20 the turbulence uses, m/s.
    pub fn effective_w20(&self) -> f64 {
        match self.turbulence_level {
            1..=3 => PRESET_W20[self.turbulence_level as usize - 1],
            _ => self.w20,
        }
    }
}

/// The wind generator: sample k at t_k = k Ts, held until the next.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Wind {
    config: WindConfig,
    /// `None` when W20 = 0 (no turbulence, no draws).
    turbulence: Option<Dryden>,
    /// Index of the current sample.
    k: u64,
    velocity: [f64; 3],
}

impl Wind {
    /// Sample 0, at t = 0 and altitude `z` (m).
    pub fn new(config: &WindConfig, z: f64) -> Result<Self, ConfigError> {
        config.validate()?;
        let w20 = config.effective_w20();
        let turbulence = (w20 > 0.0)
            .then(|| Dryden::new(w20, config.sample_period, config.seed, Self::altitude(z)));
        let mut w = Wind {
            config: config.clone(),
            turbulence,
            k: 0,
            velocity: [0.0; 3],
        };
        w.velocity = w.compose();
        Ok(w)
    }

    pub fn config(&self) -> &WindConfig {
        &self.config
    }

    /// Time of the current sample, s.
    pub fn time(&self) -> f64 {
        self.k as f64 * self.config.sample_period
    }

    /// Air velocity of the current sample, world frame, m/s.
    pub fn velocity(&self) -> [f64; 3] {
        self.velocity
    }

    /// An altitude input conditioned into the envelope (NaN counts as 0).
    fn altitude(z: f64) -> f64 {
        crate::limits::POSITION.condition(z, 0.0)
    }

    fn compose(&self) -> [f64; 3] {
        let c = &self.config;
        let t = self.time();
        let mut v = c.steady;
        if let Some(d) = &self.turbulence {
            let [u, lat, w] = d.components();
            let (s, co) = c.heading.sin_cos();
            v[0] += co * u - s * lat;
            v[1] += s * u + co * lat;
            v[2] += w;
        }
        for (vi, g) in v.iter_mut().zip(&c.gusts) {
            *vi += g.at(t);
        }
        v
    }

    /// Takes the next sample, at altitude `z` (m).
    pub fn step(&mut self, z: f64) {
        self.k += 1;
        if let Some(d) = &mut self.turbulence {
            d.step(Self::altitude(z));
        }
        self.velocity = self.compose();
    }

    /// Takes every sample up to `t_end` (within 1e-9 Ts, so a step of h = n Ts in floating
    /// point lands on its sample), refusing more than [`MAX_SAMPLES_PER_CALL`] of them.
    pub fn try_advance_to(&mut self, t_end: f64, z: f64) -> Result<(), String> {
        let ts = self.config.sample_period;
        let last = (t_end / ts + 1e-9).floor();
        let n = last - self.k as f64;
        if !(n.is_finite() && n <= MAX_SAMPLES_PER_CALL as f64) {
            return Err(format!(
                "reaching t = {t_end} s with sample_period = {ts} s needs {n:e} samples \
                 (at most {MAX_SAMPLES_PER_CALL} per step)"
            ));
        }
        for _ in 0..n.max(0.0) as u64 {
            self.step(z);
        }
        Ok(())
    }

    /// Checks a restored generator: a valid configuration, turbulence present exactly when
    /// W20 > 0, its cached intensities and filter transition as the configuration gives them,
    /// finite states and the velocity its state gives. The error names the field.
    pub fn validate(&self) -> Result<(), ConfigError> {
        let fail = |field: &str, message: &str| {
            Err(ConfigError {
                field: field.into(),
                message: message.into(),
            })
        };
        self.config.validate()?;
        if self.turbulence.is_some() != (self.config.effective_w20() > 0.0) {
            return fail("turbulence", "does not match w20");
        }
        if let Some(d) = &self.turbulence {
            if !d.is_finite() {
                return fail("turbulence", "state must be finite");
            }
            let c = &self.config;
            d.check_derived(c.effective_w20(), c.sample_period)
                .or_else(|m| fail("turbulence", m))?;
        }
        if self.velocity != self.compose() {
            return fail("velocity", "differs from the one the state gives");
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_is_calm_and_presets_set_w20() {
        let mut w = Wind::new(&WindConfig::default(), 0.45).unwrap();
        w.try_advance_to(10.0, 0.45).unwrap();
        assert_eq!(w.velocity(), [0.0; 3]);
        assert_eq!(w.time(), 10.0);
        let moderate = WindConfig {
            turbulence_level: 2,
            ..Default::default()
        };
        assert!((moderate.effective_w20() - 15.4333).abs() < 1e-3);
    }

    #[test]
    fn steady_plus_gust_without_turbulence_is_exact() {
        let mut cfg = WindConfig {
            steady: [1.0, -2.0, 0.5],
            ..Default::default()
        };
        cfg.gusts[1] = Gust {
            amplitude: 3.0,
            duration: 0.5,
            start: 1.0,
        };
        let mut w = Wind::new(&cfg, 1.0).unwrap();
        w.try_advance_to(1.25, 1.0).unwrap();
        assert_eq!(w.time(), 1.25);
        assert_eq!(w.velocity(), [1.0, 1.0, 0.5]);
    }

    #[test]
    fn same_seed_same_wind_and_turbulence_on_the_heading() {
        let cfg = WindConfig {
            turbulence_level: 2,
            seed: 9,
            heading: 0.7,
            ..Default::default()
        };
        let run = |cfg: &WindConfig| {
            let mut w = Wind::new(cfg, 0.45).unwrap();
            (1..=500)
                .map(|k| {
                    w.try_advance_to(k as f64 * 2e-3, 0.45).unwrap();
                    w.velocity()
                })
                .collect::<Vec<_>>()
        };
        assert_eq!(run(&cfg), run(&cfg));
        assert_ne!(
            run(&cfg),
            run(&WindConfig {
                seed: 10,
                ..cfg.clone()
            })
        );
        // Turning the longitudinal axis leaves the vertical component alone.
        let turned = run(&WindConfig {
            heading: -1.0,
            ..cfg.clone()
        });
        assert!(run(&cfg).iter().zip(&turned).all(|(a, b)| a[2] == b[2]));
    }

    #[test]
    fn bad_parameters_and_unbounded_steps_are_refused() {
        let e = Wind::new(
            &WindConfig {
                turbulence_level: 4,
                ..Default::default()
            },
            0.0,
        )
        .unwrap_err();
        assert_eq!(e.field, "turbulence_level");
        let mut cfg = WindConfig::default();
        cfg.gusts[2].duration = 0.0;
        assert_eq!(Wind::new(&cfg, 0.0).unwrap_err().field, "gusts[2].duration");
        let mut w = Wind::new(&WindConfig::default(), 0.0).unwrap();
        let e = w.try_advance_to(1e4, 0.0).unwrap_err();
        assert!(e.contains("samples"), "{e}");
    }
}
