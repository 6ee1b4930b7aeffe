//! Short-tether missions from user input: quantities with units (or bare SI numbers), the
//! deployer law and the brake, from keyword fields or a TOML mission file, resolved to the
//! nondimensional mission that the models integrate (eq. 2.10 of docs/model.md). The CLI's flags,
//! the server's JSON fields, the Python package's keyword arguments and the mission files are the
//! fields of one table ([`crate::fields::FIELDS`], which generates [`MissionInput`]) and are
//! converted by one function ([`MissionInput::from_fields`]), so every front end validates the
//! same way and reports the same one-line errors.
//!
//!
//! Mission file format (every field optional; quantities are strings with units or bare SI numbers;
//! keys are kebab-case, the flag names: `--nd-tension` is `nd-tension`, `--t-min` is `[deployer]
//! t-min`; the first format's snake_case keys such as `nd_tension` are still read, with one
//! deprecation note on stderr; an unknown key is an input error naming it):
//!
//! ```toml
//! tension  = "75mN"      # deployer friction T0 (N)
//! mass     = "17.5kg"    # effective mass mbar = ma mb / (ma + mb) (kg)
//! speed    = "4m/s"      # initial separation velocity L'0 (m/s)
//! altitude = "1200km"    # circular orbit altitude h (m)
//! length   = "2.85km"    # total tether length Lf (m)
//! constants = "earth"    # or "mantri2007" (what the dissertation computed with: GM 3.98654e14, Re 6378 km)
//! # or, instead of the five above: nd-tension = 2.0  and  nd-speed = 1.5
//! [deployer]
//! law = "quadratic"      # "constant" (default) | "quadratic" | "barberpole" | "feedback" | "reference" | "prescribed"
//! k = 0.02               # quadratic: T = T0 + k L'^2, k in N s^2/m^2
//! # feedback (Rupp type): T = mbar Omega^2 [a (L - Lc) + b L'/Omega + c L], clamped to [t-min, t-max]
//! # a = 1.0, b = 3.0, c = 3.0 (defaults), lc = "20km" (default Lf), t-min = "5mN" (default 0),
//! # t-max = "4N" (required), reach-tol = 0.01 (|L - Lc| <= 1 % of Lc), reach-speed = "0.02m/s"
//! # (default 1e-3 Omega Lf), settle-orbits = 1.0 (run on after length_reached to measure libration)
//! # reference (SEDS-2 kind, docs/laws.md): feedback-style a, b (defaults 100, 20), lc, t-min, t-max and
//! # the end conditions, plus reference-duration = "108min" (required), reference-shape = 4 (default)
//! # and reference-speed = "2.5m/s" (default: speed)
//! # barberpole: T = (T0 + k L'^2) e^(2 pi mu n) with tension = T0 (the spool's pull-off), k (default 0),
//! # turns = 0.8 (n, required), wrap-friction = 0.2 (mu, default 0.2)
//! # prescribed (deploy only; T is computed): exactly one of
//! # rate = "2m/s" | exp-c = 0.3 (L' = c Omega L) | length-table = "profile.csv" (columns t_s,length_m
//! # or t_nd,length_frac; a relative path is taken from the mission file's folder);
//! # start-length = "20m" (rate and exp-c; default eps Lf)
//! brake = "stick-slip"    # "locking" (default: the deployment ends at L' = 0) | "stick-slip"
//! static-friction = "75mN" # stick-slip: static friction Ts >= T0 (default T0); or nd-static-friction
//! ```
//!
//! Instead of `mass`, `mass-a` and `mass-b` (the end masses; mbar = ma mb / (ma + mb)); `theta`
//! and `phi` (degrees) are `deploy`'s initial position. The flexible model (`--model flexible`,
//! [`crate::flexible::resolve_mission`]) needs `mass-a` and `mass-b` and reads the top-level keys
//! `start`, `stretch`, `duration`, `max-duration` and the tables `[tether]` (`linear-density`,
//! `stiffness`, `material`, `diameter`, `damping-ratio`, `segments`) and `[orbit]` (`perigee`,
//! `apogee`, `eccentricity`, `inclination`, `j2`, `drag`, `area-a`, `area-b`, `cd-a`, `cd-b`,
//! `tether-cd`), documented in docs/flexible.md, "Command line and mission file"; the dumbbell
//! refuses them ([`FlexFields`]).
//!
//! Every law parameter has a flag of the same name (`--feedback-a`, `--feedback-lc 20km`,
//! `--t-max 4N`, `--rate 2m/s`, `--exp-c 0.3`, `--length-table FILE.csv`, ...); with a
//! nondimensional mission (nd-tension/nd-speed) the law's forces, lengths and speeds are bare
//! nondimensional numbers (T~, L~, L~'). The prescribed law is accepted only by `deploy`
//! ([`MissionInput::resolve`]): its length does not depend on the initial position, so the

use crate::error::{bail_input, input, InputError};
use crate::fields::{toml_field, Dialect, Section, Value, FIELDS};
use crate::short::control::FeedbackSettings;
use crate::units::{parse, Dim};
use std::path::{Path, PathBuf};
use tetherdyn_models::body::Body;
use tetherdyn_models::short::prescribed::LengthProfile;
use tetherdyn_models::short::{Brake, DimMission, NdMission, TensionLaw};

type Result<T> = std::result::Result<T, InputError>;

/// The built-in default mission: a row of Table 2.1 (h = 1200 km, Lf = 2.85 km, T0 = 75 mN,
/// mbar = 17.5 kg, L'0 = 4 m/s): the defaults of the five dimensional fields of the table
/// ([`FIELDS`] after `name`), as (name, value).
pub const DEFAULT_MISSION: [(&str, &str); 5] = {
    let mut out = [("", ""); 5];
    let mut i = 0;
    while i < 5 {
        let f = &FIELDS[i + 1];
        out[i] = (
            f.name,
            match f.default {
                Some(d) => d,
                None => panic!("the dimensional mission's fields have defaults"),
            },
        );
        i += 1;
    }
    out
};

pub use crate::fields::{FlexFields, MissionInput};

/// The snake_case keys of the mission file's first format, still read (with a deprecation note):
/// top level and `[deployer]`. Every other key is kebab-case, like the flags.
const OLD_TOP_KEYS: [&str; 2] = ["nd_tension", "nd_speed"];
const OLD_DEPLOYER_KEYS: [&str; 10] = [
    "t_min",
    "t_max",
    "reach_tol",
    "reach_speed",
    "settle_orbits",
    "exp_c",
    "length_table",
    "start_length",
    "static_friction",
    "nd_static_friction",
];

