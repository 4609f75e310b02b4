//! Candidate controllers and their blending (eqs. 10–13).
//!
//! Each candidate j owns a subset Ω_j = [a_j − b_j, a_j + b_j] of α = 1/J and a gain k_j. The bump
//! ψ_j(α) = ψ((α − a_j)/b_j) is zero outside Ω_j, weights β_j = ψ_j / Σψ, and the applied gain is
//! Σ β_j k_j. Fixed-size storage keeps the control step free of heap allocation.

use super::axis_model::Gain;
use super::delay::{DelayedGain, InFlightGain, MAX_DELAY_SAMPLES};

/// Most candidates a configuration may hold (the paper uses 7).
pub const MAX_CANDIDATES: usize = 16;

/// Smooth bump ψ(x) = exp(−1/(1−x²)) on |x| < 1, zero elsewhere (eq. 11).
#[inline]
pub fn bump(x: f64) -> f64 {
    let d = 1.0 - x * x;
    if d > 0.0 {
        (-1.0 / d).exp()
    } else {
        0.0
    }
}

/// The candidate set: subsets (as centre a_j, half-width b_j) and gains, in state order.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct CandidateSet {
    count: usize,
    centre: [f64; MAX_CANDIDATES],
    half_width: [f64; MAX_CANDIDATES],
    gain: [Gain; MAX_CANDIDATES],
    /// Each gain on the state augmented with the commands in flight (the gain itself without
    /// delay): what the controller blends.
    delayed: [DelayedGain; MAX_CANDIDATES],
}

impl CandidateSet {
    /// Builds the set from subsets [min, max] and gains; the caller has validated both
    /// (count ≤ MAX_CANDIDATES, min < max).
    pub(crate) fn new(subsets: &[[f64; 2]], gains: &[Gain]) -> Self {
        debug_assert_eq!(subsets.len(), gains.len());
        let mut set = CandidateSet {
            count: subsets.len(),
            centre: [0.0; MAX_CANDIDATES],
            half_width: [0.0; MAX_CANDIDATES],
            gain: [[0.0; 4]; MAX_CANDIDATES],
            delayed: [DelayedGain::undelayed(&[0.0; 4]); MAX_CANDIDATES],
        };
        for (j, (s, k)) in subsets.iter().zip(gains).enumerate() {
            set.centre[j] = 0.5 * (s[0] + s[1]);
            set.half_width[j] = 0.5 * (s[1] - s[0]);
            set.gain[j] = *k;
            set.delayed[j] = DelayedGain::undelayed(k);
        }
        set
    }

    /// The same set with each candidate's gain augmented for a command delay:
    /// `augment(j, centre, gain)` gives candidate j's delayed gain.
    pub(crate) fn with_delay<E>(
        mut self,
        augment: impl Fn(usize, f64, &Gain) -> Result<DelayedGain, E>,
    ) -> Result<Self, E> {
        for j in 0..self.count {
            self.delayed[j] = augment(j, self.centre[j], &self.gain[j])?;
        }
        Ok(self)
    }

    pub fn len(&self) -> usize {
        self.count
    }

    pub fn is_empty(&self) -> bool {
        self.count == 0
    }

    pub fn centre(&self, j: usize) -> f64 {
        self.centre[j]
    }

    pub fn gain(&self, j: usize) -> &Gain {
        &self.gain[j]
    }

    /// Candidate j's gain on the state augmented with the commands in flight.
    pub fn delayed(&self, j: usize) -> &DelayedGain {
        &self.delayed[j]
    }

    /// Writes β_j(α) into `beta[..len]` (zeros beyond). Where Σψ = 0 (α̂ exactly on the outer
    /// edge of Ω, or outside it) the candidate with the nearest centre gets weight 1, so the
    /// blended gain is always one the designer chose.
    pub fn weights(&self, alpha: f64, beta: &mut [f64; MAX_CANDIDATES]) {
        let n = self.count;
        let mut total = 0.0;
        let subsets = self.centre.iter().zip(&self.half_width);
        for (b, (a, w)) in beta[..n].iter_mut().zip(subsets) {
            *b = bump((alpha - a) / w);
            total += *b;
        }
        beta[n..].fill(0.0);
        if total > 0.0 {
            for b in &mut beta[..n] {
                *b /= total;
            }
        } else {
            let nearest = (0..n)
                .min_by(|&i, &j| {
                    (alpha - self.centre[i])
                        .abs()
                        .total_cmp(&(alpha - self.centre[j]).abs())
                })
                .unwrap_or(0);
            beta[nearest] = 1.0;
        }
    }

