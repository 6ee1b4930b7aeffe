//! Uniform output sampling from the dense output (`Options::sample_interval`).

use tetherdyn_numerics::problems::{FallingBall, HarmonicOscillator};
use tetherdyn_numerics::{solve, Direction, Event, Method, Options, Span, Termination};

#[test]
fn samples_are_uniform_accurate_and_end_at_t_end() {
    let p = HarmonicOscillator { omega: 1.3 };
    for method in [Method::Dopri5, Method::Dop853] {
        let opts = Options {
            rtol: 1e-10,
            atol: 1e-12,
            sample_interval: Some(0.05),
            ..Options::default()
        };
        let mut seen = Vec::new();
        let sol = solve(
            method,
            &p,
            &Span::new(0.0, p.initial_state(), 3.02),
            &opts,
            &[],
            &mut |t, y| seen.push((t, *y)),
        );
        assert_eq!(sol.termination, Termination::EndTime);
        // t0, 0.05 .. 3.0 (60 samples), then t_end.
        assert_eq!(seen.len(), 62, "{method:?}");
        assert_eq!(seen[0].0, 0.0);
        assert_eq!(seen.last().unwrap().0, 3.02);
        for (k, (t, y)) in seen.iter().enumerate().take(61) {
            assert!((t - 0.05 * k as f64).abs() < 1e-12);
            let e = p.exact(*t);
            assert!(
                (y[0] - e[0]).abs() < 1e-8 && (y[1] - e[1]).abs() < 1e-8,
                "{method:?} t={t}"
            );
        }
        // Sampling does not change the integration: same steps, same final state (DOP853 spends 3 more
        // RHS evaluations per step building its dense output).
        let plain = Options {
            sample_interval: None,
            ..opts.clone()
        };
        let base = solve(
            method,
            &p,
            &Span::new(0.0, p.initial_state(), 3.02),
            &plain,
            &[],
            &mut |_, _| {},
        );
        assert_eq!(
            (sol.stats.accepted, sol.stats.rejected),
            (base.stats.accepted, base.stats.rejected)
        );
        assert_eq!(sol.y, base.y);
    }
}

#[test]
fn sampling_stops_at_the_terminal_event() {
    let p = FallingBall { g: 9.81, h0: 10.0 };
    let ground = |_t: f64, y: &[f64; 2]| y[0];
    let events = [Event {
        g: &ground,
        direction: Direction::Falling,
        terminal: true,
    }];
    let opts = Options {
        sample_interval: Some(0.1),
        ..Options::default()
    };
    let mut seen = Vec::new();
    let sol = solve(
        Method::Dopri5,
        &p,
        &Span::new(0.0, p.initial_state(), 10.0),
        &opts,
        &events,
        &mut |t, y| seen.push((t, *y)),
    );
    let hit = p.hit_time();
    assert_eq!(sol.termination, Termination::Event { index: 0 });
    assert!((sol.t - hit).abs() < 1e-12);
    assert_eq!(seen.last().unwrap().0, sol.t);
    assert!(seen.iter().all(|(t, _)| *t <= hit + 1e-12));
    assert_eq!(seen.len(), (hit / 0.1).floor() as usize + 2);
}
