//! The safety state machine, period by period: arming, failsafe, recovery and operator
//! commands.

use super::*;

const TS: f64 = 5e-4;

impl Safety {
    /// A period without an arm check from outside.
    fn tick(&mut self, input: Input) -> Output {
        self.step(input, || Ok(()))
    }
}
const G: f64 = 9.81;

fn cfg() -> SafetyConfig {
    SafetyConfig {
        arm_after_healthy_s: 0.01, // 20 periods
        stale_after_periods: 5,
        ..SafetyConfig::default()
    }
}

fn at(z: f64) -> State {
    State {
        z,
        ..State::default()
    }
}

fn tick(s: &mut Safety, fresh: bool, armed: bool) -> Output {
    s.tick(Input {
        fresh_valid: fresh,
        vehicle_armed: armed,
        state: at(0.45),
        ..Input::default()
    })
}

/// Runs to Flying, returning the number of ticks it took.
fn fly(s: &mut Safety) -> usize {
    for i in 0..1000 {
        let armed = s.mode() == Mode::Arming;
        if tick(s, true, armed).mode == Mode::Flying {
            return i;
        }
    }
    panic!("never flew");
}

#[test]
fn arms_only_after_a_healthy_stream() {
    let mut s = Safety::new(&cfg(), TS, 0.03, G);
    // No sample at all: never arms.
    for _ in 0..100 {
        let o = tick(&mut s, false, false);
        assert_eq!((o.mode, o.arm_request), (Mode::Waiting, None));
    }
    // A stream with a 6-period gap every 15 periods is never healthy for 20 periods.
    for i in 0..1000 {
        let o = tick(&mut s, i % 15 >= 6, false);
        assert_eq!(o.mode, Mode::Waiting, "armed on a stale stream at {i}");
    }
    // After a clear gap, a steady stream arms after 20 periods.
    for _ in 0..6 {
        tick(&mut s, false, false);
    }
    let mut requested = None;
    for i in 0..25 {
        if tick(&mut s, true, false).arm_request == Some(true) {
            requested = Some(i);
            break;
        }
    }
    assert_eq!(requested, Some(19));
    assert_eq!(s.mode(), Mode::Arming);
    // Motors stay off until the vehicle confirms; the request is repeated.
    let mut repeats = 0;
    for _ in 0..1000 {
        let o = tick(&mut s, true, false);
        assert_eq!(o.action, Action::MotorsOff);
        repeats += (o.arm_request == Some(true)) as u32;
    }
    assert_eq!(repeats, 2); // every 0.2 s = 400 periods
    assert_eq!(tick(&mut s, true, true).action, Action::Control);
}

#[test]
fn arm_retries_are_bounded_and_a_refusal_stops_them() {
    let mut c = cfg();
    c.arm_max_attempts = 3;
    let mut s = Safety::new(&c, TS, 0.03, G);
    let mut requests = 0;
    let mut gave_up = None;
    for i in 0..20_000 {
        let o = tick(&mut s, true, false);
        requests += (o.arm_request == Some(true)) as u32;
        if o.event == Event::ArmGaveUp {
            gave_up = Some(i);
            assert_eq!(o.arm_request, Some(false));
        }
    }
    assert_eq!(requests, 3);
    assert!(gave_up.is_some());
    assert_eq!(s.mode(), Mode::Held);

    // A DENIED answer: no more requests at all.
    let mut s = Safety::new(&cfg(), TS, 0.03, G);
    while tick(&mut s, true, false).arm_request != Some(true) {}
    let o = s.tick(Input {
        fresh_valid: true,
        arm_refused: Some(2),
        ..Input::default()
    });
    assert_eq!((o.mode, o.event), (Mode::Held, Event::ArmDenied));
    for _ in 0..10_000 {
        assert_eq!(tick(&mut s, true, false).arm_request, None);
    }
    assert_eq!(s.counts().arm_refusals, 1);
}

#[test]
fn a_vehicle_disarm_holds_the_motors_until_an_operator_rearms() {
    let mut s = Safety::new(&cfg(), TS, 0.03, G);
    fly(&mut s);
    let o = tick(&mut s, true, false);
    assert_eq!((o.mode, o.event), (Mode::Held, Event::VehicleDisarmed));
    // A healthy stream for a long time: no arm request, motors off.
    for _ in 0..20_000 {
        let o = tick(&mut s, true, false);
        assert_eq!(
            (o.mode, o.action, o.arm_request),
            (Mode::Held, Action::MotorsOff, None)
        );
    }
    let o = s.tick(Input {
        fresh_valid: true,
        operator: Some(OperatorCommand::Rearm),
        ..Input::default()
    });
    assert_eq!((o.mode, o.event), (Mode::Waiting, Event::OperatorRearm));
    // And then the whole healthy period again before the arm request.
    let mut n = 0;
    while tick(&mut s, true, false).arm_request != Some(true) {
        n += 1;
    }
    assert_eq!(n, 19);
    assert_eq!(s.counts().vehicle_disarms, 1);
}