/// Renames the deprecated snake_case keys `old` of `table` to kebab-case, recording each as
/// `(old, new)`; a key given in both spellings is an error.
pub fn kebab_keys(
    table: &mut toml::Table,
    old: &[&str],
    prefix: &str,
    renamed: &mut Vec<(String, String)>,
) -> Result<()> {
    for &k in old {
        if let Some(v) = table.remove(k) {
            let new = k.replace('_', "-");
            if table.contains_key(&new) {
                bail_input!("{prefix}key '{k}' and '{new}' both given (write only '{new}')");
            }
            table.insert(new.clone(), v);
            renamed.push((k.to_string(), new));
        }
    }
    Ok(())
}

/// The one deprecation note for a file whose keys `renamed` were in the old snake_case style.
pub fn deprecation_note(what: &str, path: &std::path::Path, renamed: &[(String, String)]) -> Option<String> {
    let ((old, new), rest) = renamed.split_first()?;
    let mut note = format!(
        "note: {what}: {}: key '{old}' is deprecated, write '{new}'",
        path.display()
    );
    if !rest.is_empty() {
        let more: Vec<String> = rest.iter().map(|(o, n)| format!("'{o}' -> '{n}'")).collect();
        note.push_str(&format!(" (also {})", more.join(", ")));
    }
    Some(note)
}

/// Reads a mission file: kebab-case keys (the deprecated snake_case ones renamed, see
/// [`kebab_keys`]), unknown keys refused. Returns the fields and the deprecation note, if any.
fn read_mission_file(p: &Path) -> Result<(MissionInput, Option<String>)> {
    let text = std::fs::read_to_string(p)
        .map_err(|e| input(format!("mission: cannot read {}: {e}", p.display())))?;
    parse_mission_file(&text, p)
}

/// [`read_mission_file`] on the file's text; `p` names it in errors. Each key is a field of the
/// table ([`crate::fields::FIELDS`]) in its section, converted as every front end converts it;
/// the errors are serde's wording, as when the file was read into structs: the sections first,
/// each alone (an error in one is named by its table), then the top level, each in key order.
fn parse_mission_file(text: &str, p: &Path) -> Result<(MissionInput, Option<String>)> {
    let fail = |msg: String| input(format!("mission: {}: {}", p.display(), one_line(&msg)));
    let mut table: toml::Table = toml::from_str(text).map_err(|e| fail(e.message().to_string()))?;
    let prefix = format!("mission: {}: ", p.display());
    let mut renamed = Vec::new();
    kebab_keys(&mut table, &OLD_TOP_KEYS, &prefix, &mut renamed)?;
    if let Some(toml::Value::Table(d)) = table.get_mut("deployer") {
        kebab_keys(
            d,
            &OLD_DEPLOYER_KEYS,
            &format!("{prefix}[deployer] "),
            &mut renamed,
        )?;
    }
    let mut m = MissionInput::default();
    for section in Section::TABLES {
        if let Some(toml::Value::Table(t)) = table.get(section.key()) {
            read_section(&mut m, section, t).map_err(|e| fail(format!("[{}] {e}", section.key())))?;
        }
    }
    for (key, v) in &table {
        if let Some(section) = Section::TABLES.into_iter().find(|s| s.key() == key) {
            if !v.is_table() {
                use serde::de::Error as _;
                let e = match v {
                    // serde reads a struct from a list by position.
                    toml::Value::Array(a) => serde::de::value::Error::invalid_length(
                        a.len(),
                        &format!(
                            "{} with {} elements",
                            section.serde_name(),
                            FIELDS.iter().filter(|f| f.section == section).count()
                        )
                        .as_str(),
                    ),
                    _ => serde::de::value::Error::invalid_type(
                        Value::from_toml(v).unexpected(),
                        &section.serde_name(),
                    ),
                };
                return Err(fail(e.to_string()));
            }
            continue;
        }
        read_key(&mut m, Section::Top, key, v).map_err(|e| fail(e.to_string()))?;
    }
    Ok((m, deprecation_note("mission", p, &renamed)))
}

/// Reads the keys of one section of a mission file into `m`.
fn read_section(m: &mut MissionInput, section: Section, t: &toml::Table) -> Result<()> {
    for (key, v) in t {
        read_key(m, section, key, v)?;
    }
    Ok(())
}

/// Reads one key of `section`: a field of the table, or serde's unknown-field error listing the
/// section's keys (the top level's with its tables).
fn read_key(m: &mut MissionInput, section: Section, key: &str, v: &toml::Value) -> Result<()> {
    match toml_field(section, key) {
        Some(f) => m.set(f, &Value::from_toml(v), Dialect::Toml),
        None => {
            let mut keys: Vec<&str> = FIELDS
                .iter()
                .filter(|f| f.section == section)
                .map(|f| f.toml_key)
                .collect();
            if section == Section::Top {
                keys.extend(Section::TABLES.map(Section::key));
            }
            Err(input(crate::fields::unknown_key(key, &keys)))
        }
    }
}

/// The text on one line (runs of whitespace, newlines included, become one space).
pub fn one_line(s: &str) -> String {
    s.split_whitespace().collect::<Vec<_>>().join(" ")
}

/// A mission ready to simulate: the nondimensional point, its law, and the dimensional mission
/// when one was given.
#[derive(Debug, Clone)]
pub struct Resolved {
    /// The dimensional mission (SI units); `None` when the mission was given nondimensionally.
    pub dim: Option<DimMission>,
    /// The nondimensional point (T~0, L~'0) of eq. 2.10; for the feedback law T~0 is its minimum
    /// tension T~min.
    pub nd: NdMission,
    /// The deployer's tension law, nondimensional.
    pub law: TensionLaw,
    /// Short human description for titles and tables.
    pub label: String,
    /// The prescribed length law (law prescribed; then `law` is unused). Only
    /// [`MissionInput::resolve`] returns one ([`MissionInput::resolve_sweepable`] refuses it; in the
    /// CLI, `MissionArgs::resolve_input_for_deploy`).
    pub prescribed: Option<LengthProfile>,
    /// End conditions of feedback runs (defaults unless given).
    pub feedback: FeedbackSettings,
    /// The brake at L' = 0 (nondimensional; set it into the sweep options).
    pub brake: Brake,
    /// A stick-slip brake's static friction as given in N (dimensional missions), for the commands
    /// that vary the mission (study, design), which keep it fixed in N.
    pub static_friction_n: Option<f64>,
}

/// The brake's inputs, flags over file.
struct BrakeInput {
    name: String,
    force: Option<String>,
    nd: Option<f64>,
}

