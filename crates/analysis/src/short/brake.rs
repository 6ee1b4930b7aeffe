//! Deployment with a stick-slip friction brake ([`Brake::StickSlip`](tetherdyn_models::short::Brake::StickSlip), docs/laws.md "The brake"):
//! a hybrid system integrated with the scalar driver, restarted at every switch.
//!
//! Phases and their terminal events:
//!
//! - **sliding**: the friction law's equations (Cartesian form); L~' falls through 0 (stop) or
//!   L~ reaches 1 (full, the run ends). At a stop the radial velocity left by the event location
//!   (~1e-13) is removed and T~dem ([`demanded_tension`]) is compared with the static friction T~s:
//!   above it the tether slides on (a new sliding segment), otherwise it is held at L~hold = L~.
//! - **held**: the fixed-length motion ([`Held`]); T~dem - T~s rising through 0 (slides again), or
//!   T~dem falling through 0 (the gravity gradient no longer pulls: the tether goes slack).
//! - **slack**: a tether cannot push, so while T~dem would be negative the bodies fly free (T~ = 0)
//!   inside the sphere |r~| = L~hold and the brake, carrying no load, keeps the length; the phase
//!   ends when the distance reaches L~hold again (taut). The snap is taken as perfectly inelastic
//!   with the brake holding (the radial velocity is removed, its energy lost), then the stop test
//!   above decides between held and sliding.
//!
//! The run ends at full length, or at the time limit: `held` when the tether is held or slack
//! there (its length L~hold counts in AD and in its band), `did_not_finish` when it is sliding.
//! More than [`MAX_SWITCHES`] phase changes also end as `did_not_finish` (a chattering guard).

use crate::short::ip::{DeployEnd, Outcome, SweepOptions};
use tetherdyn_models::short::brake::{demanded_tension, remove_radial_velocity, Held};
use tetherdyn_models::short::cartesian::Cartesian;
use tetherdyn_models::short::{Formulation, InitialPosition, TensionLaw};
use tetherdyn_numerics::{solve, Direction, Event, Method, Options, Span, Stats, Termination};

/// Largest number of phase changes in one run.
pub const MAX_SWITCHES: usize = 100_000;

/// A phase of the stick-slip run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum BrakePhase {
    /// The tether pays out under the friction law.
    Sliding,
    /// The brake holds the tether at a fixed length L~hold (T~dem between 0 and T~s).
    Held,
    /// The tether is slack (T~dem would be negative): the bodies fly free inside |r~| = L~hold.
    Slack,
}
use BrakePhase as Phase;

/// A stick-slip run: its end, work counters and every phase change (time, phase entered).
#[derive(Debug, Clone, PartialEq)]
pub struct StickSlipRun {
    /// How the run ended, with its final length (L~hold for a held or slack end).
    pub end: DeployEnd,
    /// Work counters summed over all segments.
    pub stats: Stats,
    /// Every phase entered, as (time t~, nondimensional (Omega t); phase), starting with the
    /// start phase at t~ = 0.
    pub switches: Vec<(f64, BrakePhase)>,
}

/// The deployer of a stick-slip run: the sliding friction law and the brake's static friction
/// T~s.
#[derive(Debug, Clone, Copy)]
pub struct StickSlip<'a> {
    /// The friction law the tether slides under.
    pub law: &'a TensionLaw,
    /// The brake's static friction T~s.
    pub nd_static_friction: f64,
}

/// Integrates one deployment with the stick-slip brake `brake`. `observer` gets every accepted
/// step (or every `sample_interval` of each segment) in the variables of `opts.formulation` (the
/// integration itself is always Cartesian).
pub fn deploy_stick_slip(
    brake: &StickSlip<'_>,
    nd_speed: f64,
    ip: InitialPosition,
    opts: &SweepOptions,
    sample_interval: Option<f64>,
    observer: &mut dyn FnMut(f64, &[f64; 6]),
) -> (DeployEnd, Stats) {
    let y0 = Cartesian::initial_state(ip, opts.eps, nd_speed);
    let r = stick_slip_from(brake, y0, Phase::Sliding, opts, sample_interval, observer);
    (r.end, r.stats)
}

/// Decides, at L~' = 0 (a stop or a taut snap), whether the tether is held or slides under the
/// static friction `ts` (the radial velocity left is removed first).
fn decide(y: &mut [f64; 6], ts: f64) -> Phase {
    remove_radial_velocity(y);
    if demanded_tension(y) > ts {
        Phase::Sliding
    } else {
        Phase::Held
    }
}

/// The systems of the three phases, integrated with one method and one set of options.
struct Phases {
    method: Method,
    so: Options,
    sliding: Cartesian,
    free: Cartesian,
    /// The static friction T~s in force.
    ts: f64,
}

