//! Dryden turbulence, low-altitude forms of MIL-F-8785C (identical to MIL-HDBK-1797's, which
//! writes L_u = 2L_v and 2L_w where MIL-F-8785C writes L_v = L_u and L_w):
//!
//! - H_u(s) = σ_u √(2L_u/(πV)) / (1 + (L_u/V)s)
//! - H_v(s) = σ_v √(L_v/(πV)) (1 + √3 (L_v/V)s) / (1 + (L_v/V)s)²   (H_w alike with L_w, σ_w)
//!
//! with h in ft: L_w = h, L_u = L_v = h/(0.177 + 0.000823h)^1.2, σ_w = 0.1 W20,
//! σ_u = σ_v = σ_w/(0.177 + 0.000823h)^0.4. h is held in [10, 1000] ft, the forms' range.
//!
//! Discretisation is exact for the sampled process: each filter is run on a state scaled to
//! unit stationary covariance, x_{k+1} = Φ x_k + L n_k with Φ = e^{A Ts} and L Lᵀ = I − Φ Φᵀ
//! (the stationary covariance equation), n_k standard normal from a seeded ChaCha8. The state
//! starts in the stationary distribution, so the turbulence is stationary from t = 0.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};
use serde::{Deserialize, Serialize};

const FT: f64 = 0.3048;
/// The low-altitude forms' altitude range, ft.
const H_MIN_FT: f64 = 10.0;
const H_MAX_FT: f64 = 1000.0;
/// Slowest advection speed of the frozen turbulence, m/s (keeps L/V finite for W20 → 0).
pub const MIN_ADVECTION_SPEED: f64 = 1.0;

/// Scale lengths (m) and intensities (m/s) of the three components at altitude `z` (m) for a
/// wind speed `w20` (m/s) at 6 m (20 ft).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Scales {
    /// [L_u, L_v, L_w], m.
    pub length: [f64; 3],
    /// [σ_u, σ_v, σ_w], m/s.
    pub sigma: [f64; 3],
}

impl Scales {
    pub fn low_altitude(z: f64, w20: f64) -> Self {
        let h = (z / FT).clamp(H_MIN_FT, H_MAX_FT);
        let d = 0.177 + 0.000823 * h;
        let l_uv = h / d.powf(1.2) * FT;
        let sigma_w = 0.1 * w20;
        let sigma_uv = sigma_w / d.powf(0.4);
        Scales {
            length: [l_uv, l_uv, h * FT],
            sigma: [sigma_uv, sigma_uv, sigma_w],
        }
    }

    /// The held altitude the forms use for `z`, m (what the cache is keyed on).
    pub fn held_altitude(z: f64) -> f64 {
        (z / FT).clamp(H_MIN_FT, H_MAX_FT) * FT
    }
}

/// Exact one-sample transition of the unit-variance first-order (u) and second-order (v, w)
/// shaping filters for a time constant T = L/V and sample period Ts.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
struct Transition {
    /// u: x ← a x + b n.
    a: f64,
    b: f64,
    /// v and w: Φ and the lower Cholesky factor of I − ΦΦᵀ, row major.
    phi: [[[f64; 2]; 2]; 2],
    chol: [[[f64; 2]; 2]; 2],
}

impl Transition {
    fn new(scales: &Scales, v: f64, ts: f64) -> Self {
        let tau = |l: f64| ts * v / l;
        let a = (-tau(scales.length[0])).exp();
        let mut phi = [[[0.0; 2]; 2]; 2];
        let mut chol = [[[0.0; 2]; 2]; 2];
        for (i, l) in [scales.length[1], scales.length[2]].into_iter().enumerate() {
            // A double pole at −1/T; on the scaled state e^{A Ts} = e^{−τ}[[1+τ, τ], [−τ, 1−τ]].
            let t = tau(l);
            let e = (-t).exp();
            let p = [[e * (1.0 + t), e * t], [-e * t, e * (1.0 - t)]];
            let q00 = 1.0 - (p[0][0] * p[0][0] + p[0][1] * p[0][1]);
            let q01 = -(p[0][0] * p[1][0] + p[0][1] * p[1][1]);
            let q11 = 1.0 - (p[1][0] * p[1][0] + p[1][1] * p[1][1]);
            let l00 = q00.max(0.0).sqrt();
            let l10 = if l00 > 0.0 { q01 / l00 } else { 0.0 };
            let l11 = (q11 - l10 * l10).max(0.0).sqrt();
            phi[i] = p;
            chol[i] = [[l00, 0.0], [l10, l11]];
        }
        Transition {
            a,
            b: (1.0 - a * a).max(0.0).sqrt(),
            phi,
            chol,
        }
    }
}