impl BrakeInput {
    /// The brake for a law with T~0 `nd_tension` (and, for a dimensional mission, T0 in N and
    /// the force scale mbar Lf Omega^2).
    fn resolve(
        &self,
        law: &TensionLaw,
        nd_tension: f64,
        dim: Option<(f64, f64)>,
    ) -> Result<(Brake, Option<f64>)> {
        match self.name.as_str() {
            "locking" => {
                if self.force.is_some() {
                    bail_input!("static-friction: only used by brake stick-slip (the brake is locking)");
                }
                if self.nd.is_some() {
                    bail_input!("nd-static-friction: only used by brake stick-slip (the brake is locking)");
                }
                Ok((Brake::Locking, None))
            }
            "stick-slip" => {
                if !law.is_friction() {
                    bail_input!(
                        "brake: stick-slip applies to the friction laws (constant, quadratic), not law {}",
                        law.name()
                    );
                }
                if self.force.is_some() && self.nd.is_some() {
                    bail_input!("static-friction: give static-friction or nd-static-friction, not both");
                }
                if let Some(t) = &self.force {
                    let Some((t0_n, scale)) = dim else {
                        bail_input!(
                            "static-friction: a nondimensional mission takes nd-static-friction (a number >= T~0)"
                        );
                    };
                    let v = q("static-friction", t, Dim::Force)?;
                    if !(v.is_finite() && v >= t0_n) {
                        bail_input!(
                            "static-friction: must be >= tension T0 ({} mN; static friction is at least the sliding friction), got {} mN",
                            fmt_num(t0_n * 1e3),
                            fmt_num(v * 1e3)
                        );
                    }
                    return Ok((
                        Brake::StickSlip {
                            nd_static_friction: Some(v / scale),
                        },
                        Some(v),
                    ));
                }
                if let Some(v) = self.nd {
                    if !(v.is_finite() && v >= nd_tension && v <= 1e6) {
                        bail_input!(
                            "nd-static-friction: must be in [T~0 = {}, 1e6] (static friction is at least the sliding friction), got {v}",
                            fmt_num(nd_tension)
                        );
                    }
                }
                Ok((
                    Brake::StickSlip {
                        nd_static_friction: self.nd,
                    },
                    None,
                ))
            }
            other => bail_input!(
                "brake: unknown brake '{other}' (allowed: {})",
                crate::fields::choices::BRAKE.join(", ")
            ),
        }
    }
}

/// Parses a quantity for `field`, with the field named in the error; -0 becomes 0.
pub(crate) fn q(field: &str, text: &str, dim: Dim) -> Result<f64> {
    parse(text, dim)
        .map(|v| v + 0.0)
        .map_err(|e| input(format!("{field}: {e}")))
}

/// Reads the constants set by name.
pub fn constants_body(name: &str) -> Result<Body> {
    match name {
        "earth" | "modern" => Ok(Body::earth()),
        "mantri2007" => Ok(Body::earth_mantri2007()),
        other => bail_input!(
            "constants: unknown set '{other}' (allowed: {})",
            crate::fields::choices::CONSTANTS.join(", ")
        ),
    }
}

/// The deployer law's parameters, flags over file.
struct LawInput {
    name: String,
    k: Option<String>,
    a: Option<f64>,
    b: Option<f64>,
    c: Option<f64>,
    lc: Option<String>,
    t_min: Option<String>,
    t_max: Option<String>,
    reach_tol: Option<f64>,
    reach_speed: Option<String>,
    settle_orbits: Option<f64>,
    rate: Option<String>,
    exp_c: Option<f64>,
    length_table: Option<PathBuf>,
    start_length: Option<String>,
    reference_duration: Option<String>,
    reference_shape: Option<f64>,
    reference_speed: Option<String>,
    turns: Option<f64>,
    wrap_friction: Option<f64>,
}

/// Converts the law's quantities to nondimensional numbers: from SI with the mission's scales, or
/// as bare nondimensional numbers for a nondimensional mission.
enum Scale {
    Dim { mass: f64, length: f64, omega: f64 },
    Nd,
}

impl Scale {
    /// Parses a law quantity: `(as given, nondimensional)`, where "as given" is SI for a
    /// dimensional mission (so that range errors can quote it with its unit) and the bare number
    /// for a nondimensional one.
    fn get(
        &self,
        field: &'static str,
        text: &str,
        dim: Dim,
        si_per_nd: impl Fn(f64, f64, f64) -> f64,
    ) -> Result<(f64, f64)> {
        match *self {
            Scale::Dim { mass, length, omega } => {
                let v = q(field, text, dim)?;
                Ok((v, v / si_per_nd(mass, length, omega)))
            }
            Scale::Nd => text
                .trim()
                .parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .map(|v| (v, v))
                .ok_or_else(|| {
                    input(format!(
                        "{field}: a nondimensional mission takes a bare nondimensional number, got '{text}'"
                    ))
                }),
        }
    }
    /// Force -> T~ = T / (mbar Lf Omega^2).
    fn force(&self, field: &'static str, text: &str) -> Result<(f64, f64)> {
        self.get(field, text, Dim::Force, |m, l, w| m * l * w * w)
    }
    /// Length -> L~ = L / Lf.
    fn length(&self, field: &'static str, text: &str) -> Result<(f64, f64)> {
        self.get(field, text, Dim::Length, |_, l, _| l)
    }
    /// Speed -> L~' = L' / (Omega Lf).
    fn speed(&self, field: &'static str, text: &str) -> Result<(f64, f64)> {
        self.get(field, text, Dim::Speed, |_, l, w| w * l)
    }
    /// Time -> t~ = Omega t.
    fn time(&self, field: &'static str, text: &str) -> Result<(f64, f64)> {
        self.get(field, text, Dim::Duration, |_, _, w| 1.0 / w)
    }
    /// A value "as given" for an error message: with its SI unit for a dimensional mission,
    /// marked nondimensional otherwise.
    fn show(&self, v: f64, si_unit: &str) -> String {
        match self {
            Scale::Dim { .. } => format!("{v} {si_unit}"),
            Scale::Nd => format!("{v} (nondimensional)"),
        }
    }
    /// Lf as given: in m, or 1 for a nondimensional mission.
    fn full_length(&self) -> f64 {
        match *self {
            Scale::Dim { length, .. } => length,
            Scale::Nd => 1.0,
        }
    }
}

