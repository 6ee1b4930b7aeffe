//! Finding the earliest crossing of an event function inside one accepted step, including pairs of
//! crossings between two step ends that a sign test at the ends cannot see.
//!
//! Both drivers ([`crate::solve`] and [`crate::batch`]) use the same two parts:
//!
//! 1. a **filter** ([`may_cross_inside`]) that decides from the values g0, g1 and the rates ġ0, ġ1
//!    at the two step ends whether the step can hide a pair of crossings. It is the mean-value
//!    bound: a root at s in (0, 1) of a function with g0, g1 of one sign needs
//!    |g0| + |g1| <= max over the step of |dg/ds|. The filter estimates that maximum by
//!    `SAFETY * h * max(|ġ0|, |ġ1|)`; for any parabola the estimate with factor 1 is already exact
//!    (a parabola with a root pair inside has |g0| + |g1| < max(|ġ0|, |ġ1|) h), and the factor
//!    [`FILTER_SAFETY`] = 1.5 covers the higher-order terms of a resolved step;
//! 2. the **search** ([`earliest_crossing`]) on the dense output of a step that the filter (or a sign
//!    change) flags: g is sampled at [`SAMPLES`] equal sub-intervals; the earliest sub-interval with a
//!    sign change in the event's direction is a bracket; a sampled local extremum that points toward
//!    zero (a minimum of positive values for a falling event, a maximum of negative values for a
//!    rising one) is refined by golden-section search, and if the refined extremum has crossed zero
//!    the crossing is bracketed between the extremum's left sample and the extremum. The first
//!    bracket in time is solved by Brent's method to the requested tolerance.

use crate::Direction;

/// Safety factor of the mean-value filter (see the module docs).
pub const FILTER_SAFETY: f64 = 1.5;
/// Sub-intervals sampled on a flagged step.
pub const SAMPLES: usize = 8;

/// Whether g going from `g0` to `g1` is a crossing in `dir` (g exactly 0 at the end counts).
#[inline(always)]
pub fn crosses(dir: Direction, g0: f64, g1: f64) -> bool {
    let rising = g0 < 0.0 && g1 >= 0.0;
    let falling = g0 > 0.0 && g1 <= 0.0;
    match dir {
        Direction::Rising => rising,
        Direction::Falling => falling,
        Direction::Either => rising || falling,
    }
}

/// Whether a step of length `h` whose event function has values `g0`, `g1` and time derivatives
/// `gd0`, `gd1` at its ends may hold a pair of crossings between the ends (a sign test at the ends
/// aside): g must have an extremum inside, so the end rates differ in sign (or one is zero), and
/// the extremum must reach zero, which the mean-value bound allows only when
/// |g0| + |g1| <= `FILTER_SAFETY` h max(|ġ0|, |ġ1|). (A step whose g has two extrema, g' changing
/// sign twice, is not flagged; the step-size control resolves g far better than that.)
/// Non-finite data always flags the step.
#[inline(always)]
pub fn may_cross_inside(g0: f64, g1: f64, gd0: f64, gd1: f64, h: f64) -> bool {
    let finite = (g0 + g1 + gd0 + gd1).is_finite();
    let monotone = gd0 * gd1 > 0.0;
    let far = g0.abs() + g1.abs() > FILTER_SAFETY * h * gd0.abs().max(gd1.abs());
    !finite || !(monotone || far)
}

/// The ends of one step of an event function g(s), s in [0, 1]: the values `g0` = g(0),
/// `g1` = g(1) and the slopes `gd0`, `gd1` = dg/ds there.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepEnds {
    /// g(0).
    pub g0: f64,
    /// g(1).
    pub g1: f64,
    /// dg/ds at s = 0.
    pub gd0: f64,
    /// dg/ds at s = 1.
    pub gd1: f64,
}

impl StepEnds {
    /// The ends from their values and slopes.
    pub const fn new(g0: f64, g1: f64, gd0: f64, gd1: f64) -> Self {
        StepEnds { g0, g1, gd0, gd1 }
    }
}

