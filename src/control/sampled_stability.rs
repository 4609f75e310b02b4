//! Is one loop stable, with a margin, as the controller samples it?
//!
//! Spectral radius < 1 alone is not enough: at fast sampling every slow pole sits just inside
//! the unit circle (the integrator's near 1 − 1e-4 at 2 kHz), so a fixed margin on the radius
//! would refuse good loops, while a pole ringing at the Nyquist frequency can sit at |z| = 0.95
//! and still be one step from instability. So the margin is on each pole's damping ratio ζ,
//! read from its continuous equivalent s = ln(z)/Ts: ζ ≥ [`MIN_DAMPING`] for every pole. For a
//! slow real pole (z near 1) this is just |z| < 1; for a ringing pole it asks |z| ≤
//! e^(−ζ·|arg z|/√(1−ζ²)).

use super::axis_model::{sampled_poles, Gain};
use super::delay::{delayed_poles, DelayedGain};
use nalgebra::Complex;
use std::f64::consts::PI;

/// Least damping ratio of any sampled pole. A pole with ζ = 0.05 still loses 27 % of its
/// amplitude per oscillation; below it the loop is barely stable. The paper's yaw loop crosses
/// it at Ts = 0.976 ms (ζ = 0.017 at 1 ms, with a pole at z = −0.95 ringing at 500 Hz, unstable
/// from Ts ≈ 1.02 ms: a 2 % longer period, or a fraction of a sample of delay). Every designed
/// loop at the default 0.5 ms has ζ ≥ 0.44, and every discrete design up to 10 ms ζ ≥ 0.26.
pub const MIN_DAMPING: f64 = 0.05;

/// Why a sampled loop is refused.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SampledLoopError {
    /// The closed-loop matrix overflowed (an absurd Ts or gain): unstable by definition.
    Overflow,
    /// Spectral radius ≥ 1.
    Unstable { spectral_radius: f64 },
    /// Stable, but a pole's damping ratio is below [`MIN_DAMPING`].
    BarelyStable {
        pole: Complex<f64>,
        damping: f64,
        frequency_hz: f64,
    },
}

/// Damping ratio of the continuous equivalent s = ln(z)/Ts of a sampled pole z (|z| < 1).
pub fn sampled_damping(z: Complex<f64>, ts: f64) -> f64 {
    if z.norm() < 1e-300 {
        return 1.0; // Deadbeat: gone after one sample.
    }
    let s = z.ln() / ts;
    -s.re / s.norm()
}

/// Ok if every pole of the sampled loop u = −kᵀx on the axis (σ, w) at period `ts` is inside
/// the unit circle with damping ratio ≥ [`MIN_DAMPING`].
pub fn check_sampled_loop(sigma: f64, w: f64, k: &Gain, ts: f64) -> Result<(), SampledLoopError> {
    let poles = sampled_poles(sigma, w, k, ts).ok_or(SampledLoopError::Overflow)?;
    judge_poles(&poles, ts)
}

/// [`check_sampled_loop`] for the loop augmented with `d` commands in flight, with its gain on
/// the augmented state (`control::delay`). Without delay it is [`check_sampled_loop`].
pub fn check_delayed_loop(
    sigma: f64,
    w: f64,
    k: &DelayedGain,
    ts: f64,
    d: usize,
) -> Result<(), SampledLoopError> {
    if d == 0 {
        return check_sampled_loop(sigma, w, &k.state, ts);
    }
    let poles = delayed_poles(sigma, w, k, ts, d).ok_or(SampledLoopError::Overflow)?;
    judge_poles(&poles, ts)
}