impl Phases {
    /// One segment in `phase` from `(t, y)` (held length `hold`) up to its terminal event or the
    /// time limit `t_max`.
    fn segment(
        &self,
        phase: Phase,
        (t, y): (f64, [f64; 6]),
        hold: f64,
        t_max: f64,
        observer: &mut dyn FnMut(f64, &[f64; 6]),
    ) -> tetherdyn_numerics::Solution<6> {
        let (method, so, span) = (self.method, &self.so, Span::new(t, y, t_max));
        let ts = self.ts;
        match phase {
            Phase::Sliding => {
                let events = crate::short::ip::cartesian_end_events();
                solve(method, &self.sliding, &span, so, &events, observer)
            }
            Phase::Held => {
                let slide = move |_t: f64, y: &[f64; 6]| demanded_tension(y) - ts;
                let slack = |_t: f64, y: &[f64; 6]| demanded_tension(y);
                let events = [
                    Event {
                        g: &slide,
                        direction: Direction::Rising,
                        terminal: true,
                    },
                    Event {
                        g: &slack,
                        direction: Direction::Falling,
                        terminal: true,
                    },
                ];
                solve(method, &Held, &span, so, &events, observer)
            }
            Phase::Slack => {
                let h2 = hold * hold;
                let taut = move |_t: f64, y: &[f64; 6]| y[0] * y[0] + y[1] * y[1] + y[2] * y[2] - h2;
                let events = [Event {
                    g: &taut,
                    direction: Direction::Rising,
                    terminal: true,
                }];
                solve(method, &self.free, &span, so, &events, observer)
            }
        }
    }
}

/// The stick-slip run from the Cartesian state `y0` at t~ = 0 in phase `start` (for `Held` and
/// `Slack` the held length is |r~(0)|; a `Held` start removes the radial velocity first).
pub fn stick_slip_from(
    brake: &StickSlip<'_>,
    y0: [f64; 6],
    start: BrakePhase,
    opts: &SweepOptions,
    sample_interval: Option<f64>,
    observer: &mut dyn FnMut(f64, &[f64; 6]),
) -> StickSlipRun {
    let law = brake.law;
    let so = Options {
        rtol: opts.rtol,
        atol: opts.atol,
        sample_interval,
        ..Options::default()
    };
    let spherical = opts.formulation == Formulation::Spherical;
    let mut obs = |t: f64, y: &[f64; 6]| {
        if spherical {
            observer(t, &Cartesian::to_spherical(y))
        } else {
            observer(t, y)
        }
    };
    // A static friction below the sliding friction at rest would let the sliding law reel the
    // tether in; it is taken as that friction (the CLI refuses such input).
    let ts = brake.nd_static_friction.max(law.tension(opts.eps, 0.0));
    let phases = Phases {
        method: opts.method.into(),
        so,
        sliding: Cartesian { law: *law },
        free: Cartesian {
            law: TensionLaw::Constant { nd_tension: 0.0 },
        },
        ts,
    };
    let mut stats = Stats::default();
    let mut t = 0.0;
    let mut y = y0;
    let mut phase = start;
    let mut hold = Cartesian::length(&y);
    let mut switches = 0usize;
    let mut log = vec![(0.0, start)];
    if start == Phase::Held {
        phase = decide(&mut y, ts);
        if phase != start {
            log.push((0.0, phase));
        }
    }
    let outcome = loop {
        if switches > MAX_SWITCHES {
            break Outcome::DidNotFinish;
        }
        if t >= opts.t_max {
            break match phase {
                Phase::Sliding => Outcome::DidNotFinish,
                Phase::Held | Phase::Slack => Outcome::Held,
            };
        }
        let first = switches == 0;
        let mut seg_obs = |tt: f64, yy: &[f64; 6]| {
            // Each segment starts where the last ended; report that point once.
            if first || tt > t {
                obs(tt, yy)
            }
        };
        let sol = phases.segment(phase, (t, y), hold, opts.t_max, &mut seg_obs);
        stats.accepted += sol.stats.accepted;
        stats.rejected += sol.stats.rejected;
        stats.rhs_evals += sol.stats.rhs_evals;
        t = sol.t;
        y = sol.y;
        switches += 1;
        let event = match sol.termination {
            Termination::Event { index } => index,
            Termination::EndTime => {
                break match phase {
                    Phase::Sliding => Outcome::DidNotFinish,
                    Phase::Held | Phase::Slack => Outcome::Held,
                }
            }
            _ => break Outcome::Failed,
        };
        phase = match (phase, event) {
            (Phase::Sliding, 1) => break Outcome::Full,
            (Phase::Sliding, _) => {
                let p = decide(&mut y, ts);
                if p == Phase::Held {
                    hold = Cartesian::length(&y);
                }
                p
            }
            (Phase::Held, 0) => Phase::Sliding,
            (Phase::Held, _) => Phase::Slack,
            (Phase::Slack, _) => {
                // Taut again at L~hold: back onto the sphere exactly, then the stop test.
                let r = Cartesian::length(&y);
                for v in y.iter_mut().take(3) {
                    *v *= hold / r;
                }
                decide(&mut y, ts)
            }
        };
        log.push((t, phase));
    };
    let final_fraction = match outcome {
        Outcome::Full => 1.0,
        Outcome::Held => hold,
        _ => Cartesian::length(&y),
    };
    let end = DeployEnd {
        outcome,
        final_fraction,
        stop_time: t,
        steps: stats.accepted as u32,
        rejected: stats.rejected as u32,
        closest_rate: f64::INFINITY,
    };
    StickSlipRun {
        end,
        stats,
        switches: log,
    }
}