/// The earliest crossing in `dir` inside one step, in s in (0, 1], from the step's `ends` (the
/// values `g0`, `g1` and the slopes `sd0`, `sd1` = dg/ds): a sign change with g monotone at both
/// ends (slopes of the sign of g1 − g0) is solved directly; a sign change otherwise, or a step
/// that [`may_cross_inside`] flags, is searched by [`earliest_crossing`] (which lowers `closest`).
pub fn step_crossing(
    g: &mut dyn FnMut(f64) -> f64,
    ends: &StepEnds,
    dir: Direction,
    tol: f64,
    closest: &mut f64,
) -> Option<f64> {
    let StepEnds {
        g0,
        g1,
        gd0: sd0,
        gd1: sd1,
    } = *ends;
    let cross = crosses(dir, g0, g1);
    if cross && sd0 * sd1 > 0.0 && (g1 - g0) * sd0 > 0.0 {
        return Some(brent(g, 0.0, 1.0, g0, g1, tol));
    }
    if cross || may_cross_inside(g0, g1, sd0, sd1, 1.0) {
        return earliest_crossing(g, &StepEnds::new(g0, g1, sd0, sd1), dir, tol, closest);
    }
    None
}

/// Brent's method (zeroin) on [a, b] with g(a)·g(b) < 0 or g(b) = 0. Returns the end of the final
/// bracket (width ≤ ~tol) on the side of `b`'s sign, so that the reported point has already crossed.
pub fn brent(g: &mut dyn FnMut(f64) -> f64, a: f64, b: f64, ga: f64, gb: f64, tol: f64) -> f64 {
    if gb == 0.0 {
        return b;
    }
    let post_sign = gb.signum();
    let (mut a, mut b, mut fa, mut fb) = (a, b, ga, gb);
    let (mut c, mut fc) = (a, fa);
    let mut d = b - a;
    let mut e = d;
    for _ in 0..200 {
        if (fb > 0.0 && fc > 0.0) || (fb < 0.0 && fc < 0.0) {
            c = a;
            fc = fa;
            d = b - a;
            e = d;
        }
        if fc.abs() < fb.abs() {
            a = b;
            b = c;
            c = a;
            fa = fb;
            fb = fc;
            fc = fa;
        }
        let tol1 = 2.0 * f64::EPSILON * b.abs() + 0.5 * tol;
        let xm = 0.5 * (c - b);
        if fb == 0.0 || xm.abs() <= tol1 {
            break;
        }
        if e.abs() >= tol1 && fa.abs() > fb.abs() {
            // Inverse quadratic interpolation or secant.
            let s = fb / fa;
            let (mut p, mut q);
            if a == c {
                p = 2.0 * xm * s;
                q = 1.0 - s;
            } else {
                let qq = fa / fc;
                let r = fb / fc;
                p = s * (2.0 * xm * qq * (qq - r) - (b - a) * (r - 1.0));
                q = (qq - 1.0) * (r - 1.0) * (s - 1.0);
            }
            if p > 0.0 {
                q = -q;
            } else {
                p = -p;
            }
            if 2.0 * p < (3.0 * xm * q - (tol1 * q).abs()).min((e * q).abs()) {
                e = d;
                d = p / q;
            } else {
                d = xm;
                e = d;
            }
        } else {
            d = xm;
            e = d;
        }
        a = b;
        fa = fb;
        b += if d.abs() > tol1 { d } else { tol1.copysign(xm) };
        fb = g(b);
    }
    if fb == 0.0 || fb.signum() == post_sign || !fc.is_finite() {
        b
    } else {
        c
    }
}

/// Golden-section search for the extremum of `g` on [a, b] that lies toward zero from `sign`'s
/// side (`sign` > 0: the minimum of a positive function; < 0: the maximum of a negative one).
/// Stops as soon as the extremum has crossed zero. Returns (s, g(s)).
fn golden_toward_zero(g: &mut dyn FnMut(f64) -> f64, a: f64, b: f64, sign: f64) -> (f64, f64) {
    const R: f64 = 0.618_033_988_749_894_8;
    let (mut a, mut b) = (a, b);
    // Minimise sign * g.
    let mut c = b - R * (b - a);
    let mut d = a + R * (b - a);
    let mut gc = g(c);
    let mut gd = g(d);
    for _ in 0..60 {
        if sign * gc <= 0.0 {
            return (c, gc);
        }
        if sign * gd <= 0.0 {
            return (d, gd);
        }
        if (b - a) <= 1e-12 {
            break;
        }
        if sign * gc < sign * gd {
            b = d;
            d = c;
            gd = gc;
            c = b - R * (b - a);
            gc = g(c);
        } else {
            a = c;
            c = d;
            gc = gd;
            d = a + R * (b - a);
            gd = g(d);
        }
    }
    if sign * gc < sign * gd {
        (c, gc)
    } else {
        (d, gd)
    }
}

