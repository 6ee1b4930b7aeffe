//! Event detection and location on the dense output.

use tetherdyn_numerics::problems::*;
use tetherdyn_numerics::*;

const METHODS: [Method; 2] = [Method::Dopri5, Method::Dop853];

fn opts() -> Options {
    Options {
        rtol: 1e-10,
        atol: 1e-10,
        ..Default::default()
    }
}

/// The ball hits the ground at √(2h/g); the event state is interpolated, not the step end.
#[test]
fn falling_ball_hits_ground_at_known_time() {
    let ball = FallingBall { g: 9.81, h0: 10.0 };
    let ground = |_t: f64, y: &[f64; 2]| y[0];
    for m in METHODS {
        let events = [Event {
            g: &ground,
            direction: Direction::Falling,
            terminal: true,
        }];
        let mut last = (f64::NAN, [f64::NAN; 2]);
        let mut calls = 0;
        let s = solve(
            m,
            &ball,
            &Span::new(0.0, ball.initial_state(), 10.0),
            &opts(),
            &events,
            &mut |t, y| {
                last = (t, *y);
                calls += 1;
            },
        );
        let th = ball.hit_time();
        assert_eq!(s.termination, Termination::Event { index: 0 });
        assert!((s.t - th).abs() < 1e-12, "{m:?}: hit at {} vs {th}", s.t);
        assert!(
            (s.y[1] + ball.g * th).abs() < 1e-10,
            "{m:?}: velocity {} vs {}",
            s.y[1],
            -ball.g * th
        );
        assert!(s.y[0].abs() < 1e-10);
        assert_eq!(s.events.len(), 1);
        assert_eq!(s.events[0].0, 0);
        assert_eq!(s.events[0].1, s.t);
        assert_eq!(s.events[0].2, s.y);
        // The observer's last call is the event state, once per accepted step plus the start.
        assert_eq!(last, (s.t, s.y));
        assert_eq!(calls, s.stats.accepted + 1);
    }
}

/// A Rising event is not fired by a falling crossing; an Either event is.
#[test]
fn direction_filtering() {
    let ball = FallingBall { g: 9.81, h0: 10.0 };
    let ground = |_t: f64, y: &[f64; 2]| y[0];
    for m in METHODS {
        let rising = [Event {
            g: &ground,
            direction: Direction::Rising,
            terminal: true,
        }];
        let s = solve(
            m,
            &ball,
            &Span::new(0.0, ball.initial_state(), 3.0),
            &opts(),
            &rising,
            &mut |_, _| {},
        );
        assert_eq!(s.termination, Termination::EndTime, "{m:?}");
        assert!(s.events.is_empty());
        assert_eq!(s.t, 3.0);
        // Negated g now rises through zero at the same time.
        let neg = |_t: f64, y: &[f64; 2]| -y[0];
        let rising = [Event {
            g: &neg,
            direction: Direction::Rising,
            terminal: true,
        }];
        let s = solve(
            m,
            &ball,
            &Span::new(0.0, ball.initial_state(), 3.0),
            &opts(),
            &rising,
            &mut |_, _| {},
        );
        assert_eq!(s.termination, Termination::Event { index: 0 });
        assert!((s.t - ball.hit_time()).abs() < 1e-12);
        let either = [Event {
            g: &ground,
            direction: Direction::Either,
            terminal: true,
        }];
        let s = solve(
            m,
            &ball,
            &Span::new(0.0, ball.initial_state(), 3.0),
            &opts(),
            &either,
            &mut |_, _| {},
        );
        assert_eq!(s.termination, Termination::Event { index: 0 });
    }
}