/// Reads a length table: columns t_s,length_m (dimensional mission) or t_nd,length_frac.
fn read_table(path: &std::path::Path, scale: &Scale) -> Result<LengthProfile> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| input(format!("length-table: cannot read {}: {e}", path.display())))?;
    let mut rd = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .from_reader(text.as_bytes());
    let headers: Vec<String> = rd
        .headers()
        .map_err(|e| input(format!("length-table: {}: {e}", path.display())))?
        .iter()
        .map(str::to_string)
        .collect();
    let (tf, lf, tunit, unit) = match (
        scale,
        headers.iter().map(String::as_str).collect::<Vec<_>>().as_slice(),
    ) {
        (Scale::Dim { length, omega, .. }, ["t_s", "length_m"]) => (*omega, 1.0 / length, "s", "m"),
        (_, ["t_nd", "length_frac"]) => (1.0, 1.0, "(nondimensional)", "(fraction of Lf)"),
        (Scale::Nd, ["t_s", "length_m"]) => bail_input!(
            "length-table: a nondimensional mission needs the columns t_nd,length_frac, got t_s,length_m"
        ),
        _ => bail_input!(
            "length-table: {}: the header must be t_s,length_m or t_nd,length_frac, got '{}'",
            path.display(),
            headers.join(",")
        ),
    };
    let (mut t, mut l) = (Vec::new(), Vec::new());
    for (i, rec) in rd.records().enumerate() {
        let rec = rec.map_err(|e| input(format!("length-table: {}: {e}", path.display())))?;
        let num = |j: usize| -> Result<f64> {
            rec.get(j)
                .and_then(|x| x.parse::<f64>().ok())
                .filter(|x| x.is_finite())
                .ok_or_else(|| {
                    input(format!(
                        "length-table: row {}: expected two finite numbers",
                        i + 1
                    ))
                })
        };
        let (ti, li) = (num(0)?, num(1)?);
        // Checked as written in the file (with its unit); the model checks the scaled table again.
        if li <= 0.0 {
            bail_input!(
                "length-table: row {}: length must be > 0 {unit}, got {li} {unit}",
                i + 1
            );
        }
        if let Some(&prev) = t.last() {
            if ti * tf <= prev {
                bail_input!(
                    "length-table: row {}: times must increase strictly, got {ti} {tunit} after {} {tunit}",
                    i + 1,
                    prev / tf
                );
            }
        }
        t.push(ti * tf);
        l.push(li * lf);
    }
    let p = LengthProfile::Table { t, l };
    p.validate().map_err(|e| input(e.to_string()))?;
    Ok(p)
}

/// A mission file read: its fields and the one deprecation note for old-style keys, if any
/// (print it once the mission is accepted, never before an error line).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct MissionFileInput {
    /// The file's fields (a relative length-table path already taken from the file's folder).
    pub input: MissionInput,
    /// The deprecation note for snake_case keys.
    pub note: Option<String>,
}

impl MissionInput {
    /// Reads a TOML mission file (format in the module documentation).
    pub fn from_file(path: &Path) -> Result<MissionFileInput> {
        let (input, note) = read_mission_file(path)?;
        Ok(Self::from_parsed(input, note, path))
    }

    /// A mission file's text as if read from `path` (errors name it; a relative length table
    /// is taken from its folder): the example missions the validation cases compile in.
    pub fn from_toml(text: &str, path: &Path) -> Result<MissionFileInput> {
        let (input, note) = parse_mission_file(text, path)?;
        Ok(Self::from_parsed(input, note, path))
    }

    /// A relative length table taken from the file's folder.
    fn from_parsed(mut input: MissionInput, note: Option<String>, path: &Path) -> MissionFileInput {
        let base_dir = path.parent().map(Path::to_path_buf).unwrap_or_default();
        if let Some(t) = &mut input.length_table {
            if t.is_relative() {
                *t = base_dir.join(&*t);
            }
        }
        MissionFileInput { input, note }
    }

    /// Refuses the law parameters that belong to another law (they would be silently ignored):
    /// each names the laws that use it in the table ([`crate::fields::Field::laws`]); the first
    /// given of the first such group of laws, in table order, is named.
    fn check_applicable(&self, law: &str) -> Result<()> {
        let given = self.given();
        let mut groups: Vec<&[&str]> = Vec::new();
        for f in FIELDS {
            if !f.laws.is_empty() && !groups.contains(&f.laws) {
                groups.push(f.laws);
            }
        }
        for owners in groups.into_iter().filter(|o| !o.contains(&law)) {
            if let Some((f, _)) = FIELDS.iter().zip(&given).find(|(f, g)| **g && f.laws == owners) {
                bail_input!(
                    "{}: only used by law {} (the law is {law})",
                    f.name,
                    owners.join(" or ")
                );
            }
        }
        Ok(())
    }

    /// The effective mass as given: `mass`, or mbar = ma mb / (ma + mb) from `mass-a` and
    /// `mass-b` (in kg, as text); both kinds, or only one end mass, are errors.
    pub fn effective_mass(&self) -> Result<Option<String>> {
        match (&self.mass, &self.mass_a, &self.mass_b) {
            (m, None, None) => Ok(m.clone()),
            (Some(_), _, _) => bail_input!(
                "mass: give mass (the effective mass mbar) or mass-a and mass-b (the end masses), not both"
            ),
            (None, Some(_), None) => {
                bail_input!("mass-b: missing (mass-a needs mass-b, the end body's mass, e.g. 25kg)")
            }
            (None, None, Some(_)) => {
                bail_input!("mass-a: missing (mass-b needs mass-a, the deployer side's mass, e.g. 900kg)")
            }
            (None, Some(a), Some(b)) => {
                let (ma, mb) = (q("mass-a", a, Dim::Mass)?, q("mass-b", b, Dim::Mass)?);
                for (f, v) in [("mass-a", ma), ("mass-b", mb)] {
                    if !(v.is_finite() && v > 0.0 && v <= 1e12) {
                        bail_input!("{f}: must be in (0, 1e12] kg, got {v} kg");
                    }
                }
                Ok(Some(format!("{}kg", ma * mb / (ma + mb))))
            }
        }
    }

    /// Resolves the input into a mission ready to simulate; missing everything gives the default
    /// mission. Accepts every law, the prescribed one included (`Resolved::prescribed`).
    pub fn resolve(&self) -> Result<Resolved> {
        if let Some(f) = self.flex.first_given() {
            bail_input!("{f}: only used by the flexible model (--model flexible), not the dumbbell");
        }
        let mass = self.effective_mass()?;
        let constants = self.constants.clone().unwrap_or_else(|| "earth".into());
        let body = constants_body(&constants)?;
        let li = self.law_input();
        let bi = self.brake_input();
        if prescribed_name(&li.name) && bi.name != "locking" {
            bail_input!(
                "brake: stick-slip applies to the friction laws (constant, quadratic), not law prescribed"
            );
        }
        let law_name = li.name.clone();
        if !crate::fields::choices::LAW.contains(&law_name.as_str()) {
            bail_input!(
                "law: unknown tension law '{law_name}' (allowed: {})",
                crate::fields::choices::LAW.join(", ")
            );
        }
        self.check_applicable(&law_name)?;
        self.check_unused_by_law(&law_name)?;
        let any_dim = [&self.tension, &mass, &self.speed, &self.altitude, &self.length]
            .iter()
            .any(|x| x.is_some());
        let any_nd = self.nd_tension.is_some() || self.nd_speed.is_some();
        if any_dim && any_nd {
            bail_input!(
                "mission: give either the dimensional mission (tension, mass, speed, altitude, length) \
                 or nd-tension and nd-speed, not both"
            );
        }
        if any_nd {
            return self.resolve_nd(&li, &bi);
        }
        self.resolve_dim(&li, &bi, mass, body)
    }