/// The earliest crossing in `dir` of `g(s)` on (0, 1], where the `ends` give g(0) = `g0`,
/// g(1) = `g1`, and `gd0`, `gd1` = dg/ds at the ends (used to look for an extremum right at an
/// end). `tol` is the tolerance in s. Returns s on the already-crossed side of the root, or `None`. `closest` is
/// lowered to the |g| of every extremum refined toward zero (the closest approach of a graze; for
/// a pair found through its extremum, the |g| of the first crossed point found).
pub fn earliest_crossing(
    g: &mut dyn FnMut(f64) -> f64,
    ends: &StepEnds,
    dir: Direction,
    tol: f64,
    closest: &mut f64,
) -> Option<f64> {
    let StepEnds { g0, g1, gd0, gd1 } = *ends;
    const M: usize = SAMPLES;
    let s: [f64; M + 1] = std::array::from_fn(|j| j as f64 / M as f64);
    let mut v = [0.0; M + 1];
    v[0] = g0;
    v[M] = g1;
    for (vj, &sj) in v[1..M].iter_mut().zip(&s[1..M]) {
        *vj = g(sj);
    }
    // Extremum candidates toward zero: sign +1 looks for a minimum of positive values (a falling
    // crossing), -1 for a maximum of negative values (a rising crossing).
    let wants = |sign: f64| match dir {
        Direction::Falling => sign > 0.0,
        Direction::Rising => sign < 0.0,
        Direction::Either => true,
    };
    for j in 0..M {
        let (a, b) = (s[j], s[j + 1]);
        if crosses(dir, v[j], v[j + 1]) {
            return Some(brent(g, a, b, v[j], v[j + 1], tol));
        }
        // A hidden pair around node j+1 (interior local extremum), or right after the start
        // (j = 0, the function heads toward zero at s = 0 but the first sample has turned back),
        // or right before the end (j = M-1, the function turns back after the last node).
        let sign = if v[j + 1] > 0.0 {
            1.0
        } else if v[j + 1] < 0.0 {
            -1.0
        } else {
            0.0
        };
        let mut bracket: Option<(f64, f64, f64)> = None;
        if sign != 0.0 && wants(sign) {
            let toward = |x: f64| sign * x; // larger = farther from zero
            if j + 1 < M {
                let (l, m, r) = (toward(v[j]), toward(v[j + 1]), toward(v[j + 2]));
                if m <= l && m <= r && m <= (l - m).max(r - m) {
                    bracket = Some((s[j], s[j + 2], v[j]));
                }
            }
            if bracket.is_none() && j == 0 && sign * gd0 < 0.0 && toward(v[0]) <= toward(v[1]) {
                // Falls toward zero at the start, then turns: the extremum is in (0, s1).
                let (l, m) = (toward(v[0]), toward(v[1]));
                if l <= (m - l) + (-sign * gd0) / M as f64 {
                    bracket = Some((s[0], s[1], v[0]));
                }
            }
            if bracket.is_none() && j + 1 == M && sign * gd1 > 0.0 && toward(v[M]) <= toward(v[M - 1]) {
                let (l, m) = (toward(v[M - 1]), toward(v[M]));
                if m <= (l - m) + (sign * gd1) / M as f64 {
                    bracket = Some((s[M - 1], s[M], v[M - 1]));
                }
            }
        }
        if let Some((a, b, ga)) = bracket {
            let (sm, gm) = golden_toward_zero(g, a, b, sign);
            *closest = closest.min(gm.abs());
            if crosses(dir, ga, gm) {
                return Some(brent(g, a, sm, ga, gm, tol));
            }
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn brent_returns_post_crossing_side() {
        let mut g = |t: f64| t - 0.3;
        let r = brent(&mut g, 0.0, 1.0, -0.3, 0.7, 1e-13);
        assert!((r - 0.3).abs() < 1e-13 && r - 0.3 >= 0.0);
        let mut g = |t: f64| 0.3 - t * t;
        let r = brent(&mut g, 0.0, 1.0, 0.3, -0.7, 1e-13);
        assert!((r - 0.3f64.sqrt()).abs() < 1e-13 && 0.3 - r * r <= 0.0);
    }

    #[test]
    fn crossing_rules() {
        assert!(crosses(Direction::Rising, -1.0, 0.0));
        assert!(!crosses(Direction::Rising, 1.0, -1.0));
        assert!(crosses(Direction::Falling, 1.0, -1.0));
        assert!(!crosses(Direction::Falling, 0.0, -1.0));
        assert!(crosses(Direction::Either, 1.0, 0.0));
        assert!(!crosses(Direction::Either, f64::NAN, 1.0));
    }

    /// A parabola dipping below zero between positive ends, at many positions and depths: the
    /// filter flags the step and the search returns the first root (closed form).
    #[test]
    fn hidden_root_pairs_of_parabolas_are_found() {
        for ci in 1..40 {
            let c = ci as f64 / 40.0;
            for depth in [1e-9, 1e-6, 1e-3, 0.1] {
                let a = 1.0;
                let g = |s: f64| a * (s - c) * (s - c) - depth;
                let (g0, g1) = (g(0.0), g(1.0));
                if g0 <= 0.0 || g1 <= 0.0 {
                    continue;
                }
                let (gd0, gd1) = (-2.0 * a * c, 2.0 * a * (1.0 - c));
                assert!(
                    may_cross_inside(g0, g1, gd0, gd1, 1.0),
                    "filter, c={c} depth={depth}"
                );
                let mut gm = g;
                let r = earliest_crossing(
                    &mut gm,
                    &StepEnds::new(g0, g1, gd0, gd1),
                    Direction::Falling,
                    1e-14,
                    &mut { f64::INFINITY },
                )
                .unwrap_or_else(|| panic!("missed c={c} depth={depth}"));
                let exact = c - (depth / a).sqrt();
                assert!((r - exact).abs() < 1e-9, "c={c} depth={depth}: {r} vs {exact}");
                assert!(g(r) <= 0.0);
                // The same pair is not a rising crossing's business... but its second root is.
                let mut gm = g;
                let r2 = earliest_crossing(
                    &mut gm,
                    &StepEnds::new(g0, g1, gd0, gd1),
                    Direction::Rising,
                    1e-14,
                    &mut { f64::INFINITY },
                );
                if let Some(r2) = r2 {
                    assert!((r2 - (c + (depth / a).sqrt())).abs() < 1e-9);
                }
            }
        }
    }

    /// The same parabola just above zero: no crossing is reported.
    #[test]
    fn grazing_without_crossing_reports_none() {
        for ci in 1..40 {
            let c = ci as f64 / 40.0;
            let g = |s: f64| (s - c) * (s - c) + 1e-9;
            let mut gm = g;
            let r = earliest_crossing(
                &mut gm,
                &StepEnds::new(g(0.0), g(1.0), -2.0 * c, 2.0 * (1.0 - c)),
                Direction::Falling,
                1e-14,
                &mut { f64::INFINITY },
            );
            assert_eq!(r, None, "c={c}");
        }
    }

    /// A monotone function far from zero is not flagged; near its root it is.
    #[test]
    fn filter_is_quiet_far_from_roots() {
        // g = s - 5 over a unit step: |g0| + |g1| = 9 > 1.5.
        assert!(!may_cross_inside(-5.0, -4.0, 1.0, 1.0, 1.0));
        // Monotone (rates of one sign): no pair can hide inside, however close to zero.
        assert!(!may_cross_inside(-0.5, -0.1, 1.0, 1.0, 1.0));
        // An extremum inside (rates of opposite signs) near zero is flagged, far from zero not.
        assert!(may_cross_inside(0.1, 0.1, -1.0, 1.0, 1.0));
        assert!(!may_cross_inside(2.0, 2.0, -1.0, 1.0, 1.0));
        assert!(may_cross_inside(f64::NAN, 1.0, 1.0, 1.0, 1.0));
    }

    /// Of two crossings in one step the earlier is returned, also when the later one is a sign
    /// change at the ends and the earlier a hidden pair.
    #[test]
    fn earliest_of_pair_and_sign_change() {
        // Positive at 0, dips below zero around 0.2, back up, then falls below zero at the end.
        let g = |s: f64| (s - 0.2) * (s - 0.2) - 1e-4 - 0.7 * s * s * s;
        assert!(g(0.0) > 0.0 && g(1.0) < 0.0 && g(0.6) > 0.0);
        let mut gm = g;
        let r = earliest_crossing(
            &mut gm,
            &StepEnds::new(g(0.0), g(1.0), -0.4, -0.5),
            Direction::Falling,
            1e-14,
            &mut { f64::INFINITY },
        )
        .unwrap();
        // The first root is the dip's, below s = 0.2 (the vertex of the square).
        assert!(r < 0.2, "{r}");
        assert!(g(r) <= 0.0 && g(r - 1e-9) > 0.0 && (0..100).all(|k| g(r * k as f64 / 100.0) > 0.0));
    }
}