/// The turbulence generator: seeded, with the filters' states and the cached transition.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Dryden {
    w20: f64,
    sample_period: f64,
    rng: ChaCha8Rng,
    /// Scaled filter states: u, then v and w (two each).
    u: f64,
    vw: [[f64; 2]; 2],
    /// Altitude (held into the forms' range) the transition was computed for.
    altitude: f64,
    sigma: [f64; 3],
    transition: Transition,
}

impl Dryden {
    pub fn new(w20: f64, sample_period: f64, seed: u64, z: f64) -> Self {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let mut draw = || StandardNormal.sample(&mut rng);
        let (u, vw) = (draw(), [[draw(), draw()], [draw(), draw()]]);
        let altitude = Scales::held_altitude(z);
        let scales = Scales::low_altitude(altitude, w20);
        Dryden {
            w20,
            sample_period,
            rng,
            u,
            vw,
            altitude,
            sigma: scales.sigma,
            transition: Transition::new(&scales, Self::advection(w20), sample_period),
        }
    }

    /// Taylor's frozen turbulence: the vehicle hovers, so the mean wind carries the gust field
    /// past it at the wind speed (never slower than [`MIN_ADVECTION_SPEED`]).
    fn advection(w20: f64) -> f64 {
        w20.max(MIN_ADVECTION_SPEED)
    }

    /// [u, v, w] in m/s (longitudinal, lateral, vertical) of the current sample.
    pub fn components(&self) -> [f64; 3] {
        let s = self.sigma;
        let second = |x: &[f64; 2], sigma: f64| 0.5 * sigma * (x[0] + 3f64.sqrt() * x[1]);
        [
            s[0] * self.u,
            second(&self.vw[0], s[1]),
            second(&self.vw[1], s[2]),
        ]
    }

    /// Advances one sample period; the scales follow the altitude `z` (m) of the new sample.
    pub fn step(&mut self, z: f64) {
        let altitude = Scales::held_altitude(z);
        if altitude != self.altitude {
            let scales = Scales::low_altitude(altitude, self.w20);
            self.sigma = scales.sigma;
            self.transition =
                Transition::new(&scales, Self::advection(self.w20), self.sample_period);
            self.altitude = altitude;
        }
        let tr = &self.transition;
        let n: [f64; 5] = std::array::from_fn(|_| StandardNormal.sample(&mut self.rng));
        self.u = tr.a * self.u + tr.b * n[0];
        for (i, x) in self.vw.iter_mut().enumerate() {
            let (p, l) = (&tr.phi[i], &tr.chol[i]);
            let (n0, n1) = (n[1 + 2 * i], n[2 + 2 * i]);
            *x = [
                p[0][0] * x[0] + p[0][1] * x[1] + l[0][0] * n0,
                p[1][0] * x[0] + p[1][1] * x[1] + l[1][0] * n0 + l[1][1] * n1,
            ];
        }
    }

    /// Finite states (for restored FMU states).
    pub fn is_finite(&self) -> bool {
        self.u.is_finite() && self.vw.iter().flatten().all(|v| v.is_finite())
    }