    /// The law's fields as given.
    fn law_input(&self) -> LawInput {
        LawInput {
            name: self.law.clone().unwrap_or_else(|| "constant".into()),
            k: self.friction_k.clone(),
            a: self.feedback_a,
            b: self.feedback_b,
            c: self.feedback_c,
            lc: self.feedback_lc.clone(),
            t_min: self.t_min.clone(),
            t_max: self.t_max.clone(),
            reach_tol: self.reach_tol,
            reach_speed: self.reach_speed.clone(),
            settle_orbits: self.settle_orbits,
            rate: self.rate.clone(),
            exp_c: self.exp_c,
            length_table: self.length_table.clone(),
            start_length: self.start_length.clone(),
            reference_duration: self.reference_duration.clone(),
            reference_shape: self.reference_shape,
            reference_speed: self.reference_speed.clone(),
            turns: self.turns,
            wrap_friction: self.wrap_friction,
        }
    }

    /// The brake's fields as given.
    fn brake_input(&self) -> BrakeInput {
        BrakeInput {
            name: self.brake.clone().unwrap_or_else(|| "locking".into()),
            force: self.static_friction.clone(),
            nd: self.nd_static_friction,
        }
    }

    /// Mission fields the law does not use are refused rather than ignored.
    fn check_unused_by_law(&self, law_name: &str) -> Result<()> {
        let feedback = law_name == "feedback" || law_name == "reference";
        let prescribed = law_name == "prescribed";
        if (feedback || prescribed) && (self.tension.is_some() || self.nd_tension.is_some()) {
            bail_input!(
                "tension: not used by law {law_name} (the {} sets the tension; see --t-min/--t-max)",
                if feedback {
                    "controller"
                } else {
                    "prescribed length"
                }
            );
        }
        if prescribed {
            if self.speed.is_some() {
                bail_input!("speed: not used by law prescribed (the length law sets it: --rate, --exp-c or --length-table)");
            }
            if self.nd_speed.is_some() {
                bail_input!("nd-speed: law prescribed takes a dimensional mission (mass, altitude, length)");
            }
        }
        Ok(())
    }

    /// [`MissionInput::resolve`] for a mission given nondimensionally (nd-tension, nd-speed).
    fn resolve_nd(&self, li: &LawInput, bi: &BrakeInput) -> Result<Resolved> {
        let law_name = li.name.as_str();
        let feedback = law_name == "feedback" || law_name == "reference";
        let nd = NdMission {
            nd_tension: if feedback {
                0.0
            } else {
                self.nd_tension
                    .ok_or_else(|| input("nd-tension: missing (a number >= 0)"))?
            },
            nd_speed: self
                .nd_speed
                .ok_or_else(|| input("nd-speed: missing (a number > 0)"))?,
        };
        nd.validate().map_err(|e| input(e.to_string()))?;
        let (law, settings) = nd_law(li, &nd)?;
        let nd = NdMission {
            nd_tension: base_of(&law, nd.nd_tension),
            ..nd
        };
        let (brake, static_friction_n) = bi.resolve(&law, nd.nd_tension, None)?;
        let label = format!(
            "T~0={}, L~'0={}{}{}",
            crate::numfmt::num_sig(nd.nd_tension, 4, 3),
            crate::numfmt::num_sig(nd.nd_speed, 4, 3),
            law_label(&law, None),
            brake_label(&brake, None)
        );
        Ok(Resolved {
            dim: None,
            nd,
            law,
            label,
            prescribed: None,
            feedback: settings,
            brake,
            static_friction_n,
        })
    }

    /// [`MissionInput::resolve`] for a dimensional mission (`mass` the effective mass as given).
    fn resolve_dim(
        &self,
        li: &LawInput,
        bi: &BrakeInput,
        mass: Option<String>,
        body: Body,
    ) -> Result<Resolved> {
        let law_name = li.name.as_str();
        let feedback = law_name == "feedback" || law_name == "reference";
        let prescribed = law_name == "prescribed";
        let get = |v: Option<String>, i: usize| v.unwrap_or_else(|| DEFAULT_MISSION[i].1.to_string());
        // A field not given (by flag or file) is the default mission's: `deploy --tension 50mN`
        // changes one field of the default mission, and the text output names all five.
        let mut dim = DimMission {
            tension_n: if feedback || prescribed {
                0.0
            } else {
                q("tension", &get(self.tension.clone(), 0), Dim::Force)?
            },
            mass_kg: q("mass", &get(mass, 1), Dim::Mass)?,
            speed_m_s: if prescribed {
                1.0
            } else {
                q("speed", &get(self.speed.clone(), 2), Dim::Speed)?
            },
            altitude_m: q("altitude", &get(self.altitude.clone(), 3), Dim::Length)?,
            length_m: q("length", &get(self.length.clone(), 4), Dim::Length)?,
            body,
        };
        dim.validate().map_err(|e| input(e.to_string()))?;
        let (law, settings, profile) = dim_law(li, &mut dim)?;
        // Derived: k~ = k Lf / mbar (and the law's other nondimensional values) in range.
        if matches!(law, TensionLaw::Quadratic { .. }) {
            law.validate().map_err(|e| input(e.to_string()))?;
        }
        if let Some((_, nd_min, _)) = law.controlled() {
            // The fixed part of a feedback deployer is its minimum tension.
            dim.tension_n = nd_min * dim.mass_kg * dim.length_m * dim.orbital_rate().powi(2);
        }
        let nd = dim.nondimensional();
        let (brake, static_friction_n) = if profile.is_some() {
            (Brake::Locking, None)
        } else {
            let scale = dim.mass_kg * dim.length_m * dim.orbital_rate().powi(2);
            bi.resolve(&law, nd.nd_tension, Some((dim.tension_n, scale)))?
        };
        let mut label = dim_label(&dim, profile.as_ref(), feedback);
        match &profile {
            Some(p) => label.push_str(&profile_label(p, &dim)),
            None => label.push_str(&law_label(&law, Some(&dim))),
        }
        label.push_str(&brake_label(&brake, Some(&dim)));
        if let Some(n) = &self.name {
            label = format!("{n}: {label}");
        }
        Ok(Resolved {
            dim: Some(dim),
            nd,
            law,
            label,
            prescribed: profile,
            feedback: settings,
            brake,
            static_friction_n,
        })
    }

    /// [`MissionInput::resolve`] for the commands that sweep initial positions (map, study, grid,
    /// design): refuses the prescribed law, whose length does not depend on the initial position.
    pub fn resolve_sweepable(&self) -> Result<Resolved> {
        // The law is checked first: a prescribed law's own missing parameters are beside the point.
        if !self.law.as_deref().is_some_and(prescribed_name) {
            let r = self.resolve()?;
            if r.prescribed.is_none() {
                return Ok(r);
            }
        }
        bail_input!(
            "law: prescribed is accepted only by `tetherdyn deploy` (the prescribed length does not \
             depend on the initial position, so there is nothing to map, sweep or design)"
        )
    }
}

