//! The JSON requests of the API: a request is one flat object whose keys are the command's flag
//! names (`tension`, `nd-speed`, `ip-step`, `nd-tension-range`, ...): the library's field tables
//! ([`tetherdyn_analysis::fields::FIELDS`] for the mission, [`fields::OPTIONS`] for the
//! numerics, the IP grid and the grid), converted by the library as every front end's, so the
//! library validates a request exactly as it validates the flags, with the same one-line
//! messages. A quantity is a string with a unit (`"75mN"`) or a bare SI number; a range is
//! `"MIN,MAX"` or `[MIN, MAX]`; `null` is "not given".

use serde_json::{Map, Value};
use tetherdyn_analysis::error::input;
use tetherdyn_analysis::fields::{self, Dialect, Group, OptionInput, OPTIONS};
use tetherdyn_analysis::mission::MissionInput;
use tetherdyn_analysis::InputError;

type Result<T> = std::result::Result<T, InputError>;

/// A request's mission fields: the library's input (the server reads no mission file).
pub struct Mission(MissionInput);

impl Mission {
    /// The input (there is no file under it).
    pub fn input(self) -> MissionInput {
        self.0
    }
}

/// The mission and deployer-law fields (`map`, `deploy`): the library's table, in its order.
const MISSION_FIELDS: &[&str] = &fields::server_names::<{ fields::server_count(false) }>(false);
/// `deploy`'s initial position: the library's table, in its order.
pub const DEPLOY_FIELDS: &[&str] = &fields::server_names::<{ fields::server_count(true) }>(true);
/// The grid's fields of the mission's table (its brake), taken by `grid`.
const GRID_BRAKE: [&str; 2] = ["brake", "nd-static-friction"];

/// The request fields of the option group `group`, in the table's order.
fn options_of(group: Group) -> Vec<&'static str> {
    OPTIONS
        .iter()
        .filter(|f| f.json && f.group == group)
        .map(|f| f.name)
        .collect()
}

/// The mission and deployer-law fields (`map`, `deploy`).
pub fn mission_fields() -> Vec<&'static str> {
    MISSION_FIELDS.to_vec()
}
/// The integrator fields of `command` (`deploy` takes no sweep options: the library's rule).
pub fn num_fields(command: &str) -> Vec<&'static str> {
    let mut v = options_of(Group::Numerics);
    v.retain(|name| fields::accepts(command, name));
    v
}
/// The IP-grid fields (`map`, `grid`).
pub fn ip_fields() -> Vec<&'static str> {
    options_of(Group::IpGrid)
}
/// The grid's axes, law and brake (`grid`).
pub fn grid_fields() -> Vec<&'static str> {
    let mut v = options_of(Group::Grid);
    v.extend(GRID_BRAKE);
    v
}
/// The mission's fields a request does not list but reads, for the dumbbell to refuse them by
/// name as it refuses the CLI's flags (`segments: only used by the flexible model ...`).
const FLEXIBLE: [Group; 4] = [
    Group::FlexibleTether,
    Group::FlexibleOrbit,
    Group::FlexibleRun,
    Group::FlexibleLimit,
];

/// Flags of the CLI that the server refuses, with the reason (and the fields the tables mark
/// refused, [`fields::Field::json_refused`]).
const REFUSED: &[(&str, &str)] = &[("mission", "the server reads no files; give the mission's fields")];

/// The largest nondimensional time limit one request may integrate to (the CLI allows 1e6).
pub const MAX_TIME_LIMIT: f64 = 1000.0;

/// One request's fields, taken one by one; [`Fields::finish`] refuses any left over.
pub struct Fields {
    map: Map<String, Value>,
}

impl Fields {
    /// Parses a request body: a JSON object (an empty body is the empty object).
    pub fn parse(body: &[u8]) -> Result<Self> {
        if body.iter().all(u8::is_ascii_whitespace) {
            return Ok(Self { map: Map::new() });
        }
        match serde_json::from_slice::<Value>(body) {
            Ok(Value::Object(map)) => Ok(Self { map }),
            Ok(other) => Err(input(format!(
                "request: expected a JSON object of fields, got {}",
                kind(&other)
            ))),
            Err(e) => Err(input(format!("request: invalid JSON: {e}"))),
        }
    }

    fn take(&mut self, key: &str) -> Option<Value> {
        self.map.remove(key).filter(|v| !v.is_null())
    }

    /// A range as the CLI's `MIN,MAX` text: from that text or from `[MIN, MAX]`.
    fn range(&mut self, key: &str) -> Result<Option<fields::Value>> {
        match self.take(key) {
            None => Ok(None),
            Some(Value::String(s)) => Ok(Some(fields::Value::Text(s))),
            Some(Value::Array(a)) if a.len() == 2 && a.iter().all(Value::is_number) => {
                let f = |v: &Value| format!("{}", v.as_f64().unwrap_or(f64::NAN));
                Ok(Some(fields::Value::Text(format!("{},{}", f(&a[0]), f(&a[1])))))
            }
            Some(v) => Err(input(format!(
                "{key}: expected \"MIN,MAX\" or [MIN, MAX], got {}",
                kind(&v)
            ))),
        }
    }

    /// Refuses any field not taken, naming the first (in key order) and the endpoint's fields.
    pub fn finish(self, allowed: &[&[&str]]) -> Result<()> {
        let Some(key) = self.map.keys().next() else {
            return Ok(());
        };
        let refused = REFUSED.iter().find(|(k, _)| k == key).map(|(_, why)| *why);
        let refused = refused.or_else(|| {
            fields::field(key)
                .or_else(|| fields::option(key))
                .and_then(|f| f.json_refused)
        });
        if let Some(why) = refused {
            return Err(input(format!("{key}: not accepted by the server ({why})")));
        }
        let all: Vec<&str> = allowed.iter().flat_map(|g| g.iter().copied()).collect();
        Err(input(format!(
            "request: unknown field '{key}' (allowed: {})",
            all.join(", ")
        )))
    }

