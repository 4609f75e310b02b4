//! Seeded Gaussian measurement noise: the same seed gives the same noise on every machine
//! (ChaCha8 is portable and specified).

use crate::config::ConfigError;
use crate::signals::Measurements;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};
use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct NoiseConfig {
    pub seed: u64,
    /// Standard deviations: position (m), velocity (m/s), angle (rad), rate (rad/s). 0 = none.
    pub position_std: f64,
    pub velocity_std: f64,
    pub angle_std: f64,
    pub rate_std: f64,
}

impl NoiseConfig {
    pub fn validate(&self) -> Result<(), ConfigError> {
        use crate::limits::*;
        for (name, v, range) in [
            ("position_std", self.position_std, NOISE_POSITION_STD),
            ("velocity_std", self.velocity_std, NOISE_VELOCITY_STD),
            ("angle_std", self.angle_std, NOISE_ANGLE_STD),
            ("rate_std", self.rate_std, NOISE_RATE_STD),
        ] {
            range.check(&format!("noise.{name}"), v)?;
        }
        Ok(())
    }

    fn is_off(&self) -> bool {
        self.position_std == 0.0
            && self.velocity_std == 0.0
            && self.angle_std == 0.0
            && self.rate_std == 0.0
    }
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MeasurementNoise {
    config: NoiseConfig,
    rng: ChaCha8Rng,
}

impl MeasurementNoise {
    pub fn new(config: &NoiseConfig) -> Self {
        MeasurementNoise {
            config: *config,
            rng: ChaCha8Rng::seed_from_u64(config.seed),
        }
    }

    /// Whether these are the settings `config` gives (the generator state is any).
    pub fn settings_are(&self, config: &NoiseConfig) -> bool {
        self.config == *config
    }

    /// Adds one draw of noise to each of the twelve channels (none drawn when all are off).
    pub fn apply(&mut self, truth: &Measurements) -> Measurements {
        let c = self.config;
        if c.is_off() {
            return *truth;
        }
        let stds = [c.position_std, c.velocity_std, c.angle_std, c.rate_std];
        let mut a = truth.to_array();
        for (i, v) in a.iter_mut().enumerate() {
            let std = stds[i / 3];
            if std > 0.0 {
                // Normal::new only fails for a negative/NaN std, which validate() excludes.
                *v += Normal::new(0.0, std)
                    .map(|n| n.sample(&mut self.rng))
                    .unwrap_or(0.0);
            }
        }
        Measurements::from_array(&a)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn same_seed_same_noise_other_seed_other_noise() {
        let cfg = NoiseConfig {
            seed: 7,
            position_std: 0.01,
            velocity_std: 0.02,
            angle_std: 0.001,
            rate_std: 0.003,
        };
        let truth = Measurements::default();
        let draw = |cfg: &NoiseConfig| {
            let mut n = MeasurementNoise::new(cfg);
            (0..100)
                .map(|_| n.apply(&truth).to_array())
                .collect::<Vec<_>>()
        };
        assert_eq!(draw(&cfg), draw(&cfg));
        assert_ne!(draw(&cfg), draw(&NoiseConfig { seed: 8, ..cfg }));
        // Sample standard deviation of x over many draws is close to the configured one.
        let mut n = MeasurementNoise::new(&cfg);
        let xs: Vec<f64> = (0..20_000).map(|_| n.apply(&truth).x).collect();
        let var = xs.iter().map(|x| x * x).sum::<f64>() / xs.len() as f64;
        assert!((var.sqrt() - 0.01).abs() < 5e-4, "std {}", var.sqrt());
    }
}
