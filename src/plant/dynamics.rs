//! Equations of motion: state [x, y, z, vx, vy, vz, θ, φ, ψ, θ̇, φ̇, ψ̇, T1, T2, T3, T4].

use super::PlantConfig;
use crate::signals::Measurements;

pub const STATE_LEN: usize = 16;
pub type State = [f64; STATE_LEN];

pub(super) fn initial_state(cfg: &PlantConfig) -> State {
    let i = &cfg.initial;
    let v = &cfg.vehicle;
    let hover = v.m * v.g / 4.0;
    let thrust = i.thrust.unwrap_or([hover; 4]);
    let mut s = [0.0; STATE_LEN];
    s[0..3].copy_from_slice(&i.position);
    s[3..6].copy_from_slice(&i.velocity);
    s[6..9].copy_from_slice(&i.attitude);
    s[9..12].copy_from_slice(&i.rates);
    s[12..16].copy_from_slice(&thrust);
    s
}

/// The constants of the equations of motion, divided out once (the step path has no division).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Coefficients {
    inv_m: f64,
    g: f64,
    /// l/Jx, l/Jy, Kψ/Jz.
    torque: [f64; 3],
    /// (Jy−Jz)/Jx, (Jz−Jx)/Jy, (Jx−Jy)/Jz, or zeros without inertial coupling.
    coupling: [f64; 3],
    drag: [f64; 6],
    w: f64,
    k_thrust: f64,
}

impl Coefficients {
    pub fn new(cfg: &PlantConfig) -> Self {
        let p = &cfg.vehicle;
        let c = if cfg.options.inertial_coupling {
            1.0
        } else {
            0.0
        };
        Coefficients {
            inv_m: 1.0 / p.m,
            g: p.g,
            torque: [p.l / p.jx, p.l / p.jy, p.k_yaw / p.jz],
            coupling: [
                c * (p.jy - p.jz) / p.jx,
                c * (p.jz - p.jx) / p.jy,
                c * (p.jx - p.jy) / p.jz,
            ],
            drag: cfg.options.drag,
            w: p.w,
            k_thrust: p.k_thrust,
        }
    }
}

/// ṡ for PWM inputs `u` (eq. 1/2 and eq. 3) in still air.
#[inline]
pub fn derivative(k: &Coefficients, s: &State, u: &[f64; 4]) -> State {
    derivative_in_wind(k, s, u, &[0.0; 3])
}

/// ṡ with the air moving at `wind` (world frame, m/s): the translational drag acts on the
/// airspeed v − w. With zero wind, v − 0.0 is v exactly, so still air flies bit for bit as
/// [`derivative`] always did.
#[inline]
pub fn derivative_in_wind(k: &Coefficients, s: &State, u: &[f64; 4], wind: &[f64; 3]) -> State {
    let (theta, phi, psi) = (s[6], s[7], s[8]);
    let (dtheta, dphi, dpsi) = (s[9], s[10], s[11]);
    let (t1, t2, t3, t4) = (s[12], s[13], s[14], s[15]);
    let (sth, cth) = theta.sin_cos();
    let (sph, cph) = phi.sin_cos();
    let (sps, cps) = psi.sin_cos();
    let thrust_per_mass = (t1 + t2 + t3 + t4) * k.inv_m;
    let d = &k.drag;

    let mut ds = [0.0; STATE_LEN];
    ds[0] = s[3];
    ds[1] = s[4];
    ds[2] = s[5];
    ds[3] = thrust_per_mass * (sps * sph + cph * sth * cps) - d[3] * (s[3] - wind[0]);
    ds[4] = thrust_per_mass * (-sph * cps + cph * sth * sps) - d[4] * (s[4] - wind[1]);
    ds[5] = thrust_per_mass * cph * cth - k.g - d[5] * (s[5] - wind[2]);
    ds[6] = dtheta;
    ds[7] = dphi;
    ds[8] = dpsi;
    ds[9] = k.torque[0] * (t1 - t2) + k.coupling[0] * dpsi * dphi - d[0] * dtheta;
    ds[10] = k.torque[1] * (t3 - t4) + k.coupling[1] * dpsi * dtheta - d[1] * dphi;
    ds[11] = k.torque[2] * (t1 + t2 - t3 - t4) + k.coupling[2] * dtheta * dphi - d[2] * dpsi;
    for i in 0..4 {
        ds[12 + i] = k.w * (k.k_thrust * u[i] - s[12 + i]);
    }
    ds
}

#[inline]
fn axpy(s: &State, h: f64, k: &State) -> State {
    let mut out = *s;
    for (o, ki) in out.iter_mut().zip(k) {
        *o += h * ki;
    }
    out
}

