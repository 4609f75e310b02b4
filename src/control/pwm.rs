//! Eq. 5: virtual inputs (uθ, uφ, uz, uψ) to the four rotor PWM commands, and back.

/// u1 = uθ + uψ + uz, u2 = −uθ + uψ + uz, u3 = uφ − uψ + uz, u4 = −uφ − uψ + uz.
#[inline]
pub fn mix(u_theta: f64, u_phi: f64, u_z: f64, u_psi: f64) -> [f64; 4] {
    [
        u_theta + u_psi + u_z,
        -u_theta + u_psi + u_z,
        u_phi - u_psi + u_z,
        -u_phi - u_psi + u_z,
    ]
}

/// Inverse of [`mix`]: the virtual inputs that a set of (possibly saturated) PWMs really applies.
#[inline]
pub fn unmix(u: &[f64; 4]) -> (f64, f64, f64, f64) {
    (
        0.5 * (u[0] - u[1]),
        0.5 * (u[2] - u[3]),
        0.25 * (u[0] + u[1] + u[2] + u[3]),
        0.25 * (u[0] + u[1] - u[2] - u[3]),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unmix_inverts_mix() {
        let (t, p, z, y) = (0.013, -0.021, 0.0286, 0.0042);
        let (t2, p2, z2, y2) = unmix(&mix(t, p, z, y));
        for (a, b) in [(t, t2), (p, p2), (z, z2), (y, y2)] {
            assert!((a - b).abs() < 1e-17);
        }
        assert_eq!(mix(0.0, 0.0, 0.5, 0.0), [0.5; 4]);
    }
}
