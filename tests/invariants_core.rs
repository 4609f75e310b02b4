//! Property test of the core's safety invariants (README, "Safety invariants")
//! hold for random accepted configurations and random finite inputs, extreme ones included
//! (±1e308, ±f64::MAX, subnormals).
//!
//! After every sample: PWM finite and within [pwm_min, pwm_max]; α̂ in Ω; 0 ≤ p ≤ p_max;
//! filters, actuator model, integrators and virtual inputs finite, integrators within their
//! bound. After every held segment: `Controller::validate` accepts the live controller, i.e.
//! a controller stepped on any input meets exactly the invariants a restored one must meet.
//!
//! Bounded by default (30-50 s in a debug build on 2 cores); `INVARIANT_CASES` raises the number
//! of cases and `INVARIANT_SEED` picks the seed (printed, so a finding replays with
//! `INVARIANT_SEED=<seed> cargo test --test invariants_core`). packaging/fuzz_core.sh runs it
//! for a given number of minutes.

use mixing_adaptive::config::{CandidateDesign, EstimatorMethod, GainDesign, ReferenceSource};
use mixing_adaptive::limits;
use mixing_adaptive::{Controller, ControllerConfig, Measurements, References};
use proptest::prelude::*;
use proptest::test_runner::{Config, RngSeed, TestCaseError, TestRunner};

/// Cases in the bounded run (each is one configuration and up to 40 held input segments).
const DEFAULT_CASES: u32 = 128;
const DEFAULT_SEED: u64 = 0x6d69_7869_6e67; // "mixing"

fn env_u64(name: &str) -> Option<u64> {
    std::env::var(name).ok().map(|v| {
        v.parse()
            .unwrap_or_else(|_| panic!("{name} must be an unsigned integer, not {v:?}"))
    })
}

/// Any finite double, with the extremes an importer or a broken sensor can send.
fn finite_input() -> impl Strategy<Value = f64> {
    use proptest::num::f64 as f;
    prop_oneof![
        3 => -20.0..20.0f64,
        2 => f::POSITIVE | f::NEGATIVE | f::NORMAL | f::SUBNORMAL | f::ZERO,
        1 => prop_oneof![
            Just(1e308),
            Just(-1e308),
            Just(f64::MAX),
            Just(f64::MIN),
            Just(f64::MIN_POSITIVE),
            Just(-f64::MIN_POSITIVE),
            Just(5e-324),
            Just(-5e-324),
            Just(0.0),
            Just(-0.0),
            Just(1.7e308),
        ],
    ]
}

fn measurements() -> impl Strategy<Value = Measurements> {
    proptest::array::uniform12(finite_input()).prop_map(|a| Measurements::from_array(&a))
}

fn references() -> impl Strategy<Value = References> {
    proptest::array::uniform8(finite_input()).prop_map(|a| References {
        x: a[0],
        y: a[1],
        z: a[2],
        psi: a[3],
        vx: a[4],
        vy: a[5],
        ax: a[6],
        ay: a[7],
    })
}

/// Log-uniform in [lo, hi] (both > 0), with the ends themselves now and then.
fn log_range(lo: f64, hi: f64) -> impl Strategy<Value = f64> {
    prop_oneof![
        8 => (lo.ln()..=hi.ln()).prop_map(f64::exp).prop_map(move |v| v.clamp(lo, hi)),
        1 => Just(lo),
        1 => Just(hi),
    ]
}