/// Every pole inside the unit circle with damping ratio ≥ [`MIN_DAMPING`].
pub fn judge_poles(poles: &[Complex<f64>], ts: f64) -> Result<(), SampledLoopError> {
    let spectral_radius = poles.iter().map(|z| z.norm()).fold(0.0, f64::max);
    if spectral_radius.is_nan() || spectral_radius >= 1.0 {
        return Err(SampledLoopError::Unstable { spectral_radius });
    }
    let (pole, damping) = poles.iter().map(|z| (*z, sampled_damping(*z, ts))).fold(
        (poles[0], f64::INFINITY),
        |a, b| if b.1 < a.1 { b } else { a },
    );
    if damping < MIN_DAMPING {
        let frequency_hz = pole.arg().abs() / (2.0 * PI * ts);
        return Err(SampledLoopError::BarelyStable {
            pole,
            damping,
            frequency_hz,
        });
    }
    Ok(())
}

impl SampledLoopError {
    /// The reason, as the end of a sentence starting with the loop's name.
    pub fn describe(&self, ts: f64) -> String {
        match self {
            SampledLoopError::Overflow => {
                format!("is unstable when sampled at Ts = {ts:?} s (the sampled model overflows)")
            }
            SampledLoopError::Unstable { spectral_radius } => format!(
                "is unstable when sampled at Ts = {ts:?} s (spectral radius {spectral_radius:.4} ≥ 1)"
            ),
            SampledLoopError::BarelyStable {
                pole,
                damping,
                frequency_hz,
            } => format!(
                "is barely stable when sampled at Ts = {ts:?} s: its pole z = {:.4}{:+.4}i \
                 (|z| = {:.4}) rings at {frequency_hz:.0} Hz with damping ratio {damping:.3} < \
                 {MIN_DAMPING} (a slightly longer period or a fraction of a sample of delay makes \
                 it unstable)",
                pole.re,
                pole.im,
                pole.norm()
            ),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::control::axis_model::design_axis_gain;

    #[test]
    fn damping_of_a_sampled_pole_is_that_of_its_continuous_pole() {
        // z = e^{s Ts} with s = ωn(−ζ + i√(1 − ζ²)).
        let ts = 1e-3;
        for (zeta, wn) in [(0.05f64, 300.0), (0.7, 1000.0), (1.0, 20.0)] {
            let s = Complex::new(-zeta * wn, wn * (1.0 - zeta * zeta).sqrt());
            let z = (s * ts).exp();
            assert!((sampled_damping(z, ts) - zeta).abs() < 1e-12, "ζ = {zeta}");
        }
        assert_eq!(sampled_damping(Complex::new(0.0, 0.0), ts), 1.0);
        // A Nyquist pole z = −r: s = (ln r + iπ)/Ts.
        let r: f64 = 0.9;
        let want = -r.ln() / (r.ln() * r.ln() + PI * PI).sqrt();
        assert!((sampled_damping(Complex::new(-r, 0.0), ts) - want).abs() < 1e-12);
    }

    #[test]
    fn paper_yaw_loop_passes_at_2_khz_rings_at_1_khz_and_is_unstable_at_500_hz() {
        let k = design_axis_gain(48000.0, 15.0, &[400.0, 0.0, 15000.0, 40.0], 2000.0).unwrap();
        assert_eq!(check_sampled_loop(48000.0, 15.0, &k, 5e-4), Ok(()));
        match check_sampled_loop(48000.0, 15.0, &k, 1e-3) {
            Err(SampledLoopError::BarelyStable {
                pole,
                damping,
                frequency_hz,
            }) => {
                assert!(pole.norm() < 1.0 && pole.re < -0.9, "{pole}");
                assert!(damping > 0.0 && damping < MIN_DAMPING);
                assert!((frequency_hz - 500.0).abs() < 1e-6);
            }
            other => panic!("{other:?}"),
        }
        assert!(matches!(
            check_sampled_loop(48000.0, 15.0, &k, 2e-3),
            Err(SampledLoopError::Unstable { spectral_radius }) if spectral_radius > 1.0
        ));
        assert_eq!(
            check_sampled_loop(48000.0, 15.0, &k, 1e100),
            Err(SampledLoopError::Overflow)
        );
    }
}