#[test]
fn gcs_kill_cuts_at_once_and_gcs_disarm_lands_first() {
    let mut s = Safety::new(&cfg(), TS, 0.03, G);
    fly(&mut s);
    let kill = |s: &mut Safety, cmd| {
        s.tick(Input {
            fresh_valid: true,
            vehicle_armed: true,
            operator: Some(cmd),
            state: at(0.45),
            ..Input::default()
        })
    };
    let o = kill(&mut s, OperatorCommand::Kill);
    assert_eq!(
        (o.mode, o.action, o.arm_request),
        (Mode::Held, Action::MotorsOff, Some(false))
    );
    assert_eq!(o.operator_accepted, Some(true));

    let mut s = Safety::new(&cfg(), TS, 0.03, G);
    fly(&mut s);
    let o = kill(&mut s, OperatorCommand::Disarm);
    assert_eq!(o.event, Event::GcsLand);
    assert_eq!(o.action, Action::Descend([0.0, 0.0, -0.5, 0.0]));
    assert_eq!(s.counts().failsafes, 0);
}

#[test]
fn closed_loop_descent_follows_the_rate_to_the_ground_then_cuts() {
    let mut s = Safety::new(&cfg(), TS, 0.03, G);
    fly(&mut s);
    // A sample outside the envelope (z = 1e6) starts the failsafe …
    let o = s.tick(Input {
        violation: Some(Violation::Position),
        vehicle_armed: true,
        state: at(3.25),
        ..Input::default()
    });
    assert!(matches!(o.mode, Mode::Failsafe(_)));
    assert_eq!(o.event, Event::FailsafeEnvelope);
    // … and with valid samples again, the descent asks for 0.5 m/s down until landed.
    let mut z = 3.25;
    let mut cut_at = None;
    for i in 0..40_000 {
        let o = s.tick(Input {
            fresh_valid: true,
            vehicle_armed: true,
            state: State {
                z,
                vz: -0.5,
                ..State::default()
            },
            ..Input::default()
        });
        match o.action {
            Action::Descend([_, _, vz, _]) => {
                assert_eq!(vz, -0.5);
                z += vz * TS; // a vehicle that tracks perfectly, without a ground
            }
            Action::MotorsOff => {
                assert_eq!(o.arm_request, Some(false));
                assert_eq!(o.event, Event::Landed);
                cut_at = Some(i);
                break;
            }
            a => panic!("{a:?}"),
        }
    }
    // Cut 5 cm below the ground: (3.25 + 0.05) / 0.5 s.
    let t = cut_at.unwrap() as f64 * TS;
    assert!((t - 6.6).abs() < 2.0 * TS, "landed after {t} s");
    // On a real ground the vehicle stops: landed at rest within 5 cm.
    let o = s.tick(Input::default());
    assert_eq!(o.action, Action::MotorsOff);
}

#[test]
fn open_loop_descent_lasts_as_long_as_the_last_altitude_needs() {
    let mut s = Safety::new(&cfg(), TS, 0.03, G);
    fly(&mut s);
    let mut equal_periods = 0;
    let mut hover_periods = 0;
    for _ in 0..100_000 {
        let o = s.tick(Input {
            vehicle_armed: true,
            state: at(3.25),
            ..Input::default()
        });
        match o.action {
            Action::Equal(u) if u < 0.03 => equal_periods += 1,
            Action::Equal(_) => hover_periods += 1,
            Action::Control => {}
            Action::MotorsOff => break,
            a => panic!("{a:?}"),
        }
    }
    // a = g·0.05: 0.5 m/s after 1.02 s (0.255 m), then 2.995 m at 0.5 m/s + 0.5 s margin.
    let t_a = 0.5 / (G * 0.05);
    let t_b = (3.25 - 0.25 * t_a) / 0.5 + 0.5;
    assert!(
        (equal_periods as f64 * TS - t_a).abs() < 1e-3,
        "{equal_periods}"
    );
    assert!(
        (hover_periods as f64 * TS - t_b).abs() < 1e-3,
        "{hover_periods}"
    );
}

#[test]
fn a_tilt_beyond_the_envelope_cuts() {
    let mut s = Safety::new(&cfg(), TS, 0.03, G);
    fly(&mut s);
    let o = s.tick(Input {
        violation: Some(Violation::Tilt),
        vehicle_armed: true,
        state: at(1.0),
        ..Input::default()
    });
    assert_eq!(
        (o.event, o.action, o.arm_request),
        (Event::FailsafeTilt, Action::MotorsOff, Some(false))
    );
}

#[test]
fn a_failed_controller_descends_open_loop_and_never_recovers() {
    let mut c = cfg();
    c.recovery = Recovery::Resume;
    let mut s = Safety::new(&c, TS, 0.03, G);
    fly(&mut s);
    let o = s.tick(Input {
        fresh_valid: true,
        vehicle_armed: true,
        controller_failed: true,
        state: at(1.0),
        ..Input::default()
    });
    assert!(matches!(o.mode, Mode::Failsafe(_)));
    assert_eq!(o.event, Event::FailsafeController);
    // Open loop although the state is valid: the controller is stepped no more.
    assert_eq!(o.action, Action::Equal(0.95 * 0.03));
    assert_eq!(s.counts().failsafes, 1);
    for _ in 0..10_000 {
        let o = tick(&mut s, true, true);
        assert!(matches!(o.mode, Mode::Failsafe(_)), "recovered");
        assert!(!matches!(o.action, Action::Control | Action::Descend(_)));
    }
}

