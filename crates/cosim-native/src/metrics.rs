//! The sweep's metrics of one flight, computed as it flies: one [`FlightMetrics`] takes the
//! rows one by one and keeps a few sums, no per-step array. Names and definitions are those of
//! `flight_metrics` in packaging/cosim/metrics.py (the one definition; the fmpy path uses it):
//!
//! - `xy_rms`, `z_rms`: √(mean of ex² + ey²), √(mean of ez²) over the rows at t ≥ 1 s (NaN for a
//!   flight that ends before 1 s);
//! - `max_tilt`: the largest angle between body and world z, acos(clip(cos θ cos φ, −1, 1));
//! - `sat_fraction`: the fraction of rows where the controller saturated;
//! - `est_err_{pitch,roll}_{20,60,93}`: |estimate − true 1/J| at 20, 60 and 93 s (adaptive only);
//! - `divergence_time`: the first row beyond the limits (tilt > 1 rad, 5 m from the reference,
//!   a non-finite state), or the time of a refused step, whichever is first.
//!
//! numpy's `mean` sums pairwise; these sums are compensated (Neumaier), so the RMS errors may
//! differ from metrics.py's in the last bits, and `max_tilt` may too (numpy's own cos and arccos
//! against the C library's). tests/python/test_sweep_batch.py allows 4 units in the last place
//! for the RMS errors and 2 for `max_tilt`; over the robustness map's 1200 flights the largest
//! differences were 2 and 1. Every other metric is bit for bit the same.

/// The RMS errors leave out the first second (the start from hover).
pub const SETTLE: f64 = 1.0;
/// Tilt (rad) beyond which a flight has diverged.
pub const DIVERGENCE_TILT: f64 = 1.0;
/// Distance from the reference (m, horizontally or in z) beyond which a flight has diverged.
pub const DIVERGENCE_DISTANCE: f64 = 5.0;
/// The times of the estimate errors (s).
pub const ESTIMATE_TIMES: [f64; 3] = [20.0, 60.0, 93.0];

/// The recorded signals a flight's rows give the metrics, in this order after `time` (the
/// batch mode records them so, see `cosim-native --help`).
pub const SIGNALS: [&str; 11] = [
    "x",
    "y",
    "z",
    "x_ref_active",
    "y_ref_active",
    "z_ref_active",
    "theta",
    "phi",
    "alpha_hat_pitch",
    "alpha_hat_roll",
    "saturated",
];

/// A compensated sum (Neumaier): the exact sum rounded once, nearly, whatever the order.
#[derive(Debug, Clone, Copy, Default)]
struct Sum {
    sum: f64,
    compensation: f64,
}

impl Sum {
    fn add(&mut self, x: f64) {
        let t = self.sum + x;
        if t.is_finite() {
            self.compensation += if self.sum.abs() >= x.abs() {
                (self.sum - t) + x
            } else {
                (x - t) + self.sum
            };
        }
        self.sum = t;
    }

    fn value(&self) -> f64 {
        if self.sum.is_finite() {
            self.sum + self.compensation
        } else {
            self.sum
        }
    }
}

/// What is known of a flight's true parameters, for the estimate errors.
#[derive(Debug, Clone, Copy)]
pub struct Truth {
    pub alpha_pitch: f64,
    pub alpha_roll: f64,
    /// The estimators run (adaptive mode); else the estimate errors are NaN.
    pub estimating: bool,
}

/// The metrics of one flight, row by row.
#[derive(Debug, Clone)]
pub struct FlightMetrics {
    step: f64,
    truth: Truth,
    rows: usize,
    last_t: f64,
    settled: usize,
    xy: Sum,
    z: Sum,
    max_tilt: f64,
    saturated: f64,
    /// The row index of each estimate time, and the estimates (pitch, roll) in that row.
    at: [(usize, Option<(f64, f64)>); 3],
    last_estimates: (f64, f64),
    diverged_at: Option<f64>,
}

/// Python's `round` (half to even), as metrics.py's `value_at` rounds `when / step`.
fn row_of(when: f64, step: f64) -> usize {
    (when / step).round_ties_even() as usize
}

impl FlightMetrics {
    pub fn new(step: f64, truth: Truth) -> Self {
        FlightMetrics {
            step,
            truth,
            rows: 0,
            last_t: f64::NAN,
            settled: 0,
            xy: Sum::default(),
            z: Sum::default(),
            max_tilt: f64::NEG_INFINITY,
            saturated: 0.0,
            at: ESTIMATE_TIMES.map(|w| (row_of(w, step), None)),
            last_estimates: (f64::NAN, f64::NAN),
            diverged_at: None,
        }
    }

    /// One row: `time`, then the [`SIGNALS`] in their order.
    pub fn push(&mut self, row: &[f64]) {
        let [t, x, y, z, xr, yr, zr, theta, phi, ap, ar, sat] = row[..12] else {
            unreachable!("a row of 12 values")
        };
        let (ex, ey, ez) = (x - xr, y - yr, z - zr);
        let tilt = (theta.cos() * phi.cos()).clamp(-1.0, 1.0).acos();
        if t >= SETTLE {
            self.settled += 1;
            self.xy.add(ex * ex + ey * ey);
            self.z.add(ez * ez);
        }
        // np.max: NaN as soon as one value is NaN.
        if tilt.is_nan() || self.max_tilt.is_nan() {
            self.max_tilt = f64::NAN;
        } else if tilt > self.max_tilt {
            self.max_tilt = tilt;
        }
        self.saturated += sat;
        for (k, value) in self.at.iter_mut() {
            if *k == self.rows {
                *value = Some((ap, ar));
            }
        }
        self.last_estimates = (ap, ar);
        if self.diverged_at.is_none() {
            let bad = tilt > DIVERGENCE_TILT
                || ex.hypot(ey) > DIVERGENCE_DISTANCE
                || ez.abs() > DIVERGENCE_DISTANCE
                || ![x, y, z, theta, phi].iter().all(|v| v.is_finite());
            if bad {
                self.diverged_at = Some(t);
            }
        }
        self.rows += 1;
        self.last_t = t;
    }