/// A random configuration; most are accepted (those that are not are skipped by the test).
fn configuration() -> impl Strategy<Value = ControllerConfig> {
    let vehicle = (
        0.5..2.0f64,
        0.5..2.0f64,
        0.5..2.0f64,
        0.5..2.0f64,
        0.7..1.4f64,
    );
    let estimator = (
        prop_oneof![Just(0.0), 0.0..=limits::FORGETTING.max],
        log_range(1e3, limits::COVARIANCE.max),
        log_range(1.0, 1e3),
        0.0..=1.0f64,
    );
    let outer = (
        0.0..=limits::OUTER_GAIN.max,
        0.0..=limits::OUTER_GAIN.max,
        limits::ANGLE_LIMIT.min..=limits::ANGLE_LIMIT.max,
    );
    let modes = (
        any::<bool>(),
        1usize..=7,
        any::<bool>(),
        prop_oneof![9 => Just(CandidateDesign::Table), 1 => Just(CandidateDesign::Lqr)],
        log_range(1e-5, 1e-3),
        (-0.5..0.0f64, 0.1..5.0f64),
        // The discrete design at any rate down to 50 Hz (the paper's is refused above ~1 ms).
        prop_oneof![
            3 => Just(None),
            1 => log_range(1e-5, 2e-2).prop_map(Some),
        ],
        prop_oneof![
            Just(EstimatorMethod::LeastSquares),
            Just(EstimatorMethod::InstrumentalVariable)
        ],
    );
    (vehicle, estimator, outer, modes).prop_map(|(v, e, o, m)| {
        let mut c = ControllerConfig::default();
        c.vehicle.jx *= v.0;
        c.vehicle.jy *= v.1;
        c.vehicle.k_thrust *= v.2;
        c.vehicle.w *= v.3;
        c.vehicle.m *= v.4;
        c.estimator.forgetting = e.0;
        c.estimator.p_max = e.1;
        c.estimator.p0 = c.estimator.p0.min(e.1);
        c.estimator.lambda = e.2;
        c.estimator.alpha_hat0 = e.3 * c.estimator.alpha_max;
        c.outer.kp = o.0;
        c.outer.kd = o.1;
        c.outer.angle_limit = o.2;
        c.adaptive = m.0;
        c.fixed_candidate = m.1;
        c.reference = if m.2 {
            ReferenceSource::PaperSquare
        } else {
            ReferenceSource::Inputs
        };
        c.candidate_design = m.3;
        c.sample_period = m.4;
        if let Some(ts) = m.6 {
            c.design = GainDesign::Discrete;
            c.sample_period = ts;
        }
        c.estimator.method = m.7;
        c.pwm_min = m.5 .0;
        c.pwm_max = m.5 .1;
        c
    })
}

/// One input held for `repeat` samples (long holds let the covariance grow to p_max).
fn segments() -> impl Strategy<Value = Vec<(Measurements, References, u32)>> {
    proptest::collection::vec(
        (
            measurements(),
            references(),
            prop_oneof![4 => 1u32..20, 1 => 1000u32..4000],
        ),
        1..40,
    )
}

fn check_sample(c: &Controller) -> Result<(), TestCaseError> {
    let cfg = c.config();
    let o = c.output();
    for p in o.pwm {
        prop_assert!(
            p.is_finite() && p >= cfg.pwm_min && p <= cfg.pwm_max,
            "PWM {p:?} outside [{}, {}]",
            cfg.pwm_min,
            cfg.pwm_max
        );
    }
    let e = &cfg.estimator;
    for (a, est) in [
        (o.alpha_hat_pitch, c.estimators().0),
        (o.alpha_hat_roll, c.estimators().1),
    ] {
        prop_assert!(a >= e.alpha_min && a <= e.alpha_max, "α̂ = {a:?}");
        prop_assert_eq!(a, est.alpha_hat());
        let p = est.covariance();
        prop_assert!(p >= 0.0 && p <= e.p_max, "p = {p:?}, p_max = {}", e.p_max);
        prop_assert!(est.regressor().is_finite(), "μ = {:?}", est.regressor());
    }
    for i in c.integrals() {
        prop_assert!(limits::INTEGRAL.contains(*i), "integral {i:?}");
    }
    for v in c.actuator_model() {
        prop_assert!(v.is_finite(), "actuator model {v:?}");
    }
    for u in [o.u_theta, o.u_phi, o.u_z, o.u_psi, o.theta_ref, o.phi_ref] {
        prop_assert!(u.is_finite(), "virtual input or attitude reference {u:?}");
    }
    Ok(())
}

#[test]
fn controller_invariants_hold_for_any_finite_input_and_accepted_configuration() {
    let cases = env_u64("INVARIANT_CASES").map_or(DEFAULT_CASES, |c| c as u32);
    let seed = env_u64("INVARIANT_SEED").unwrap_or(DEFAULT_SEED);
    // Shown on failure (the harness prints a failing test's output) and by fuzz_core.sh.
    println!("invariants_core: INVARIANT_SEED={seed} INVARIANT_CASES={cases}");
    let mut runner = TestRunner::new(Config {
        cases,
        rng_seed: RngSeed::Fixed(seed),
        failure_persistence: None,
        max_shrink_iters: 200,
        ..Config::default()
    });
    let accepted = std::cell::Cell::new(0u32);
    let result = runner.run(&(configuration(), segments()), |(cfg, segments)| {
        let Ok(mut c) = Controller::new(&cfg) else {
            return Ok(());
        };
        accepted.set(accepted.get() + 1);
        for (m, r, repeat) in &segments {
            for _ in 0..*repeat {
                c.step(m, r);
                check_sample(&c)?;
            }
            c.validate()
                .map_err(|e| TestCaseError::fail(format!("validate after a segment: {e}")))?;
        }
        Ok(())
    });
    if let Err(e) = result {
        panic!("INVARIANT_SEED={seed}: {e}");
    }
    // Most generated configurations must be accepted, or the test would check little.
    let accepted = accepted.get();
    assert!(
        accepted * 2 >= cases,
        "only {accepted} of {cases} configurations were accepted"
    );
}
