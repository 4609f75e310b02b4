//! Doubles in messages. `{}` on an f64 writes every digit of its decimal expansion (1e300 is a
//! 301-digit number, 5e-324 has 324 zeros), which buries the message; [`Compact`] keeps the
//! shortest round-trip digits and switches to exponent form where `{:?}` does.

use std::fmt;

/// Magnitudes shown in plain decimal; outside, exponent form (the thresholds of `{:?}`).
const PLAIN: std::ops::Range<f64> = 1e-4..1e16;

/// A value shown compactly: `1000`, `-0.2`, `1e300`, `1.5e-7`, `NaN`, `inf`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Compact(pub f64);

impl fmt::Display for Compact {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let v = self.0;
        let a = v.abs();
        if v.is_finite() && a != 0.0 && !PLAIN.contains(&a) {
            write!(f, "{v:e}")
        } else {
            write!(f, "{v}")
        }
    }
}

/// An optional value (a stop time, say): the value compactly, or `none`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CompactOption(pub Option<f64>);

impl fmt::Display for CompactOption {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.0 {
            Some(v) => Compact(v).fmt(f),
            None => f.write_str("none"),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn show(v: f64) -> String {
        Compact(v).to_string()
    }

    #[test]
    fn extremes_are_short_and_exact() {
        assert_eq!(show(1e300), "1e300");
        assert_eq!(show(-1e300), "-1e300");
        assert_eq!(show(f64::MAX), "1.7976931348623157e308");
        assert_eq!(show(5e-324), "5e-324");
        assert_eq!(show(1.5e-7), "1.5e-7");
        assert_eq!(show(1e16), "1e16");
        for v in [1e300, f64::MAX, 5e-324, 1.5e-7, -2.5e-300] {
            assert_eq!(show(v).parse::<f64>().unwrap(), v, "round trip of {v:e}");
        }
    }

    #[test]
    fn ordinary_values_stay_plain() {
        assert_eq!(show(1000.0), "1000");
        assert_eq!(show(-0.2), "-0.2");
        assert_eq!(show(0.0), "0");
        assert_eq!(show(1e-3), "0.001");
        assert_eq!(show(1e15), "1000000000000000");
        assert_eq!(show(f64::NAN), "NaN");
        assert_eq!(show(f64::NEG_INFINITY), "-inf");
        assert_eq!(CompactOption(None).to_string(), "none");
        assert_eq!(CompactOption(Some(1e20)).to_string(), "1e20");
    }
}