/// The note printed for an exponential law without an in-plane equilibrium (c > 3/4), `None`
/// otherwise: the reported libration is then a tumble, not an oscillation about a settled angle.
pub fn exponential_note(p: &LengthProfile) -> Option<String> {
    match p {
        LengthProfile::Exponential { c, .. } if !p.has_equilibrium() => Some(format!(
            "note: exp-c = {c} > 3/4: no in-plane equilibrium exists (sin 2 theta = -4c/3 = {:.3} has no \
             solution), so the tether tumbles; the reported max |theta| is not a libration amplitude",
            -4.0 * c / 3.0
        )),
        _ => None,
    }
}

/// T~0 reported for a law: its own base tension, or T~min for the feedback law.
fn base_of(law: &TensionLaw, nd_tension: f64) -> f64 {
    match *law {
        TensionLaw::Feedback { nd_min, .. } | TensionLaw::Reference { nd_min, .. } => nd_min,
        _ => nd_tension,
    }
}

/// The law of a nondimensional mission `nd`, with its feedback settings.
fn nd_law(li: &LawInput, nd: &NdMission) -> Result<(TensionLaw, FeedbackSettings)> {
    let settings = FeedbackSettings::default();
    Ok(match li.name.as_str() {
        "constant" => (
            TensionLaw::Constant {
                nd_tension: nd.nd_tension,
            },
            settings,
        ),
        "quadratic" => {
            let k: f64 =
                li.k.clone()
                    .ok_or_else(|| input("friction-k: missing for law quadratic (nondimensional k~ >= 0)"))?
                    .parse()
                    .map_err(|_| input("friction-k: a nondimensional mission takes a bare number k~ >= 0"))?;
            if !(k.is_finite() && (0.0..=1e6).contains(&k)) {
                bail_input!("friction-k: must be in [0, 1e6] (nondimensional k~), got {k}");
            }
            (
                TensionLaw::Quadratic {
                    nd_tension: nd.nd_tension,
                    nd_k: k,
                },
                settings,
            )
        }
        "barberpole" => {
            let k = match &li.k {
                Some(t) => {
                    Scale::Nd
                        .get("friction-k", t, Dim::QuadraticDrag, |_, _, _| 1.0)?
                        .1
                }
                None => 0.0,
            };
            (barberpole_law(li, nd.nd_tension, k)?, settings)
        }
        "reference" => reference_law(li, &Scale::Nd, nd.nd_speed)?,
        _ => feedback_law(li, &Scale::Nd)?,
    })
}

/// The law of a dimensional mission `dim`, with its feedback settings and, for law prescribed,
/// its length profile; sets `dim`'s tension (barberpole) or speed (prescribed) where the law
/// fixes them.
fn dim_law(
    li: &LawInput,
    dim: &mut DimMission,
) -> Result<(TensionLaw, FeedbackSettings, Option<LengthProfile>)> {
    let law_name = li.name.as_str();
    let settings = FeedbackSettings::default();
    let scale = Scale::Dim {
        mass: dim.mass_kg,
        length: dim.length_m,
        omega: dim.orbital_rate(),
    };
    let mut profile = None;
    let (law, settings) = match law_name {
        "constant" => (
            TensionLaw::Constant {
                nd_tension: dim.nondimensional().nd_tension,
            },
            settings,
        ),
        "quadratic" => {
            let k = q(
                "friction-k",
                &li.k
                    .clone()
                    .ok_or_else(|| input("friction-k: missing for law quadratic (N s^2/m^2 >= 0)"))?,
                Dim::QuadraticDrag,
            )?;
            if k < 0.0 {
                bail_input!("friction-k: must be >= 0 N s^2/m^2, got {k}");
            }
            (
                TensionLaw::Quadratic {
                    nd_tension: dim.nondimensional().nd_tension,
                    nd_k: k * dim.length_m / dim.mass_kg,
                },
                settings,
            )
        }
        "feedback" => feedback_law(li, &scale)?,
        "reference" => reference_law(li, &scale, dim.nondimensional().nd_speed)?,
        "barberpole" => {
            let k = match &li.k {
                Some(t) => q("friction-k", t, Dim::QuadraticDrag)?,
                None => 0.0,
            };
            if k < 0.0 {
                bail_input!("friction-k: must be >= 0 N s^2/m^2, got {k}");
            }
            let law = barberpole_law(
                li,
                dim.nondimensional().nd_tension,
                k * dim.length_m / dim.mass_kg,
            )?;
            // The mission's T0 is the exit tension at rest: the pull-off tension times the wrap.
            if let TensionLaw::Quadratic { nd_tension, .. } = law {
                dim.tension_n = nd_tension * dim.mass_kg * dim.length_m * dim.orbital_rate().powi(2);
            }
            (law, settings)
        }
        _ => {
            let p = prescribed_profile(li, &scale)?;
            // The dimensional record carries the profile's initial rate and no fixed tension.
            dim.speed_m_s = p.eval(p.start_time(), Some(0)).1 * dim.orbital_rate() * dim.length_m;
            profile = Some(p);
            (TensionLaw::Constant { nd_tension: 0.0 }, settings)
        }
    };
    Ok((law, settings, profile))
}

/// The label of a dimensional mission: its fields, less those the law sets.
fn dim_label(dim: &DimMission, profile: Option<&LengthProfile>, feedback: bool) -> String {
    if profile.is_some() {
        format!(
            "mbar={} kg, h={} km, Lf={} km",
            fmt_num(dim.mass_kg),
            fmt_num(dim.altitude_m / 1e3),
            fmt_num(dim.length_m / 1e3)
        )
    } else if feedback {
        format!(
            "mbar={} kg, L'0={} m/s, h={} km, Lf={} km",
            fmt_num(dim.mass_kg),
            fmt_num(dim.speed_m_s),
            fmt_num(dim.altitude_m / 1e3),
            fmt_num(dim.length_m / 1e3)
        )
    } else {
        format!(
            "T0={} mN, mbar={} kg, L'0={} m/s, h={} km, Lf={} km",
            fmt_num(dim.tension_n * 1e3),
            fmt_num(dim.mass_kg),
            fmt_num(dim.speed_m_s),
            fmt_num(dim.altitude_m / 1e3),
            fmt_num(dim.length_m / 1e3)
        )
    }
}

