//! What each command accepts: the commands column of the field tables ([`super::FIELDS`],
//! [`super::OPTIONS`]) and the one refusal of a field a command does not take, applied by every
//! front end to the fields its user gave (the CLI's flags, the server's JSON fields, Python's
//! keywords), with one message: `rate: not accepted by \`tetherdyn map\` (a prescribed-law
//! flag; that law runs in \`deploy\` only)`.
//!
//! The short-tether commands share the mission and numerics fields, but not every command runs
//! every deployer law: `study`, `design` and `identify` run the passive laws (constant, quadratic
//! and barberpole friction), `map` adds the feedback and reference laws, only `deploy` runs the
//! prescribed law, and `deploy` integrates one trajectory (no threads, no failed IPs to keep);
//! the flexible model's start and sampling fields belong to `deploy` (`map` and `study` run
//! every IP from the deploying start). Laws: docs/laws.md.

use super::options::OPTIONS;
use super::table::{Field, Group, COMMANDS, FIELDS};
use crate::InputError;

/// The field named `name` in either table (the mission's or the options').
fn any_field(name: &str) -> Option<&'static Field> {
    FIELDS.iter().chain(OPTIONS).find(|f| f.name == name)
}

/// Whether `command` accepts the field `name` (a name of no table, or a command the rule does
/// not govern, is not this rule's to refuse: true).
pub fn accepts(command: &str, name: &str) -> bool {
    match any_field(name) {
        Some(f) if COMMANDS.contains(&command) => f.commands.contains(&command),
        _ => true,
    }
}

/// Why `command` refuses `f`, and the rank of the reason (the refusal names the given field of
/// the lowest rank, then the first in table order).
fn why(f: &Field) -> (usize, &'static str) {
    if f.laws.contains(&"feedback") {
        (0, "a feedback-law flag; that law runs in `map` and `deploy`")
    } else if f.laws == ["reference"] {
        (1, "a reference-law flag; that law runs in `map` and `deploy`")
    } else if f.laws == ["prescribed"] {
        (2, "a prescribed-law flag; that law runs in `deploy` only")
    } else if f.group == Group::FlexibleRun {
        (
            3,
            "a flag of one flexible run, `deploy --model flexible`; every IP here starts deploying",
        )
    } else if f.group == Group::Numerics {
        (
            4,
            "one deployment runs on one thread and has no IPs to keep going over",
        )
    } else {
        (5, "not a field of this command")
    }
}

/// Refuses the first of the given fields (by name, kebab-case or Python's snake_case) that
/// `command` does not accept: `field: not accepted by \`tetherdyn command\` (why)`, naming the
/// field. The rule governs the fields a command shares with the others and takes only in part:
/// a law's parameters, one flexible run's fields and the sweeps' options; a field of a group the
/// command does not take at all is each front end's to refuse as unknown (clap's error, the
/// server's `request: unknown field`, Python's own message).
pub fn refuse<K: AsRef<str>>(command: &str, given: impl IntoIterator<Item = K>) -> Result<(), InputError> {
    let names: Vec<String> = given.into_iter().map(|k| k.as_ref().replace('_', "-")).collect();
    let first = FIELDS
        .iter()
        .chain(OPTIONS)
        .enumerate()
        .filter(|(_, f)| names.iter().any(|n| n == f.name) && !accepts(command, f.name))
        .filter(|(_, f)| why(f).0 < 5)
        .min_by_key(|(i, f)| (why(f).0, *i));
    match first {
        Some((_, f)) => Err(InputError::field(
            f.name,
            format!("not accepted by `tetherdyn {command}` ({})", why(f).1),
        )),
        None => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_command_refuses_the_fields_of_the_laws_it_does_not_run() {
        let err = |c: &str, g: &[&str]| refuse(c, g.iter()).unwrap_err().to_string();
        assert_eq!(
            err("map", &["law", "rate"]),
            "rate: not accepted by `tetherdyn map` (a prescribed-law flag; that law runs in `deploy` only)"
        );
        assert_eq!(
            err("study", &["t_max", "law"]),
            "t-max: not accepted by `tetherdyn study` (a feedback-law flag; that law runs in `map` and `deploy`)"
        );
        assert_eq!(
            err("deploy", &["keep-going", "threads"]),
            "threads: not accepted by `tetherdyn deploy` (one deployment runs on one thread and has no IPs to keep going over)"
        );
        // The feedback flags before the others, whatever their order in the table.
        assert!(err("design", &["rate", "reference-shape", "t-min"]).starts_with("t-min: "));
        assert!(err("map", &["sample-interval"]).starts_with("sample-interval: "));
        assert!(refuse("deploy", ["rate", "t-max", "sample-interval", "theta"]).is_ok());
        assert!(refuse("map", ["segments", "t-max", "threads", "nd-tension"]).is_ok());
        assert!(refuse("long", ["rate"]).is_ok());
        // A group the command does not take at all is the front end's to refuse.
        assert!(refuse("deploy", ["ip-step", "points"]).is_ok());
        assert!(!accepts("deploy", "ip-step"));
    }
}