#[test]
fn a_controller_failing_in_a_descent_turns_it_open_loop() {
    let mut s = Safety::new(&cfg(), TS, 0.03, G);
    fly(&mut s);
    let o = s.tick(Input {
        violation: Some(Violation::Position),
        vehicle_armed: true,
        state: at(1.0),
        ..Input::default()
    });
    assert_eq!(o.event, Event::FailsafeEnvelope);
    assert!(matches!(
        tick(&mut s, true, true).action,
        Action::Descend(_)
    ));
    let o = s.tick(Input {
        fresh_valid: true,
        vehicle_armed: true,
        controller_failed: true,
        state: at(1.0),
        ..Input::default()
    });
    assert_eq!(o.event, Event::FailsafeController);
    assert!(matches!(o.action, Action::Equal(_)));
}

#[test]
fn stall_descends_then_cuts_and_latches() {
    let mut s = Safety::new(&cfg(), TS, 0.03, G);
    fly(&mut s);
    for _ in 0..5 {
        assert_eq!(tick(&mut s, false, true).action, Action::Control);
    }
    let o = tick(&mut s, false, true);
    assert!(matches!(o.mode, Mode::Failsafe(_)));
    assert_eq!(o.action, Action::Equal(0.95 * 0.03));
    assert_eq!(s.counts().failsafes, 1);
    let mut disarms = 0;
    let mut off = 0;
    for _ in 1..20_000 {
        let o = tick(&mut s, false, true);
        disarms += (o.arm_request == Some(false)) as u32;
        off += (o.action == Action::MotorsOff) as u32;
    }
    assert_eq!(disarms, 1);
    assert!(off > 10_000);
    // Latch: a healthy stream does not bring control back, nor does a re-arm.
    for _ in 0..10_000 {
        assert!(matches!(tick(&mut s, true, false).mode, Mode::Failsafe(_)));
    }
    let o = s.tick(Input {
        fresh_valid: true,
        operator: Some(OperatorCommand::Rearm),
        ..Input::default()
    });
    assert!(matches!(o.mode, Mode::Failsafe(_)));
    assert_eq!(o.operator_accepted, Some(false));
}

#[test]
fn resume_after_a_stall_once_healthy_again() {
    let mut c = cfg();
    c.recovery = Recovery::Resume;
    c.recover_after_healthy_s = 0.05; // 100 periods
    let mut s = Safety::new(&c, TS, 0.03, G);
    fly(&mut s);
    for _ in 0..50 {
        tick(&mut s, false, true);
    }
    assert!(matches!(s.mode(), Mode::Failsafe(_)));
    for i in 0..100 {
        let o = tick(&mut s, true, true);
        if i < 99 {
            assert!(matches!(o.mode, Mode::Failsafe(_)), "{i}");
        } else {
            assert_eq!((o.mode, o.action), (Mode::Flying, Action::Control));
        }
    }
}

#[test]
fn resume_after_a_cut_goes_through_arming_again() {
    let mut c = cfg();
    c.recovery = Recovery::Resume;
    c.failsafe = FailsafeAction::Cut;
    let mut s = Safety::new(&c, TS, 0.03, G);
    fly(&mut s);
    for _ in 0..6 {
        tick(&mut s, false, true);
    }
    let o = tick(&mut s, false, true);
    assert!(matches!(o.mode, Mode::Failsafe(_)));
    assert_eq!(o.action, Action::MotorsOff);
    for _ in 0..=(c.recover_after_healthy_s / TS) as usize {
        tick(&mut s, true, false);
    }
    assert_eq!(s.mode(), Mode::Waiting);
    fly(&mut s);
}

#[test]
fn lockstep_timeout_is_stale_at_once() {
    let mut s = Safety::new(&cfg(), TS, 0.03, G);
    fly(&mut s);
    let o = s.tick(Input {
        timed_out: true,
        vehicle_armed: true,
        ..Input::default()
    });
    assert!(matches!(o.mode, Mode::Failsafe(_)));
}

#[test]
fn an_arm_check_refusal_sends_no_arm_request_and_is_told_once() {
    let mut s = Safety::new(&cfg(), TS, 0.03, G);
    let input = Input {
        fresh_valid: true,
        state: at(0.45),
        ..Input::default()
    };
    let mut checks = 0;
    let o = loop {
        let o = s.step(input, || {
            checks += 1;
            Err("too slow".into())
        });
        if o.event == Event::ArmRequested {
            break o;
        }
    };
    assert_eq!(checks, 1);
    assert_eq!((o.arm_request, o.action), (None, Action::MotorsOff));
    assert_eq!(s.counts().arm_refusals, 1);
    assert_eq!(s.take_refusal().as_deref(), Some("too slow"));
    assert_eq!(s.take_refusal(), None);
}
