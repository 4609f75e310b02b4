//! Rate-aware design: the controller runs at the rate state arrives.
//! `design = "discrete"` flies the paper's square at 100 Hz to 1 kHz; `design = "paper"` is
//! refused where its sampled loops fail, saying why. (That the refused loops really diverge is
//! shown in src/closed_loop.rs, which can fly a design without its validation.)

use mixing_adaptive::closed_loop::{run, summarise, ClosedLoopConfig};
use mixing_adaptive::config::{CandidateDesign, GainDesign, TABLE_I};
use mixing_adaptive::{Controller, ControllerConfig};

const STATE_RATES_HZ: [f64; 4] = [100.0, 250.0, 500.0, 1000.0];

fn controller_at(rate_hz: f64, design: GainDesign) -> ControllerConfig {
    ControllerConfig {
        sample_period: 1.0 / rate_hz,
        design,
        ..Default::default()
    }
}

#[test]
fn discrete_design_flies_the_93_s_square_at_100_250_500_and_1000_hz() {
    let truth = 1.0 / 0.03;
    for rate in STATE_RATES_HZ {
        let cfg = ClosedLoopConfig {
            controller: controller_at(rate, GainDesign::Discrete),
            ..Default::default()
        };
        let records = run(&cfg).unwrap();
        assert_eq!(records.len(), (93.0 * rate) as usize, "{rate} Hz");
        let s = summarise(&records, 0.0);
        assert!(s.xy_rms < 0.02, "{rate} Hz: x–y RMS {} m", s.xy_rms);
        assert!(
            s.z_max_error < 0.01,
            "{rate} Hz: z error {} m",
            s.z_max_error
        );
        assert!(s.max_tilt < 0.25, "{rate} Hz: tilt {} rad", s.max_tilt);
        assert_eq!(s.saturated_samples, 0, "{rate} Hz");
        // The estimator's model of the sampled plant is as exact at 100 Hz as at 1 kHz (the
        // paper's filters on held inputs settle 7.5 % high at 100 Hz, 0.6 % at 1 kHz).
        for a in [s.final_alpha_hat_pitch, s.final_alpha_hat_roll] {
            assert!((a - truth).abs() < 0.005 * truth, "{rate} Hz: α̂ = {a}");
        }
        let far = records
            .iter()
            .find(|r| (r.time - 40.0).abs() < 1e-9)
            .unwrap();
        assert!(
            (far.measured.x - 0.5).abs() < 0.02 && (far.measured.y - 0.5).abs() < 0.02,
            "{rate} Hz: at t = 40 s the vehicle is at ({}, {})",
            far.measured.x,
            far.measured.y
        );
    }
}

#[test]
fn paper_gains_are_refused_at_100_250_and_500_hz_as_unstable() {
    for rate in [100.0, 250.0, 500.0] {
        let e = Controller::new(&controller_at(rate, GainDesign::Paper)).unwrap_err();
        assert_eq!(e.field, "sample_period");
        let m = &e.message;
        let ts = format!("Ts = {:?} s", 1.0 / rate);
        for part in [
            "yaw loop (design = \"paper\") is unstable",
            &ts,
            "spectral radius",
            "design = \"discrete\"",
        ] {
            assert!(m.contains(part), "{rate} Hz: '{part}' missing from: {m}");
        }
    }
}

#[test]
fn paper_gains_are_refused_at_1_khz_as_barely_stable() {
    // docs/src/control/equations.md: at 1 kHz the yaw loop rings near z = −0.95; 2 % slower it is unstable.
    let e = Controller::new(&controller_at(1000.0, GainDesign::Paper)).unwrap_err();
    assert_eq!(e.field, "sample_period");
    let m = &e.message;
    for part in [
        "yaw loop (design = \"paper\") is barely stable",
        "Ts = 0.001 s",
        "rings at 500 Hz",
        "damping ratio 0.017 < 0.05",
        "design = \"discrete\"",
    ] {
        assert!(m.contains(part), "'{part}' missing from: {m}");
    }
}

