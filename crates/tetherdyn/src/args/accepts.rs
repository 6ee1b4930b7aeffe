//! What each subcommand accepts of the shared argument groups.
//!
//! The mission and numerics groups are shared by the short-tether commands, but not every
//! command runs every deployer law: `study`, `design` and `identify` run the passive laws
//! (constant, quadratic and barberpole friction), `map` adds the feedback and reference laws, only `deploy` runs the
//! prescribed law, and `deploy` integrates one trajectory (no threads, no failed IPs to keep);
//! the flexible model's start and sampling flags belong to `deploy` (`map` and `study` run
//! every IP from the deploying start).
//! The flags a command does not take are hidden from its `--help`, its `--law` help lists only
//! its laws, and giving such a flag is a one-line error (exit 2) naming it: the rule and its
//! message are the library's ([`tetherdyn_analysis::fields::refuse`]), which the server and
//! Python apply too.

use clap::parser::ValueSource;
use clap::{ArgMatches, Command};
use tetherdyn_analysis::fields;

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

/// Per subcommand: the help of `--law` and the laws it runs (the library's list, in order: the
/// passive laws, feedback, reference, prescribed). The flags it does not accept are the
/// library's rule ([`fields::accepts`]).
fn table() -> [(&'static str, &'static str, &'static [&'static str]); 5] {
    let laws = crate::args::choices::LAW;
    [
        ("deploy", LAW_ALL, laws),
        ("map", LAW_MAP, &laws[..5]),
        ("study", LAW_PASSIVE, &laws[..3]),
        ("design", LAW_PASSIVE, &laws[..3]),
        ("identify", LAW_PASSIVE, &laws[..3]),
    ]
}

/// The clap ids of the flags of `sub` that the library's rule refuses for command `name`.
fn hidden(name: &str, sub: &Command) -> Vec<String> {
    sub.get_arguments()
        .filter(|a| a.get_long().is_some_and(|l| !fields::accepts(name, l)))
        .map(|a| a.get_id().to_string())
        .collect()
}

/// The CLI with each subcommand's unaccepted flags hidden and its `--law` help narrowed.
pub fn command(mut cli: Command) -> Command {
    for (name, law, laws) in table() {
        cli = cli.mut_subcommand(name, |mut sub| {
            sub = sub.mut_arg("law", |a| {
                a.help(law).value_parser(crate::args::choices::OneOf(laws))
            });
            for id in hidden(name, &sub) {
                sub = sub.mut_arg(&id, |a| a.hide(true));
            }
            sub
        });
    }
    cli
}

/// The one-line refusal of a flag the chosen subcommand does not accept, if one was given: the
/// library's rule over the flags given on the command line ([`fields::refuse`]; a mission file's
/// fields are the mission's rules').
pub fn refused(m: &ArgMatches) -> Option<String> {
    let (name, sub) = m.subcommand()?;
    table().iter().find(|(n, _, _)| *n == name)?;
    let given: Vec<String> = sub
        .ids()
        .filter(|id| sub.value_source(id.as_str()) == Some(ValueSource::CommandLine))
        .map(|id| id.as_str().replace('_', "-"))
        .collect();
    fields::refuse(name, given).err().map(|e| e.to_string())
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::CommandFactory;

    #[test]
    fn every_refused_flag_is_hidden_in_its_subcommand() {
        let cli = command(crate::Cli::command());
        let raw = crate::Cli::command();
        for (name, _, _) in table() {
            let sub = cli.find_subcommand(name).expect(name);
            assert!(sub.get_arguments().any(|a| a.get_id() == "law"), "{name}");
            let ids = hidden(name, raw.find_subcommand(name).unwrap());
            assert!(!ids.is_empty(), "{name}");
            for id in ids {
                let arg = sub.get_arguments().find(|a| a.get_id() == id.as_str());
                assert!(arg.is_some_and(|a| a.is_hide_set()), "{name}: {id}");
            }
        }
    }

    #[test]
    fn the_refusal_is_the_librarys() {
        let m = command(crate::Cli::command())
            .try_get_matches_from(["tetherdyn", "map", "--law", "prescribed", "--rate", "0.5"])
            .unwrap();
        assert_eq!(
            refused(&m).unwrap(),
            "rate: not accepted by `tetherdyn map` (a prescribed-law flag; that law runs in `deploy` only)"
        );
    }
}
