//! Progress bars: shown only on an interactive terminal and never with `--json`.

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressState, ProgressStyle};
use std::io::IsTerminal;
use std::sync::Mutex;
use tetherdyn_analysis::api::Observer;

/// A bar over `total` items with ETA and the rate in `unit` per second (`1234 trajectories/s`),
/// hidden when stdout is not a terminal or `quiet` is set. `what` names the run (`map`, `grid`),
/// `unit` what the bar counts, in the plural (`IPs`, `trajectories`).
pub fn bar(total: u64, quiet: bool, what: &str, unit: &str) -> ProgressBar {
    if quiet || !std::io::stdout().is_terminal() {
        return ProgressBar::with_draw_target(Some(total), ProgressDrawTarget::hidden());
    }
    let pb = ProgressBar::new(total);
    let unit = unit.to_string();
    pb.set_style(
        ProgressStyle::with_template(&format!(
            "{what} {{bar:40.cyan/blue}} {{pos}}/{{len}} [{{elapsed_precise}} < {{eta_precise}}] {{rate}}"
        ))
        .map(|s| {
            s.with_key(
                "rate",
                move |state: &ProgressState, w: &mut dyn std::fmt::Write| {
                    let _ = w.write_str(&rate_text(state.per_sec(), &unit));
                },
            )
        })
        .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    pb
}

/// The CLI's [`Observer`]: a progress bar per phase ([`bar`], hidden with `--json` or off a
/// terminal) and every note on stderr as it happens.
pub struct Bars {
    quiet: bool,
    /// `Some(lanes)`: note a long run before each phase ([`crate::args::num::warn_long_run`]).
    long_run: Option<bool>,
    bar: Mutex<Option<ProgressBar>>,
}

impl Bars {
    /// Bars hidden when `quiet` (`--json`).
    pub fn new(quiet: bool) -> Self {
        Bars {
            quiet,
            long_run: None,
            bar: Mutex::new(None),
        }
    }

    /// [`Bars::new`] that also notes a long run before each phase (`lanes`: whether the work
    /// runs in SIMD lanes, which sets the estimated rate).
    pub fn noting_long_runs(quiet: bool, lanes: bool) -> Self {
        Bars {
            long_run: Some(lanes),
            ..Bars::new(quiet)
        }
    }

    fn with(&self, f: impl FnOnce(&mut Option<ProgressBar>)) {
        let mut b = self.bar.lock().unwrap_or_else(|e| e.into_inner());
        f(&mut b);
    }
}

impl Observer for Bars {
    fn start(&self, what: &str, total: u64, unit: &str) {
        if let Some(lanes) = self.long_run {
            let _ = crate::args::num::warn_long_run(total as usize, lanes);
        }
        self.with(|b| *b = Some(bar(total, self.quiet, what, unit)));
    }

    fn advance(&self, n: u64) {
        self.with(|b| {
            if let Some(b) = b {
                b.inc(n);
            }
        });
    }

    fn finish(&self) {
        self.with(|b| {
            if let Some(b) = b.take() {
                b.finish_and_clear();
            }
        });
    }

    fn note(&self, line: &str) {
        // Nothing is left to report to when stderr itself fails.
        let _ = crate::errln!("{line}");
    }
}

/// The rate of a bar: `1234 trajectories/s`, `0.50 IPs/s` (two significant digits at least);
/// `- IPs/s` before there is one.
fn rate_text(per_sec: f64, unit: &str) -> String {
    if per_sec.is_finite() && per_sec >= 0.0 {
        format!("{} {unit}/s", crate::output::num_sig(per_sec, 0, 2))
    } else {
        format!("- {unit}/s")
    }
}

#[cfg(test)]
mod tests {
    use super::{bar, rate_text};

    #[test]
    fn the_rate_names_what_is_counted() {
        assert_eq!(rate_text(1234.4, "trajectories"), "1234 trajectories/s");
        assert_eq!(rate_text(12.0, "points"), "12 points/s");
        assert_eq!(rate_text(0.5, "IPs"), "0.50 IPs/s");
        assert_eq!(rate_text(2.5e7, "trajectories"), "2.500e7 trajectories/s");
        assert_eq!(rate_text(f64::NAN, "IPs"), "- IPs/s");
        assert_eq!(rate_text(f64::INFINITY, "IPs"), "- IPs/s");
    }

    #[test]
    fn a_quiet_bar_is_hidden() {
        let pb = bar(10, true, "map", "IPs");
        assert!(pb.is_hidden());
        pb.inc(3);
        assert_eq!(pb.position(), 3);
    }
}