/// The barberpole brake (docs/laws.md, "Barberpole brake"): the tether leaves the spool with the
/// pull-off tension T0 + k L'^2 and is wrapped `turns` times round a post, which multiplies it by
/// the capstan factor e^(2 pi mu n) (Euler-Eytelwein). `nd_pull_off` and `nd_k` are the spool's
/// T~0 and k~; the result is the quadratic law of the exit tension.
fn barberpole_law(li: &LawInput, nd_pull_off: f64, nd_k: f64) -> Result<TensionLaw> {
    let n = li
        .turns
        .ok_or_else(|| input("turns: missing for law barberpole (brake turns n >= 0, e.g. 0.8)"))?;
    if !(n.is_finite() && (0.0..=20.0).contains(&n)) {
        bail_input!("turns: must be in [0, 20] turns, got {n}");
    }
    let mu = li.wrap_friction.unwrap_or(BARBERPOLE_DEFAULT_MU);
    if !(mu.is_finite() && (0.0..=2.0).contains(&mu)) {
        bail_input!(
            "wrap-friction: must be in [0, 2] (friction coefficient of the tether on the post), got {mu}"
        );
    }
    let f = tetherdyn_models::short::tension::capstan_factor(mu, n);
    let law = TensionLaw::Quadratic {
        nd_tension: nd_pull_off * f,
        nd_k: nd_k * f,
    };
    law.validate().map_err(|e| input(e.to_string()))?;
    Ok(law)
}

/// Default friction coefficient of the barberpole brake's wrap (docs/laws.md, "Barberpole brake").
pub const BARBERPOLE_DEFAULT_MU: f64 = 0.2;

/// Builds the reference law (docs/laws.md, "Reference-trajectory control") and its end settings:
/// the feedback law's gains (a, b; defaults 64 and 16 here), final length (feedback-lc), limits and
/// end conditions, plus the reference's duration, shape (default 4) and initial rate (default the
/// mission's speed `nd_speed`).
fn reference_law(li: &LawInput, scale: &Scale, nd_speed: f64) -> Result<(TensionLaw, FeedbackSettings)> {
    let (fb, settings) = feedback_law(li, scale)?;
    let TensionLaw::Feedback {
        nd_commanded_length,
        nd_min,
        nd_max,
        ..
    } = fb
    else {
        unreachable!("feedback_law builds a feedback law")
    };
    let (tf, nd_tf) = match &li.reference_duration {
        Some(t) => scale.time("reference-duration", t)?,
        None => bail_input!("reference-duration: missing for law reference (the time the reference takes to reach feedback-lc, e.g. 112min)"),
    };
    if !(tf > 0.0 && nd_tf <= 1e6) {
        bail_input!(
            "reference-duration: must be > 0 s and at most 1e6 / Omega, got {}",
            scale.show(tf, "s")
        );
    }
    let shape = li.reference_shape.unwrap_or(REFERENCE_DEFAULT_SHAPE);
    if !(shape.is_finite() && (1.0..=20.0).contains(&shape)) {
        bail_input!("reference-shape: must be in [1, 20], got {shape}");
    }
    let v0 = match &li.reference_speed {
        Some(t) => {
            let (v, nd) = scale.speed("reference-speed", t)?;
            if v < 0.0 {
                bail_input!("reference-speed: must be >= 0 m/s, got {}", scale.show(v, "m/s"));
            }
            nd
        }
        None => nd_speed,
    };
    if v0 * nd_tf > 3.0 * nd_commanded_length {
        bail_input!(
            "reference-duration: must be at most 3 Lc / v0 (the reference's mean speed at least a third of its initial speed), got {}",
            scale.show(tf, "s")
        );
    }
    let law = TensionLaw::Reference {
        a: li.a.unwrap_or(REFERENCE_DEFAULT_GAINS.0),
        b: li.b.unwrap_or(REFERENCE_DEFAULT_GAINS.1),
        shape,
        nd_final_length: nd_commanded_length,
        nd_duration: nd_tf,
        nd_start_speed: v0,
        nd_min,
        nd_max,
    };
    law.validate().map_err(|e| input(e.to_string()))?;
    Ok((law, settings))
}

/// Default gains (a, b) of the reference law: a critically damped length loop (b = 2 sqrt a) with
/// its natural frequency eight times the orbital rate (docs/laws.md, "Reference-trajectory control").
pub const REFERENCE_DEFAULT_GAINS: (f64, f64) = (64.0, 16.0);
/// Default shape exponent m of the reference (docs/laws.md, "Reference-trajectory control").
pub const REFERENCE_DEFAULT_SHAPE: f64 = 4.0;

/// Builds the feedback law and its end-condition settings.
fn feedback_law(li: &LawInput, scale: &Scale) -> Result<(TensionLaw, FeedbackSettings)> {
    // Ranges are checked here on the values as given (SI with units for a dimensional mission);
    // `TensionLaw::validate` checks the nondimensional law again.
    let lc = match &li.lc {
        Some(t) => {
            let (v, nd) = scale.length("feedback-lc", t)?;
            if !(v > 0.0 && nd <= 1.0 + 1e-12) {
                bail_input!(
                    "feedback-lc: must be in (0, Lf = {}], got {}",
                    scale.show(scale.full_length(), "m"),
                    scale.show(v, "m")
                );
            }
            nd.min(1.0)
        }
        None => 1.0,
    };
    let (min_given, nd_min) = match &li.t_min {
        Some(t) => scale.force("t-min", t)?,
        None => (0.0, 0.0),
    };
    if min_given < 0.0 {
        bail_input!(
            "t-min: must be >= 0 N (a brake cannot push), got {}",
            scale.show(min_given, "N")
        );
    }
    let nd_max = match &li.t_max {
        Some(t) => {
            let (v, nd) = scale.force("t-max", t)?;
            if v < min_given {
                bail_input!(
                    "t-max: must be >= t-min ({}), got {}",
                    scale.show(min_given, "N"),
                    scale.show(v, "N")
                );
            }
            nd
        }
        None => bail_input!(
            "t-max: missing for law {} (the largest tension the deployer can apply, e.g. 4N)",
            li.name
        ),
    };
    let law = TensionLaw::Feedback {
        a: li.a.unwrap_or(1.0),
        b: li.b.unwrap_or(3.0),
        c: li.c.unwrap_or(3.0),
        nd_commanded_length: lc,
        nd_min,
        nd_max,
    };
    law.validate().map_err(|e| input(e.to_string()))?;
    let mut s = FeedbackSettings::default();
    if let Some(v) = li.reach_tol {
        s.length_tol = v;
    }
    if let Some(t) = &li.reach_speed {
        let (v, nd) = scale.speed("reach-speed", t)?;
        if v <= 0.0 {
            bail_input!("reach-speed: must be > 0 m/s, got {}", scale.show(v, "m/s"));
        }
        s.speed_tol = nd;
    }
    if let Some(v) = li.reach_tol {
        if !(v > 0.0 && v < 1.0) {
            bail_input!("reach-tol: must be in (0, 1) as a fraction of Lc, got {v}");
        }
    }
    if let Some(o) = li.settle_orbits {
        if !(o.is_finite() && o >= 0.0) {
            bail_input!("settle-orbits: must be a finite number of orbits >= 0, got {o}");
        }
        s.settle_time = 2.0 * std::f64::consts::PI * o;
    }
    s.validate().map_err(input)?;
    Ok((law, s))
}