/// One classical fourth-order Runge–Kutta step of length `h` with `u` and `wind` held.
#[inline]
pub fn rk4(c: &Coefficients, s: &State, u: &[f64; 4], wind: &[f64; 3], h: f64) -> State {
    let f = |s: &State| derivative_in_wind(c, s, u, wind);
    let k1 = f(s);
    let k2 = f(&axpy(s, 0.5 * h, &k1));
    let k3 = f(&axpy(s, 0.5 * h, &k2));
    let k4 = f(&axpy(s, h, &k3));
    let mut out = *s;
    for i in 0..STATE_LEN {
        out[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
    }
    out
}

pub(super) fn true_measurements(s: &State) -> Measurements {
    let mut a = [0.0; 12];
    a.copy_from_slice(&s[..12]);
    Measurements::from_array(&a)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plant::{Plant, PlantConfig};

    #[test]
    fn hover_is_an_equilibrium() {
        let cfg = PlantConfig::default();
        let mut p = Plant::new(&cfg).unwrap();
        let u = [cfg.vehicle.hover_pwm(); 4];
        for _ in 0..2000 {
            p.step(&u, 5e-4);
        }
        let m = p.measurements();
        assert!((m.z - 0.45).abs() < 1e-12 && m.vz.abs() < 1e-12, "{m:?}");
    }

    #[test]
    fn actuator_and_pitch_response_match_the_closed_form() {
        // From rest with hover thrust, a differential PWM step δ on rotors 1/2:
        // T1 − T2 = 2Kδ(1 − e^{−wt}), θ̈ = l(T1 − T2)/Jx.
        let cfg = PlantConfig::default();
        let v = cfg.vehicle;
        let mut p = Plant::new(&cfg).unwrap();
        let (h, delta) = (v.hover_pwm(), 1e-3);
        let t_end = 0.4;
        let n = 800;
        for _ in 0..n {
            p.step(&[h + delta, h - delta, h, h], t_end / n as f64);
        }
        let w = v.w;
        let c = 2.0 * v.k_thrust * delta * v.l / v.jx;
        // θ(t) = c [t²/2 − t/w + (1 − e^{−wt})/w²]
        let theta = c * (t_end * t_end / 2.0 - t_end / w + (1.0 - (-w * t_end).exp()) / (w * w));
        let got = p.true_measurements().theta;
        assert!(
            (got - theta).abs() < 1e-9 * theta.abs().max(1.0),
            "{got} vs {theta}"
        );
    }

    #[test]
    fn try_step_refuses_unbounded_work_and_reports_divergence() {
        let cfg = PlantConfig {
            max_substep: crate::limits::MAX_SUBSTEP.min,
            ..Default::default()
        };
        let mut p = Plant::new(&cfg).unwrap();
        let e = p.try_step(&[0.03; 4], 1.0).unwrap_err();
        assert!(e.contains("sub-steps"), "{e}");
        // The stiffest accepted actuator with the longest accepted sub-step: RK4 diverges.
        let mut stiff = PlantConfig::default();
        stiff.vehicle.w = crate::limits::BANDWIDTH.max;
        stiff.max_substep = crate::limits::MAX_SUBSTEP.max;
        let mut p = Plant::new(&stiff).unwrap();
        let e = (0..100).find_map(|_| p.try_step(&[0.03; 4], 1.0).err());
        assert!(e.is_some_and(|e| e.contains("non-finite")));
        let mut ok = Plant::new(&PlantConfig::default()).unwrap();
        assert!(ok.try_step(&[0.0286125; 4], 1e-3).is_ok());
    }

    #[test]
    fn steady_wind_drags_a_hovering_vehicle_to_the_wind_speed() {
        // Hover thrust, translational drag d, wind w along x: vx(t) = w (1 − e^{−d t}).
        let (d, w) = (0.3, 2.0);
        let cfg = PlantConfig {
            options: crate::plant::ModelOptions {
                inertial_coupling: false,
                drag: [0.0, 0.0, 0.0, d, d, d],
            },
            ..Default::default()
        };
        let mut p = Plant::new(&cfg).unwrap();
        p.set_wind([w, 0.0, 0.0]).unwrap();
        let u = [cfg.vehicle.hover_pwm(); 4];
        for _ in 0..4000 {
            p.step(&u, 5e-4);
        }
        let m = p.true_measurements();
        let expected = w * (1.0 - (-d * 2.0f64).exp());
        assert!((m.vx - expected).abs() < 1e-9, "{} vs {expected}", m.vx);
        assert!(m.vy.abs() < 1e-12 && m.vz.abs() < 1e-12);
        assert_eq!(p.set_wind([0.0, 1e4, 0.0]).unwrap_err().field, "wind[1]");
    }

    #[test]
    fn rk4_is_fourth_order() {
        // Halving the step must shrink the error ~16×; reference from a very fine run.
        let cfg = PlantConfig {
            initial: crate::plant::InitialState {
                attitude: [0.1, -0.05, 0.2],
                rates: [0.3, 0.2, -0.4],
                ..Default::default()
            },
            options: crate::plant::ModelOptions {
                inertial_coupling: true,
                drag: [0.1; 6],
            },
            ..Default::default()
        };
        let u = [0.03, 0.028, 0.029, 0.027];
        let coefficients = Coefficients::new(&cfg);
        let run = |h: f64| {
            let mut s = initial_state(&cfg);
            for _ in 0..(1.0 / h).round() as usize {
                s = rk4(&coefficients, &s, &u, &[0.0; 3], h);
            }
            s
        };
        let truth = run(1e-4);
        let err = |h| {
            let s = run(h);
            s.iter()
                .zip(&truth)
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max)
        };
        let ratio = err(0.02) / err(0.01);
        assert!(ratio > 12.0 && ratio < 20.0, "error ratio {ratio}");
    }
}