    /// Checks a restored generator's cached values against what its parameters give: built for
    /// this W20 and sample period, at an altitude in the forms' range, with the intensities and
    /// the filter transition recomputed from these (both are cached only to spare the work).
    pub fn check_derived(&self, w20: f64, sample_period: f64) -> Result<(), &'static str> {
        if self.w20 != w20 || self.sample_period != sample_period {
            return Err("built for another W20 or sample period than the configuration's");
        }
        if !(H_MIN_FT * FT..=H_MAX_FT * FT).contains(&self.altitude) {
            return Err("altitude outside the forms' range [10, 1000] ft");
        }
        let scales = Scales::low_altitude(self.altitude, w20);
        if self.sigma != scales.sigma {
            return Err("intensities differ from the ones its parameters give");
        }
        let transition = Transition::new(&scales, Self::advection(w20), sample_period);
        if self.transition != transition {
            return Err("filter transition differs from the one its parameters give");
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const FT_: f64 = 0.3048;

    #[test]
    fn scales_follow_the_handbook_at_100_ft() {
        // h = 100 ft, W20 = 30 kn (moderate): the formulas evaluated by hand.
        let w20 = 30.0 * 0.514444;
        let s = Scales::low_altitude(100.0 * FT_, w20);
        let d: f64 = 0.177 + 0.0823;
        assert!((s.length[2] - 100.0 * FT_).abs() < 1e-12);
        assert!((s.length[0] - 100.0 / d.powf(1.2) * FT_).abs() < 1e-9);
        assert!((s.sigma[2] - 1.543332).abs() < 1e-6);
        assert!((s.sigma[0] - 1.543332 / d.powf(0.4)).abs() < 1e-6);
        // Below 10 ft the forms are held at 10 ft.
        assert_eq!(
            Scales::low_altitude(0.45, w20),
            Scales::low_altitude(10.0 * FT_, w20)
        );
    }

    /// Over a long seeded run with Ts = T/10 (about 5e4 correlation times): the sample
    /// variance against σ², and the normalised autocorrelation at lags T and 2T.
    fn statistics(component: usize) -> (f64, f64, [f64; 2]) {
        let (w20, z) = (15.0, 20.0);
        let scales = Scales::low_altitude(z, w20);
        let t = scales.length[component] / w20;
        let ts = t / 10.0;
        let mut d = Dryden::new(w20, ts, 42, z);
        let n = 1_000_000;
        let xs: Vec<f64> = (0..n)
            .map(|_| {
                d.step(z);
                d.components()[component]
            })
            .collect();
        let var = xs.iter().map(|x| x * x).sum::<f64>() / n as f64;
        let rho = |lag: usize| {
            let cov = xs.iter().zip(&xs[lag..]).map(|(a, b)| a * b).sum::<f64>();
            cov / (n - lag) as f64 / var
        };
        (var, scales.sigma[component].powi(2), [rho(10), rho(20)])
    }

    #[test]
    fn longitudinal_variance_and_correlation_time_match_the_model() {
        // R_u(τ) = σ_u² e^{−τ/T}.
        let (var, sigma2, rho) = statistics(0);
        assert!(
            (var / sigma2 - 1.0).abs() < 0.03,
            "variance {var} vs {sigma2}"
        );
        assert!((rho[0] - (-1f64).exp()).abs() < 0.02, "ρ(T) = {}", rho[0]);
        assert!((rho[1] - (-2f64).exp()).abs() < 0.02, "ρ(2T) = {}", rho[1]);
    }

    #[test]
    fn lateral_and_vertical_variance_and_correlation_match_the_model() {
        // R(τ) = σ² (1 − τ/(2T)) e^{−τ/T}: e^{−1}/2 at T, 0 at 2T.
        for component in [1, 2] {
            let (var, sigma2, rho) = statistics(component);
            assert!(
                (var / sigma2 - 1.0).abs() < 0.03,
                "{component}: {var} vs {sigma2}"
            );
            assert!(
                (rho[0] - 0.5 * (-1f64).exp()).abs() < 0.02,
                "{component}: ρ(T) = {}",
                rho[0]
            );
            assert!(rho[1].abs() < 0.02, "{component}: ρ(2T) = {}", rho[1]);
        }
    }

    #[test]
    fn cached_values_that_disagree_with_the_parameters_are_refused() {
        let mut d = Dryden::new(12.3, 1e-3, 4, 1.0);
        for k in 0..50 {
            d.step(k as f64 * 2.0); // climbing: the scales follow
            assert_eq!(d.check_derived(12.3, 1e-3), Ok(()));
        }
        assert!(d.check_derived(12.4, 1e-3).is_err());
        assert!(d.check_derived(12.3, 2e-3).is_err());
        let edits: [fn(&mut Dryden); 4] = [
            |d| d.sigma[2] *= 20.0,
            |d| d.transition.chol[1][1][1] *= 20.0,
            |d| d.transition.a *= 0.5,
            |d| d.altitude = 1e6,
        ];
        for edit in edits {
            let mut bad = d.clone();
            edit(&mut bad);
            assert!(bad.check_derived(12.3, 1e-3).is_err(), "{bad:?}");
        }
    }

    #[test]
    fn same_seed_same_samples_other_seed_other_samples() {
        let run = |seed| {
            let mut d = Dryden::new(7.7, 1e-3, seed, 1.0);
            (0..1000)
                .map(|_| {
                    d.step(1.0);
                    d.components()
                })
                .collect::<Vec<_>>()
        };
        assert_eq!(run(3), run(3));
        assert_ne!(run(3), run(4));
    }
}