/// Several crossings inside one step: the earliest terminal one wins; earlier non-terminal
/// crossings are reported, later ones are not.
#[test]
fn earliest_of_several_events_in_one_step_wins() {
    let ball = FallingBall { g: 9.81, h0: 10.0 };
    let at8 = |_t: f64, y: &[f64; 2]| y[0] - 8.0;
    let at9 = |_t: f64, y: &[f64; 2]| y[0] - 9.0;
    let at9_5 = |_t: f64, y: &[f64; 2]| y[0] - 9.5;
    let at7 = |_t: f64, y: &[f64; 2]| y[0] - 7.0;
    let t_at = |h: f64| (2.0 * (10.0 - h) / 9.81f64).sqrt();
    for m in METHODS {
        // One fixed step of 1 s covers all four crossings (t = 0.32, 0.45, 0.64, 0.78).
        let o = Options {
            fixed_step: Some(1.0),
            ..Default::default()
        };
        let events = [
            Event {
                g: &at8,
                direction: Direction::Falling,
                terminal: true,
            },
            Event {
                g: &at7,
                direction: Direction::Either,
                terminal: false,
            },
            Event {
                g: &at9,
                direction: Direction::Falling,
                terminal: true,
            },
            Event {
                g: &at9_5,
                direction: Direction::Falling,
                terminal: false,
            },
        ];
        let s = solve(
            m,
            &ball,
            &Span::new(0.0, ball.initial_state(), 5.0),
            &o,
            &events,
            &mut |_, _| {},
        );
        assert_eq!(s.stats.accepted, 1);
        assert_eq!(s.termination, Termination::Event { index: 2 }, "{m:?}");
        assert!((s.t - t_at(9.0)).abs() < 1e-12);
        assert_eq!(s.events.len(), 2);
        assert_eq!(s.events[0].0, 3);
        assert!((s.events[0].1 - t_at(9.5)).abs() < 1e-12);
        assert!((s.events[0].2[0] - 9.5).abs() < 1e-12);
        assert_eq!(s.events[1].0, 2);
    }
}

/// Non-terminal events are all recorded, in time order, with interpolated states.
#[test]
fn non_terminal_events_are_all_recorded() {
    let ho = HarmonicOscillator { omega: 1.0 };
    let x = |_t: f64, y: &[f64; 2]| y[0];
    for m in METHODS {
        let events = [Event {
            g: &x,
            direction: Direction::Either,
            terminal: false,
        }];
        let s = solve(
            m,
            &ho,
            &Span::new(0.0, ho.initial_state(), 10.0),
            &opts(),
            &events,
            &mut |_, _| {},
        );
        assert_eq!(s.termination, Termination::EndTime);
        assert_eq!(s.events.len(), 3, "{m:?}: {:?}", s.events);
        for (j, (i, t, y)) in s.events.iter().enumerate() {
            let te = std::f64::consts::FRAC_PI_2 * (2 * j + 1) as f64;
            assert_eq!(*i, 0);
            assert!((t - te).abs() < 1e-8, "{m:?}: crossing {j} at {t} vs {te}");
            assert!(max_abs_diff(y, &ho.exact(te)) < 1e-8);
        }
    }
}

/// g exactly zero at a step end counts as a crossing (here at t_end itself).
#[test]
fn exact_zero_at_step_end_is_caught() {
    let ho = HarmonicOscillator { omega: 1.0 };
    let g = |t: f64, _y: &[f64; 2]| t - 2.0;
    for m in METHODS {
        let events = [Event {
            g: &g,
            direction: Direction::Rising,
            terminal: true,
        }];
        let s = solve(
            m,
            &ho,
            &Span::new(0.0, ho.initial_state(), 2.0),
            &opts(),
            &events,
            &mut |_, _| {},
        );
        assert_eq!(s.termination, Termination::Event { index: 0 }, "{m:?}");
        assert_eq!(s.t, 2.0);
        assert!(max_abs_diff(&s.y, &ho.exact(2.0)) < 1e-8);
    }
}

