//! The JSON requests of the API: a request is one flat object whose keys are the command's flag
//! names (`tension`, `nd-speed`, `ip-step`, `nd-tension-range`, ...). The mission's fields are
//! the library's field table ([`tetherdyn_analysis::fields::FIELDS`]), converted by the library
//! as every front end's; the other groups map onto the CLI's argument groups, so the library
//! validates a request exactly as it validates the flags, with the same one-line messages. A quantity is a string with a unit (`"75mN"`) or a bare SI number;
//! a range is `"MIN,MAX"` or `[MIN, MAX]`; `null` is "not given".

use crate::args::grid::GridArgs;
use crate::args::num::{IpArgs, NumArgs};
use crate::error::input;
use anyhow::Result;
use serde_json::{Map, Value};
use tetherdyn_analysis::fields::{self, Dialect};
use tetherdyn_analysis::mission::MissionInput;

/// A request's mission fields: the library's input (the server reads no mission file).
pub struct Mission(MissionInput);

impl Mission {
    /// The input, and no deprecation note (there is no file), as `MissionArgs::input` gives them.
    pub fn input(self) -> Result<(MissionInput, Option<String>)> {
        Ok((self.0, None))
    }
}

/// The mission and deployer-law fields (`map`, `deploy`): the library's table, in its order.
pub const MISSION_FIELDS: &[&str] = &fields::server_names::<{ fields::server_count(false) }>(false);
/// The integrator fields (every endpoint).
pub const NUM_FIELDS: &[&str] = &[
    "formulation",
    "method",
    "rtol",
    "atol",
    "eps",
    "time-limit",
    "keep-going",
];
/// The IP-grid fields (`map`, `grid`).
pub const IP_FIELDS: &[&str] = &["ip-step", "theta-range", "phi-range"];
/// `deploy`'s initial position: the library's table, in its order.
pub const DEPLOY_FIELDS: &[&str] = &fields::server_names::<{ fields::server_count(true) }>(true);
/// The grid's axes, law and brake (`grid`).
pub const GRID_FIELDS: &[&str] = &[
    "nd-tension-range",
    "nd-speed-range",
    "points",
    "tension-points",
    "speed-points",
    "log",
    "log-tension",
    "log-speed",
    "friction-k-nd",
    "brake",
    "nd-static-friction",
];
/// Flags of the CLI that the server refuses, with the reason (and the mission fields the table
/// marks refused, [`fields::Field::json_refused`]).
const REFUSED: &[(&str, &str)] = &[
    ("mission", "the server reads no files; give the mission's fields"),
    (
        "threads",
        "the server's thread count is set by `tetherdyn serve --threads`",
    ),
];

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

    fn number(&mut self, key: &str) -> Result<Option<f64>> {
        match self.take(key) {
            None => Ok(None),
            Some(Value::Number(n)) => Ok(n.as_f64()),
            Some(v) => Err(input(format!("{key}: expected a number, got {}", kind(&v)))),
        }
    }

    fn count(&mut self, key: &str) -> Result<Option<usize>> {
        match self.take(key) {
            None => Ok(None),
            Some(Value::Number(n)) => match n.as_u64() {
                Some(k) => Ok(Some(usize::try_from(k).unwrap_or(usize::MAX))),
                None => Err(input(format!("{key}: expected a whole number >= 0, got {n}"))),
            },
            Some(v) => Err(input(format!("{key}: expected a whole number, got {}", kind(&v)))),
        }
    }

    fn text(&mut self, key: &str) -> Result<Option<String>> {
        match self.take(key) {
            None => Ok(None),
            Some(Value::String(s)) => Ok(Some(s)),
            Some(v) => Err(input(format!("{key}: expected a string, got {}", kind(&v)))),
        }
    }

    fn flag(&mut self, key: &str) -> Result<bool> {
        match self.take(key) {
            None => Ok(false),
            Some(Value::Bool(b)) => Ok(b),
            Some(v) => Err(input(format!("{key}: expected true or false, got {}", kind(&v)))),
        }
    }

    /// An angle in degrees: a number, or a string as the CLI takes it (`5deg`, `5°`).
    fn angle(&mut self, key: &str) -> Result<Option<f64>> {
        match self.take(key) {
            None => Ok(None),
            Some(Value::Number(n)) => Ok(n.as_f64()),
            Some(Value::String(s)) => crate::units::angle_deg(&s)
                .map(Some)
                .map_err(|e| input(format!("{key}: {e}"))),
            Some(v) => Err(input(format!(
                "{key}: expected an angle in degrees (a number or a string such as \"5deg\"), got {}",
                kind(&v)
            ))),
        }
    }

    /// A range as the CLI's `MIN,MAX` text: from that text or from `[MIN, MAX]`.
    fn range(&mut self, key: &str) -> Result<Option<String>> {
        match self.take(key) {
            None => Ok(None),
            Some(Value::String(s)) => Ok(Some(s)),
            Some(Value::Array(a)) if a.len() == 2 && a.iter().all(Value::is_number) => {
                let f = |v: &Value| format!("{}", v.as_f64().unwrap_or(f64::NAN));
                Ok(Some(format!("{},{}", f(&a[0]), f(&a[1]))))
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
        let refused = refused.or_else(|| fields::field(key).and_then(|f| f.json_refused));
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
            if with_brake || !GRID_FIELDS.contains(name) {
                self.field(&mut m, name)?;
            }
        }
        Ok(Mission(m))
    }

    /// The integrator fields as the CLI's flags, with the server's bound on the time limit.
    pub fn num(&mut self) -> Result<NumArgs> {
        let n = NumArgs {
            formulation: self.text("formulation")?,
            method: self.text("method")?,
            rtol: self.number("rtol")?,
            atol: self.number("atol")?,
            eps: self.number("eps")?,
            time_limit: self.number("time-limit")?,
            threads: None,
            keep_going: self.flag("keep-going")?,
        };
        if let Some(t) = n.time_limit {
            if !(t.is_finite() && (1e-6..=MAX_TIME_LIMIT).contains(&t)) {
                return Err(input(format!(
                    "time-limit: must be in [1e-6, {MAX_TIME_LIMIT}] nondimensional units in serve \
                     (the bound on one request's work; the CLI takes up to 1e6), got {t}"
                )));
            }
        }
        Ok(n)
    }

    /// The IP-grid fields as the CLI's flags.
    pub fn ips(&mut self) -> Result<IpArgs> {
        Ok(IpArgs {
            ip_step: self.angle("ip-step")?,
            theta_range: self.range("theta-range")?,
            phi_range: self.range("phi-range")?,
        })
    }

    /// `deploy`'s initial position (theta, phi) in degrees [default: 0, 0].
    pub fn position(&mut self) -> Result<(f64, f64)> {
        let mut m = MissionInput::default();
        for name in DEPLOY_FIELDS {
            self.field(&mut m, name)?;
        }
        Ok((m.theta.unwrap_or(0.0), m.phi.unwrap_or(0.0)))
    }

    /// The grid fields as the CLI's flags.
    pub fn grid(&mut self) -> Result<GridArgs> {
        Ok(GridArgs {
            nd_tension_range: self.range("nd-tension-range")?,
            nd_speed_range: self.range("nd-speed-range")?,
            points: self.count("points")?,
            tension_points: self.count("tension-points")?,
            speed_points: self.count("speed-points")?,
            log: self.flag("log")?,
            log_tension: self.flag("log-tension")?,
            log_speed: self.flag("log-speed")?,
            friction_k_nd: self.number("friction-k-nd")?,
            brake: self.text("brake")?,
            nd_static_friction: self.number("nd-static-friction")?,
        })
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
                (req.mission(true).unwrap().input().unwrap().0, false)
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