    /// Σ β_j k_j for given weights: the state part of the (delayed) gains.
    pub fn blend(&self, beta: &[f64; MAX_CANDIDATES]) -> Gain {
        let mut k = [0.0; 4];
        for (b, gain) in beta.iter().zip(&self.delayed[..self.count]) {
            for (ki, kj) in k.iter_mut().zip(&gain.state) {
                *ki += b * kj;
            }
        }
        k
    }

    /// Σ β_j k_j on the first `d` commands in flight.
    pub fn blend_in_flight(&self, beta: &[f64; MAX_CANDIDATES], d: usize) -> InFlightGain {
        let mut k = [0.0; MAX_DELAY_SAMPLES];
        for (b, gain) in beta.iter().zip(&self.delayed[..self.count]) {
            for (ki, kj) in k[..d].iter_mut().zip(&gain.in_flight[..d]) {
                *ki += b * kj;
            }
        }
        k
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::ControllerConfig;

    fn paper_set() -> CandidateSet {
        ControllerConfig::default().validated().unwrap().candidates
    }

    #[test]
    fn bump_is_zero_outside_and_positive_inside() {
        assert_eq!(bump(1.0), 0.0);
        assert_eq!(bump(-1.0), 0.0);
        assert_eq!(bump(2.5), 0.0);
        assert!((bump(0.0) - (-1.0f64).exp()).abs() < 1e-15);
        assert!(bump(0.999) > 0.0);
    }

    #[test]
    fn weights_sum_to_one_and_vanish_outside_their_subset() {
        let set = paper_set();
        let mut beta = [0.0; MAX_CANDIDATES];
        let mut alpha = 0.0;
        while alpha <= 50.0 {
            set.weights(alpha, &mut beta);
            let sum: f64 = beta.iter().sum();
            assert!((sum - 1.0).abs() < 1e-12, "sum {sum} at α = {alpha}");
            for (j, &b) in beta.iter().enumerate().take(set.len()) {
                let inside = (alpha - set.centre(j)).abs() < set.half_width[j];
                if !inside && alpha > 0.0 && alpha < 50.0 {
                    assert_eq!(b, 0.0, "β_{} at α = {alpha}", j + 1);
                }
                assert!(b >= 0.0);
            }
            alpha += 0.01;
        }
    }

    #[test]
    fn weights_are_continuous_inside_omega() {
        let set = paper_set();
        let (mut a, mut b) = ([0.0; MAX_CANDIDATES], [0.0; MAX_CANDIDATES]);
        let h = 1e-6;
        let mut alpha = 0.05;
        while alpha < 49.95 {
            set.weights(alpha, &mut a);
            set.weights(alpha + h, &mut b);
            let jump = a
                .iter()
                .zip(&b)
                .map(|(x, y)| (x - y).abs())
                .fold(0.0, f64::max);
            assert!(jump < 1e-3, "jump {jump} at α = {alpha}");
            alpha += 0.037;
        }
    }

    #[test]
    fn at_the_centre_of_a_lone_subset_the_weight_is_one() {
        let set = paper_set();
        let mut beta = [0.0; MAX_CANDIDATES];
        // α = 4: only Ω1 = [0, 10] contains it (Ω2 starts at 7).
        set.weights(4.0, &mut beta);
        assert_eq!(beta[0], 1.0);
        let k = set.blend(&beta);
        assert_eq!(k, *set.gain(0));
    }

    #[test]
    fn sum_of_bumps_zero_falls_back_to_nearest_centre() {
        let set = paper_set();
        let mut beta = [0.0; MAX_CANDIDATES];
        set.weights(0.0, &mut beta);
        assert_eq!(beta[0], 1.0);
        set.weights(50.0, &mut beta);
        assert_eq!(beta[6], 1.0);
        assert_eq!(beta.iter().sum::<f64>(), 1.0);
    }
}