#[test]
fn paper_is_the_default_and_its_gains_do_not_depend_on_the_sample_period() {
    assert_eq!(ControllerConfig::default().design, GainDesign::Paper);
    let parsed: ControllerConfig = toml::from_str("sample_period = 0.00025\n").unwrap();
    assert_eq!(parsed.design, GainDesign::Paper);
    let at = |ts: f64| {
        ControllerConfig {
            sample_period: ts,
            ..Default::default()
        }
        .validated()
        .unwrap()
    };
    let (a, b) = (at(5e-4), at(2.5e-4));
    assert_eq!(a.yaw_gain, b.yaw_gain);
    assert_eq!(a.altitude_gain, b.altitude_gain);
    assert_eq!(a.candidates.gain(4), &TABLE_I[4]);
    // The discrete design does depend on it.
    let d = |ts: f64| {
        ControllerConfig {
            sample_period: ts,
            design: GainDesign::Discrete,
            ..Default::default()
        }
        .validated()
        .unwrap()
    };
    assert_ne!(d(5e-4).yaw_gain, d(2.5e-4).yaw_gain);
}

#[test]
fn design_is_read_from_configuration_files_and_a_bad_name_is_an_error() {
    let parsed: ControllerConfig =
        toml::from_str("sample_period = 0.01\ndesign = \"discrete\"\n").unwrap();
    assert_eq!(parsed.design, GainDesign::Discrete);
    assert!(Controller::new(&parsed).is_ok());
    let e = toml::from_str::<ControllerConfig>("design = \"fast\"\n").unwrap_err();
    let m = e.to_string();
    assert!(m.contains("paper") && m.contains("discrete"), "{m}");
}

#[test]
fn discrete_candidates_tend_to_table_one_as_the_sample_period_shrinks() {
    // Table I's weights (docs/src/control/equations.md) reproduce rows 3–7 in continuous time within 0.7 %; the
    // discrete design at 10 µs must land as close, and at 10 ms visibly elsewhere.
    let design = |ts: f64| {
        ControllerConfig {
            sample_period: ts,
            design: GainDesign::Discrete,
            ..Default::default()
        }
        .validated()
        .unwrap()
    };
    let fine = design(1e-5);
    let coarse = design(1e-2);
    for (j, printed) in TABLE_I.iter().enumerate().skip(2) {
        for i in 0..4 {
            let rel = |k: &[f64; 4]| (k[i] - printed[i]).abs() / printed[i];
            let got = fine.candidates.gain(j);
            assert!(rel(got) < 0.008, "row {} gain {i}: {got:?}", j + 1);
            assert!(
                rel(coarse.candidates.gain(j)) > 0.02,
                "row {} gain {i}",
                j + 1
            );
        }
    }
}

#[test]
fn discrete_design_refuses_given_candidate_gains_it_cannot_redesign() {
    let mut cfg = controller_at(250.0, GainDesign::Discrete);
    cfg.candidate_gains[0][1] *= 1.1;
    let e = cfg.validated().unwrap_err();
    assert_eq!(e.field, "candidate_gains");
    assert!(
        e.message.contains("candidate_design = \"lqr\""),
        "{}",
        e.message
    );
    cfg.candidate_design = CandidateDesign::Lqr;
    assert!(cfg.validated().is_ok());
}

/// The delay margin the README's table states for the paper's design at 2 kHz: the first
/// 20 s of the square fly with 2 samples (1 ms) of transport delay and are lost with 3.
#[test]
fn the_papers_design_at_2_khz_flies_with_1_ms_of_delay_and_not_with_1_5_ms() {
    let flight = |delay: usize| {
        let cfg = ClosedLoopConfig {
            duration: Some(20.0),
            command_delay_steps: delay,
            ..Default::default()
        };
        summarise(&run(&cfg).unwrap(), 0.0)
    };
    let (ok, lost) = (flight(2), flight(3));
    assert!(ok.xy_rms < 0.02 && ok.saturated_samples == 0, "{ok:?}");
    assert!(
        lost.saturated_samples > 0 && lost.max_tilt > 0.5,
        "{lost:?}"
    );
}
