//! What each subcommand accepts of the shared argument groups.
//!
//! The mission and numerics groups are shared by the short-tether commands, but not every
//! command runs every deployer law: `study`, `design` and `identify` run the passive laws
//! (constant, quadratic and barberpole friction), `map` adds the feedback and reference laws, only `deploy` runs the
//! prescribed law, and `deploy` integrates one trajectory (no threads, no failed IPs to keep);
//! the flexible model's start and sampling flags belong to `deploy` (`map` and `study` run
//! every IP from the deploying start).
//! The flags a command does not take are hidden from its `--help`, its `--law` help lists only
//! its laws, and giving such a flag is a one-line error (exit 2) naming it.

use clap::parser::ValueSource;
use clap::{ArgMatches, Command};
use tetherdyn_analysis::fields::{Field, Group, FIELDS};

/// The clap ids of the mission fields `pick` selects, in the library's table order.
fn ids(pick: impl Fn(&Field) -> bool) -> Vec<String> {
    FIELDS
        .iter()
        .filter(|f| f.cli && pick(f))
        .map(|f| f.name.replace('-', "_"))
        .collect()
}
/// Flags of the feedback law (the reference law takes them too but feedback-c).
fn feedback() -> Vec<String> {
    ids(|f| f.laws.contains(&"feedback"))
}
/// Flags of the reference law alone.
fn reference() -> Vec<String> {
    ids(|f| f.laws == ["reference"])
}
/// Flags of the prescribed law.
fn prescribed() -> Vec<String> {
    ids(|f| f.laws == ["prescribed"])
}
/// Flags of one flexible run (`deploy --model flexible`) that a map over the IPs does not use:
/// every IP is a deploying start and keeps only its end.
fn flex_run() -> Vec<String> {
    ids(|f| f.group == Group::FlexibleRun)
}
/// Flags of IP sweeps that one deployment does not use.
const SWEEP_ONLY: &[&str] = &["threads", "keep_going"];

const LAW_ALL: &str = "Tension law: constant (T = T0, default), quadratic (T = T0 + k L'^2), barberpole \
    ((T0 + k L'^2) e^(2 pi mu n), n = --turns), feedback (T = mbar Omega^2 [a (L - Lc) + b L'/Omega + \
    c L] in [t-min, t-max]), reference (feed-forward along a closed-form reference length plus feedback \
    on its length and rate errors) or prescribed (L follows --rate, --exp-c or --length-table; T is \
    computed)";
const LAW_MAP: &str = "Tension law: constant (T = T0, default), quadratic (T = T0 + k L'^2), barberpole \
    ((T0 + k L'^2) e^(2 pi mu n)), feedback (T = mbar Omega^2 [a (L - Lc) + b L'/Omega + c L] in \
    [t-min, t-max]) or reference (a reference length with feedback); the prescribed law runs \
    in `deploy` only";
const LAW_PASSIVE: &str = "Tension law: constant (T = T0, default), quadratic (T = T0 + k L'^2) or \
    barberpole ((T0 + k L'^2) e^(2 pi mu n)); feedback and reference run in `map` and `deploy`, \
    prescribed in `deploy`";

/// Per subcommand: the help of `--law`, the laws it runs (the library's list, in order: the
/// passive laws, feedback, prescribed) and the flags it does not accept (the barberpole law's
/// flags are accepted by every command: it is a friction law).
#[allow(clippy::type_complexity)]
fn table() -> [(&'static str, &'static str, &'static [&'static str], Vec<String>); 5] {
    let passive: Vec<String> = [feedback(), reference(), prescribed()].concat();
    let map: Vec<String> = [prescribed(), flex_run()].concat();
    let study: Vec<String> = [passive.clone(), flex_run()].concat();
    let laws = crate::args::choices::LAW;
    let sweep_only = SWEEP_ONLY.iter().map(|s| s.to_string()).collect();
    [
        ("deploy", LAW_ALL, laws, sweep_only),
        ("map", LAW_MAP, &laws[..5], map),
        ("study", LAW_PASSIVE, &laws[..3], study),
        ("design", LAW_PASSIVE, &laws[..3], passive.clone()),
        ("identify", LAW_PASSIVE, &laws[..3], passive),
    ]
}

/// The CLI with each subcommand's unaccepted flags hidden and its `--law` help narrowed.
pub fn command(mut cli: Command) -> Command {
    for (name, law, laws, hidden) in table() {
        cli = cli.mut_subcommand(name, |mut sub| {
            sub = sub.mut_arg("law", |a| {
                a.help(law).value_parser(crate::args::choices::OneOf(laws))
            });
            for id in hidden {
                sub = sub.mut_arg(&id, |a| a.hide(true));
            }
            sub
        });
    }
    cli
}

/// The one-line refusal of a flag the chosen subcommand does not accept, if one was given.
pub fn refused(m: &ArgMatches) -> Option<String> {
    let (name, sub) = m.subcommand()?;
    let (_, _, _, hidden) = table().into_iter().find(|(n, _, _, _)| *n == name)?;
    hidden
        .into_iter()
        .find(|id| sub.value_source(id) == Some(ValueSource::CommandLine))
        .map(|id| {
            let flag = id.replace('_', "-");
            let why = if feedback().contains(&id) {
                "a feedback-law flag; that law runs in `map` and `deploy`"
            } else if prescribed().contains(&id) {
                "a prescribed-law flag; that law runs in `deploy` only"
            } else if flex_run().contains(&id) {
                "a flag of one flexible run, `deploy --model flexible`; every IP here starts deploying"
            } else {
                "one deployment runs on one thread and has no IPs to keep going over"
            };
            format!("{flag}: not accepted by `tetherdyn {name}` ({why})")
        })
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::CommandFactory;

    #[test]
    fn every_listed_flag_exists_in_its_subcommand() {
        let cli = command(crate::Cli::command());
        for (name, _, _, hidden) in table() {
            let sub = cli.find_subcommand(name).expect(name);
            assert!(sub.get_arguments().any(|a| a.get_id() == "law"), "{name}");
            for id in hidden {
                let arg = sub.get_arguments().find(|a| a.get_id() == id.as_str());
                assert!(arg.is_some_and(|a| a.is_hide_set()), "{name}: {id}");
            }
        }
    }
}