    /// The table's field `name`, converted by its kind (`None`: not given).
    fn field(&mut self, m: &mut MissionInput, name: &str) -> Result<()> {
        let f = fields::field(name).expect("a field of the table");
        if let Some(v) = self.take(name) {
            m.set(f, &fields::Value::from_json(&v), Dialect::Json)?;
        }
        Ok(())
    }

    /// The mission and deployer-law fields ([`MISSION_FIELDS`], the library's table), converted
    /// as every front end's. `brake` and `nd-static-friction` are the grid's own fields in
    /// `grid` requests: pass `with_brake` false.
    pub fn mission(&mut self, with_brake: bool) -> Result<Mission> {
        let mut m = MissionInput::default();
        for name in MISSION_FIELDS {
            if with_brake || !GRID_BRAKE.contains(name) {
                self.field(&mut m, name)?;
            }
        }
        // The flexible model's fields: the dumbbell refuses them by name when it resolves.
        for f in fields::FIELDS
            .iter()
            .filter(|f| f.cli && FLEXIBLE.contains(&f.group))
        {
            self.field(&mut m, f.name)?;
        }
        Ok(Mission(m))
    }

    /// Refuses the first given field that `command` does not accept: the library's rule, as the
    /// CLI applies it to its flags ([`fields::refuse`]).
    pub fn accepted_by(&self, command: &str) -> Result<()> {
        let given = self.map.iter().filter(|(_, v)| !v.is_null()).map(|(k, _)| k);
        fields::refuse(command, given)
    }

    /// The option fields of `groups` (in order: their type errors come in this order) as the
    /// library's input, converted by their kinds, with the server's bound on the time limit.
    pub fn options(&mut self, groups: &[&[&str]]) -> Result<OptionInput> {
        let mut pairs = Vec::new();
        for &name in groups.iter().flat_map(|g| g.iter()) {
            let v = if name.ends_with("-range") {
                self.range(name)?
            } else {
                self.take(name).map(|v| fields::Value::from_json(&v))
            };
            if let Some(v) = v {
                pairs.push((name, v));
            }
        }
        let o = OptionInput::from_fields(pairs, Dialect::Json)?;
        if let Some(t) = o.time_limit {
            if !(t.is_finite() && (1e-6..=MAX_TIME_LIMIT).contains(&t)) {
                return Err(input(format!(
                    "time-limit: must be in [1e-6, {MAX_TIME_LIMIT}] nondimensional units in serve \
                     (the bound on one request's work; the CLI takes up to 1e6), got {t}"
                )));
            }
        }
        Ok(o)
    }

    /// `deploy`'s initial position (theta, phi) in degrees [default: 0, 0].
    pub fn position(&mut self) -> Result<(f64, f64)> {
        let mut m = MissionInput::default();
        for name in DEPLOY_FIELDS {
            self.field(&mut m, name)?;
        }
        Ok((m.theta.unwrap_or(0.0), m.phi.unwrap_or(0.0)))
    }
}

/// The JSON type of a value, for messages.
fn kind(v: &Value) -> &'static str {
    match v {
        Value::Null => "null",
        Value::Bool(_) => "a boolean",
        Value::Number(_) => "a number",
        Value::String(_) => "a string",
        Value::Array(_) => "an array",
        Value::Object(_) => "an object",
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;
    use tetherdyn_analysis::fields::{Kind, Section, FIELDS};

    /// Every mission field a request takes reads as from a mission file, and as from Python's
    /// keywords: the one conversion of the library.
    #[test]
    fn request_fields_read_as_the_mission_file_and_python() {
        for f in FIELDS.iter().filter(|f| f.json) {
            let (json, py) = match f.kind {
                Kind::Quantity(_) => ("\"3.5\"", fields::Value::Text("3.5".into())),
                Kind::Number => ("0.25", fields::Value::Float(0.25)),
                Kind::Angle => ("5", fields::Value::Int(5)),
                Kind::Choice(c) => (c[0], fields::Value::Text(c[0].into())),
                _ => unreachable!("{}: no request field of this kind", f.name),
            };
            let json = match f.kind {
                Kind::Choice(c) => format!("\"{}\"", c[0]),
                _ => json.to_string(),
            };
            let mut req = Fields::parse(format!("{{\"{}\": {json}}}", f.name).as_bytes()).unwrap();
            let (from_json, position) = if f.group == fields::Group::InitialPosition {
                let mut m = MissionInput::default();
                let (theta, phi) = req.position().unwrap();
                (m.theta, m.phi) = (Some(theta), Some(phi));
                (m, true)
            } else {
                (req.mission(true).unwrap().input(), false)
            };
            req.finish(&[]).unwrap();
            let text = match f.section {
                Section::Top => format!("{} = {json}\n", f.toml_key),
                s => format!("[{}]\n{} = {json}\n", s.key(), f.toml_key),
            };
            let mut from_file = MissionInput::from_toml(&text, Path::new("m.toml")).unwrap().input;
            if position {
                // The request's position defaults to (0, 0).
                from_file.theta = from_file.theta.or(Some(0.0));
                from_file.phi = from_file.phi.or(Some(0.0));
            }
            assert_eq!(from_json, from_file, "{}", f.name);
            if f.python {
                let from_py = MissionInput::from_fields([(f.python_name(), py)], Dialect::Python).unwrap();
                assert_eq!(from_json, from_py, "{}", f.name);
            }
        }
    }
}
