//! The delay-aware design (`command_delay`): each loop designed for the commands in flight flies
//! the paper's square with that delay, stands any delay from none to one sample more, keeps α̂
//! unbiased, and is refused where it would stand only its own delay. The rows checked here are
//! rows of the README's delay table (`rate-table --delay-only`).

use mixing_adaptive::closed_loop::{run, summarise, ClosedLoopConfig, Summary};
use mixing_adaptive::config::{CommandDelay, GainDesign};
use mixing_adaptive::{Controller, ControllerConfig};

/// The square at `rate_hz`, designed for `designed` s of delay, flown with `actual` samples.
fn flight(rate_hz: f64, design: GainDesign, designed: f64, actual: usize) -> Summary {
    let cfg = ClosedLoopConfig {
        controller: ControllerConfig {
            sample_period: 1.0 / rate_hz,
            design,
            command_delay: CommandDelay::Seconds(designed),
            ..Default::default()
        },
        command_delay_steps: actual,
        ..Default::default()
    };
    summarise(&run(&cfg).unwrap(), 0.0)
}

fn flies(s: &Summary) -> bool {
    s.xy_rms < 0.02 && s.saturated_samples == 0
}

fn assert_unbiased(s: &Summary, what: &str) {
    let truth = 1.0 / 0.03;
    for a in [s.final_alpha_hat_pitch, s.final_alpha_hat_roll] {
        assert!((a - truth).abs() < 0.01 * truth, "{what}: α̂ = {a}");
    }
}

#[test]
fn designed_for_12_ms_at_250_hz_it_flies_with_none_to_one_sample_more() {
    let designed = flight(250.0, GainDesign::Discrete, 0.012, 3);
    assert!(flies(&designed), "{designed:?}");
    // The README row: 8.38 mm x-y RMS, 0.048 mm z RMS, α̂ −0.11 %.
    assert!((designed.xy_rms - 8.38e-3).abs() < 0.05e-3, "{designed:?}");
    assert!(designed.z_rms < 0.1e-3, "{designed:?}");
    assert_unbiased(&designed, "3 samples as designed");
    for actual in [0, 4] {
        let s = flight(250.0, GainDesign::Discrete, 0.012, actual);
        assert!(flies(&s), "{actual} samples: {s:?}");
    }
}

#[test]
fn designed_for_30_ms_at_100_hz_it_flies_with_none_to_one_sample_more() {
    for actual in [0, 3, 4] {
        let s = flight(100.0, GainDesign::Discrete, 0.03, actual);
        assert!(flies(&s), "{actual} samples: {s:?}");
        if actual == 3 {
            assert_unbiased(&s, "3 samples as designed");
        }
    }
}

#[test]
fn the_undelayed_design_is_lost_where_the_delay_aware_one_flies() {
    // Today's design (no command_delay) with 12 ms at 250 Hz: the yaw loop goes.
    let undelayed = flight(250.0, GainDesign::Discrete, 0.0, 3);
    assert!(!flies(&undelayed), "{undelayed:?}");
}

#[test]
fn the_papers_gains_with_a_predictor_fly_1_ms_at_2_khz_and_are_refused_for_5_ms() {
    let s = flight(2000.0, GainDesign::Paper, 0.001, 3);
    assert!(flies(&s), "{s:?}");
    let refused = Controller::new(&ControllerConfig {
        design: GainDesign::Paper,
        command_delay: CommandDelay::Seconds(0.005),
        ..Default::default()
    })
    .unwrap_err();
    assert_eq!(refused.field, "command_delay");
    for part in ["yaw loop", "10 samples", "5.0 ms", "after 0 samples"] {
        assert!(refused.message.contains(part), "{part}: {refused}");
    }
}

#[test]
fn a_delay_is_read_as_seconds_and_auto_is_left_to_the_adapter() {
    let c: ControllerConfig = toml::from_str("command_delay = 0.012").unwrap();
    assert_eq!(c.command_delay, CommandDelay::Seconds(0.012));
    let c: ControllerConfig = toml::from_str("command_delay = 0").unwrap();
    assert_eq!(c.command_delay, CommandDelay::Seconds(0.0));
    let auto: ControllerConfig = toml::from_str("command_delay = \"auto\"").unwrap();
    let e = Controller::new(&auto).unwrap_err();
    assert_eq!(e.field, "command_delay");
    assert!(e.message.contains("adapter"), "{e}");
    let bad = toml::from_str::<ControllerConfig>("command_delay = \"soon\"").unwrap_err();
    assert!(bad.to_string().contains("soon"), "{bad}");
    for (delay, why) in [(-1e-3, "outside"), (f64::NAN, "NaN"), (2.0, "outside")] {
        let c = ControllerConfig {
            command_delay: CommandDelay::Seconds(delay),
            ..Default::default()
        };
        let e = Controller::new(&c).unwrap_err();
        assert_eq!(e.field, "command_delay", "{delay}: {e} ({why})");
    }
    // More samples than the design can hold.
    let c = ControllerConfig {
        command_delay: CommandDelay::Seconds(0.1),
        ..Default::default()
    };
    let e = Controller::new(&c).unwrap_err();
    assert!(e.message.contains("200 samples"), "{e}");
}