/// Builds the prescribed length profile (exactly one of rate, exp-c, length-table).
fn prescribed_profile(li: &LawInput, scale: &Scale) -> Result<LengthProfile> {
    let given = [li.rate.is_some(), li.exp_c.is_some(), li.length_table.is_some()];
    if given.iter().filter(|&&g| g).count() != 1 {
        bail_input!("law: prescribed needs exactly one of rate (e.g. 2m/s), exp-c (e.g. 0.3) or length-table (FILE.csv)");
    }
    let l0 = match &li.start_length {
        Some(t) => {
            let (v, nd) = scale.length("start-length", t)?;
            if v <= 0.0 {
                bail_input!("start-length: must be > 0 m, got {}", scale.show(v, "m"));
            }
            nd
        }
        None => 1e-6,
    };
    let p = if let Some(t) = &li.length_table {
        if li.start_length.is_some() {
            bail_input!("start-length: not used with length-table (the table's first row is the start)");
        }
        read_table(t, scale)?
    } else if let Some(r) = &li.rate {
        let (v, rate) = scale.speed("rate", r)?;
        if v < 0.0 {
            bail_input!(
                "rate: must be >= 0 m/s (0 = fixed length), got {}",
                scale.show(v, "m/s")
            );
        }
        LengthProfile::ConstantRate { l0, rate }
    } else {
        let c = li.exp_c.unwrap_or(0.0);
        if !(c.is_finite() && c > 0.0) {
            bail_input!("exp-c: must be a finite number > 0 (L' = c Omega L deploys), got {c}");
        }
        LengthProfile::Exponential { l0, c }
    };
    p.validate().map_err(|e| input(e.to_string()))?;
    Ok(p)
}

/// Suffix describing a law for labels.
fn law_label(law: &TensionLaw, dim: Option<&DimMission>) -> String {
    match *law {
        TensionLaw::Constant { .. } => String::new(),
        TensionLaw::Quadratic { nd_k, .. } => format!(", k~={}", fmt_num(nd_k)),
        TensionLaw::Feedback {
            a,
            b,
            c,
            nd_commanded_length,
            nd_min,
            nd_max,
        } => match dim {
            Some(d) => {
                let f = d.mass_kg * d.length_m * d.orbital_rate().powi(2);
                format!(
                    ", feedback a={} b={} c={} Lc={} km, T in [{} mN, {} N]",
                    fmt_num(a),
                    fmt_num(b),
                    fmt_num(c),
                    fmt_num(nd_commanded_length * d.length_m / 1e3),
                    fmt_num(nd_min * f * 1e3),
                    fmt_num(nd_max * f)
                )
            }
            None => format!(
                ", feedback a={} b={} c={} L~c={}, T~ in [{}, {}]",
                fmt_num(a),
                fmt_num(b),
                fmt_num(c),
                fmt_num(nd_commanded_length),
                fmt_num(nd_min),
                fmt_num(nd_max)
            ),
        },
        TensionLaw::Reference {
            a,
            b,
            shape,
            nd_final_length,
            nd_duration,
            nd_start_speed,
            nd_min,
            nd_max,
        } => match dim {
            Some(d) => {
                let w = d.orbital_rate();
                let f = d.mass_kg * d.length_m * w * w;
                format!(
                    ", reference a={} b={} Lc={} km tf={} min m={} v0={} m/s, T in [{} mN, {} N]",
                    fmt_num(a),
                    fmt_num(b),
                    fmt_num(nd_final_length * d.length_m / 1e3),
                    fmt_num(nd_duration / w / 60.0),
                    fmt_num(shape),
                    fmt_num(nd_start_speed * w * d.length_m),
                    fmt_num(nd_min * f * 1e3),
                    fmt_num(nd_max * f)
                )
            }
            None => format!(
                ", reference a={} b={} L~c={} t~f={} m={} v~0={}, T~ in [{}, {}]",
                fmt_num(a),
                fmt_num(b),
                fmt_num(nd_final_length),
                fmt_num(nd_duration),
                fmt_num(shape),
                fmt_num(nd_start_speed),
                fmt_num(nd_min),
                fmt_num(nd_max)
            ),
        },
    }
}

fn prescribed_name(law: &str) -> bool {
    law == "prescribed"
}

/// Suffix describing the brake for labels (nothing for the locking brake).
fn brake_label(brake: &Brake, dim: Option<&DimMission>) -> String {
    match *brake {
        Brake::Locking => String::new(),
        Brake::StickSlip { nd_static_friction } => match (nd_static_friction, dim) {
            (None, _) => ", stick-slip brake (Ts = T0)".to_string(),
            (Some(v), Some(d)) => format!(
                ", stick-slip brake (Ts = {} mN)",
                fmt_num(v * d.mass_kg * d.length_m * d.orbital_rate().powi(2) * 1e3)
            ),
            (Some(v), None) => format!(", stick-slip brake (T~s = {})", fmt_num(v)),
        },
    }
}

/// Suffix describing a prescribed profile for labels.
fn profile_label(p: &LengthProfile, d: &DimMission) -> String {
    let vs = d.orbital_rate() * d.length_m;
    match p {
        LengthProfile::ConstantRate { rate, .. } => format!(", prescribed rate {} m/s", fmt_num(rate * vs)),
        LengthProfile::Exponential { c, .. } => format!(", prescribed L' = {} Omega L", fmt_num(*c)),
        LengthProfile::Table { t, .. } => format!(", prescribed table ({} rows)", t.len()),
    }
}

/// Formats a number compactly for labels and reports ([`crate::numfmt::short`]: up to 4
/// decimals, scientific notation outside [1e-3, 1e6), no trailing zeros, never `-0`).
pub fn fmt_num(x: f64) -> String {
    crate::numfmt::short(x)
}

/// The constants set a resolved mission used, for the text reports: `earth (GM = …, R = … km)`,
/// `mantri2007 (…)`, or `none (nondimensional mission)`.
pub fn constants_line(r: &Resolved) -> String {
    match &r.dim {
        None => "none (nondimensional mission)".into(),
        Some(d) => body_constants(&d.body, false),
    }
}

/// The constants of a body for the text reports: `earth (GM = 3.986004418e14 m^3/s^2, R =
/// 6378.137 km)` (`mantri2007` for the dissertation's Earth), with `rotation` also its sidereal
/// rotation period (`, rotation = 23.9345 h`).
pub fn body_constants(body: &Body, rotation: bool) -> String {
    let name = match body.name.as_str() {
        "earth-mantri2007" => "mantri2007",
        n => n,
    };
    let turn = if rotation {
        format!(", rotation = {} h", fmt_num(body.rotation_period_s / 3600.0))
    } else {
        String::new()
    };
    format!(
        "{name} (GM = {:e} m^3/s^2, R = {} km{turn})",
        body.gm_m3_s2,
        fmt_num(body.radius_m / 1e3)
    )
}