/// Events see the time argument, and are located inside steps that cross them.
#[test]
fn time_event_is_located_mid_step() {
    let ho = HarmonicOscillator { omega: 1.0 };
    let g = |t: f64, _y: &[f64; 2]| 1.2345 - t;
    for m in METHODS {
        let events = [Event {
            g: &g,
            direction: Direction::Falling,
            terminal: true,
        }];
        let s = solve(
            m,
            &ho,
            &Span::new(0.0, ho.initial_state(), 5.0),
            &opts(),
            &events,
            &mut |_, _| {},
        );
        assert!((s.t - 1.2345).abs() < 1e-13);
        assert!(max_abs_diff(&s.y, &ho.exact(1.2345)) < 1e-8);
    }
}

/// A pair of crossings inside one step: x = cos t dips to -1 at t = pi and crosses -1 + delta
/// falling at acos(-1 + delta), then rises back through it. The dip is far narrower than a step,
/// so both step ends lie above the level; a sign test at step ends never sees it.
#[test]
fn pair_of_crossings_inside_one_step_is_found() {
    let ho = HarmonicOscillator { omega: 1.0 };
    for delta in [1e-3, 1e-5, 1e-6] {
        let level = -1.0 + delta;
        let g = move |_t: f64, y: &[f64; 2]| y[0] - level;
        for m in METHODS {
            let events = [Event {
                g: &g,
                direction: Direction::Falling,
                terminal: true,
            }];
            let mut ends = Vec::new();
            let s = solve(
                m,
                &ho,
                &Span::new(0.0, ho.initial_state(), 5.0),
                &Options {
                    rtol: 1e-9,
                    atol: 1e-12,
                    ..Default::default()
                },
                &events,
                &mut |t, _| ends.push(t),
            );
            let exact = level.acos();
            assert_eq!(
                s.termination,
                Termination::Event { index: 0 },
                "{m:?} delta {delta}"
            );
            // Time accuracy ~ interpolation error / slope sqrt(2 delta).
            assert!(
                (s.t - exact).abs() < 1e-5,
                "{m:?} delta {delta}: {} vs {exact}",
                s.t
            );
            assert!(g(s.t, &s.y) <= 1e-12);
            // The dip was really hidden between two step ends for the smallest level.
            if delta == 1e-6 {
                let before = ends.iter().rev().nth(1).copied().unwrap();
                assert!(
                    exact - before > 2.0 * (2.0 * delta).sqrt(),
                    "{m:?}: step not wider than the dip"
                );
            }
        }
    }
}

/// Two events, the later one a sign change at the step ends, the earlier one hidden in the same
/// step: the earlier wins (a thrown ball passes above a ceiling and falls to the floor).
#[test]
fn hidden_earlier_crossing_beats_a_sign_change_at_the_step_end() {
    // y'' = -g; the apex h = v0^2 / (2 g) = 10 just above the ceiling.
    let ball = FallingBall { g: 9.81, h0: 0.0 };
    let v0 = (2.0 * 9.81 * 10.0f64).sqrt();
    let ceiling = |_t: f64, y: &[f64; 2]| y[0] - (10.0 - 1e-7);
    let floor = |_t: f64, y: &[f64; 2]| y[0] + 1.0;
    for m in METHODS {
        let events = [
            Event {
                g: &floor,
                direction: Direction::Falling,
                terminal: true,
            },
            Event {
                g: &ceiling,
                direction: Direction::Rising,
                terminal: true,
            },
        ];
        let s = solve(
            m,
            &ball,
            &Span {
                t0: 0.0,
                y0: [0.0, v0],
                t_end: 10.0,
            },
            &opts(),
            &events,
            &mut |_, _| {},
        );
        let h = 10.0 - 1e-7;
        let exact = (v0 - (v0 * v0 - 2.0 * 9.81 * h).sqrt()) / 9.81;
        assert_eq!(s.termination, Termination::Event { index: 1 }, "{m:?}");
        assert!((s.t - exact).abs() < 1e-7, "{m:?}: {} vs {exact}", s.t);
        assert!(
            s.stats.accepted < 10,
            "the arc takes few steps: {}",
            s.stats.accepted
        );
    }
}