    /// The metrics by name, in metrics.py's order; `stopped_at`: the time of a step the master
    /// refused (a divergence too).
    pub fn finish(&self, stopped_at: Option<f64>) -> Vec<(String, f64)> {
        let nan = f64::NAN;
        let mut divergence = stopped_at.unwrap_or(nan);
        let mut out = vec![
            ("xy_rms".to_string(), nan),
            ("z_rms".to_string(), nan),
            ("max_tilt".to_string(), nan),
            ("sat_fraction".to_string(), nan),
        ];
        let mut estimates = Vec::new();
        for (when, (k, value)) in ESTIMATE_TIMES.iter().zip(&self.at) {
            let (pitch, roll) = if self.rows == 0 || !self.truth.estimating {
                (nan, nan)
            } else {
                // metrics.value_at: the row at round(when/step), or the last row for `when` at
                // the end of the run; NaN if the run never got there.
                let found = match value {
                    Some(v) => Some(*v),
                    None if *k >= self.rows && *when <= self.last_t + self.step * 1.5 => {
                        Some(self.last_estimates)
                    }
                    None => None,
                };
                found.map_or((nan, nan), |(p, r)| {
                    (
                        (p - self.truth.alpha_pitch).abs(),
                        (r - self.truth.alpha_roll).abs(),
                    )
                })
            };
            estimates.push((format!("est_err_pitch_{when}"), pitch));
            estimates.push((format!("est_err_roll_{when}"), roll));
        }
        if self.rows > 0 {
            if self.last_t >= SETTLE {
                out[0].1 = (self.xy.value() / self.settled as f64).sqrt();
                out[1].1 = (self.z.value() / self.settled as f64).sqrt();
            }
            out[2].1 = self.max_tilt;
            out[3].1 = self.saturated / self.rows as f64;
            if let Some(seen) = self.diverged_at {
                // metrics.py: `not seen >= divergence` (NaN: no refused step).
                if divergence.is_nan() || seen < divergence {
                    divergence = seen;
                }
            }
        }
        out.extend(estimates);
        out.push(("divergence_time".to_string(), divergence));
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(t: f64, x: f64, theta: f64, sat: f64, estimate: f64) -> [f64; 12] {
        [
            t, x, 0.0, 0.0, 0.0, 0.0, 0.0, theta, 0.0, estimate, estimate, sat,
        ]
    }

    fn get(m: &[(String, f64)], name: &str) -> f64 {
        m.iter().find(|(n, _)| n == name).unwrap().1
    }

    #[test]
    fn known_answers_on_a_short_flight() {
        let truth = Truth {
            alpha_pitch: 40.0,
            alpha_roll: 50.0,
            estimating: true,
        };
        let mut m = FlightMetrics::new(0.5, truth);
        for k in 0..186 {
            let t = k as f64 * 0.5;
            m.push(&row(t, 0.03, 0.0, (k < 93) as u8 as f64, 25.0 + t));
        }
        let out = m.finish(None);
        assert!((get(&out, "xy_rms") - 0.03).abs() < 1e-15);
        assert_eq!(get(&out, "sat_fraction"), 0.5);
        assert_eq!(get(&out, "est_err_pitch_20"), 5.0);
        assert_eq!(get(&out, "est_err_roll_60"), 35.0);
        assert_eq!(get(&out, "est_err_pitch_93"), 77.5); // the last row, t = 92.5
        assert!(get(&out, "divergence_time").is_nan());
        let names: Vec<&str> = out.iter().map(|(n, _)| n.as_str()).collect();
        assert_eq!(names[4..6], ["est_err_pitch_20", "est_err_roll_20"]);
        assert_eq!(names.len(), 11);
    }

    #[test]
    fn divergence_is_the_first_row_beyond_the_limits_or_the_refused_step() {
        let truth = Truth {
            alpha_pitch: 1.0,
            alpha_roll: 1.0,
            estimating: false,
        };
        let mut m = FlightMetrics::new(0.1, truth);
        for k in 0..100 {
            let t = k as f64 * 0.1;
            m.push(&row(t, 0.0, if k >= 40 { 1.2 } else { 0.0 }, 0.0, 0.0));
        }
        assert_eq!(get(&m.finish(None), "divergence_time"), 4.0);
        assert_eq!(get(&m.finish(Some(3.0)), "divergence_time"), 3.0);
        assert!(get(&m.finish(None), "est_err_roll_20").is_nan());
        let empty = FlightMetrics::new(0.1, truth).finish(Some(0.0));
        assert!(get(&empty, "xy_rms").is_nan());
        assert_eq!(get(&empty, "divergence_time"), 0.0);
    }

    #[test]
    fn the_compensated_sum_is_exact_where_a_plain_one_drifts() {
        let mut s = Sum::default();
        for _ in 0..10 {
            s.add(0.1);
        }
        assert_eq!(s.value(), 1.0);
        s.add(f64::INFINITY);
        assert_eq!(s.value(), f64::INFINITY);
    }
}
