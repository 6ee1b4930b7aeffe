//! The mission's field table: every field of a short-tether mission (the dumbbell's mission and
//! deployer law, the brake, the end masses, the flexible model's tether, orbit and run, `deploy`'s
//! initial position) defined once, with its key, TOML section, kind, unit, range, default, help
//! and group. The mission file's keys, the server's JSON fields, the Python keyword arguments and
//! the CLI's flags are these names (the CLI's clap definitions are checked against the table by a
//! test of the CLI crate); [`MissionInput`] and [`FlexFields`] are generated from the same
//! definitions, so that no front end lists the fields again. Meaning of the flexible fields:
//! docs/flexible.md, "Command line and mission file"; of the laws: docs/laws.md.

use super::choices;
pub use super::field::{Field, Group, Kind, Section};
use super::value::{Dialect, FromValue, Value};
use crate::units::Dim;
use crate::InputError;
use std::path::PathBuf;

/// The commands whose fields the rule governs (the short-tether commands).
pub const COMMANDS: &[&str] = &["deploy", "map", "study", "design", "identify", "grid"];

const MISSION: &[&str] = &["deploy", "map", "study", "design", "identify"];
const BRAKE: &[&str] = &["deploy", "map", "study", "design", "identify", "grid"];
const MODEL: &[&str] = &["deploy", "map", "study"];
const DEPLOY: &[&str] = &["deploy"];
const MAP_DEPLOY: &[&str] = &["deploy", "map"];
pub(super) const SWEEPS: &[&str] = &["map", "study", "design", "identify", "grid"];
pub(super) const GRID: &[&str] = &["grid"];

/// The commands that take the fields of `group` (a law's parameters: [`by_laws`]).
pub(super) const fn by_group(group: Group) -> &'static [&'static str] {
    match group {
        Group::Mission | Group::DeployerLaw => MISSION,
        Group::Brake => BRAKE,
        Group::Model
        | Group::EndMasses
        | Group::FlexibleTether
        | Group::FlexibleOrbit
        | Group::FlexibleLimit => MODEL,
        Group::FlexibleRun | Group::InitialPosition => DEPLOY,
        Group::Numerics => COMMANDS,
        Group::IpGrid => SWEEPS,
        Group::Grid => GRID,
    }
}

/// The commands that take a parameter of the laws `laws` (`commands` when every law's).
pub(super) const fn by_laws(laws: &[&str], commands: &'static [&'static str]) -> &'static [&'static str] {
    if has(laws, "prescribed") {
        DEPLOY
    } else if has(laws, "feedback") || has(laws, "reference") {
        MAP_DEPLOY
    } else {
        commands
    }
}

const fn has(list: &[&str], name: &str) -> bool {
    let mut i = 0;
    while i < list.len() {
        if eq(list[i], name) {
            return true;
        }
        i += 1;
    }
    false
}

const fn eq(a: &str, b: &str) -> bool {
    let (a, b) = (a.as_bytes(), b.as_bytes());
    if a.len() != b.len() {
        return false;
    }
    let mut i = 0;
    while i < a.len() {
        if a[i] != b[i] {
            return false;
        }
        i += 1;
    }
    true
}

/// A field of `group` named `name`, as text, in its group's section, taken by every front end
/// (the builders below set the rest).
pub(super) const fn f(name: &'static str, group: Group) -> Field {
    let section = match group {
        Group::DeployerLaw | Group::Brake => Section::Deployer,
        Group::FlexibleTether => Section::Tether,
        Group::FlexibleOrbit => Section::Orbit,
        _ => Section::Top,
    };
    let json = matches!(
        group,
        Group::Mission | Group::DeployerLaw | Group::Brake | Group::InitialPosition
    );
    Field {
        name,
        toml_key: name,
        section,
        kind: Kind::Text,
        unit: "",
        range: None,
        default: None,
        help: "",
        group,
        laws: &[],
        cli: true,
        json,
        json_refused: None,
        python: !matches!(group, Group::InitialPosition),
        commands: by_group(group),
    }
}

impl Field {
    pub(super) const fn q(self, dim: Dim, unit: &'static str) -> Self {
        Field {
            kind: Kind::Quantity(dim),
            unit,
            ..self
        }
    }
    pub(super) const fn num(self) -> Self {
        Field {
            kind: Kind::Number,
            ..self
        }
    }
    pub(super) const fn kind(self, kind: Kind) -> Self {
        Field { kind, ..self }
    }
    pub(super) const fn unit(self, unit: &'static str) -> Self {
        Field { unit, ..self }
    }
    pub(super) const fn range(self, r: &'static str) -> Self {
        Field {
            range: Some(r),
            ..self
        }
    }
    pub(super) const fn default(self, d: &'static str) -> Self {
        Field {
            default: Some(d),
            ..self
        }
    }
    pub(super) const fn key(self, toml_key: &'static str) -> Self {
        Field { toml_key, ..self }
    }
    const fn laws(self, laws: &'static [&'static str]) -> Self {
        Field {
            laws,
            commands: by_laws(laws, self.commands),
            ..self
        }
    }
    pub(super) const fn no_cli(self) -> Self {
        Field { cli: false, ..self }
    }
    pub(super) const fn no_json(self) -> Self {
        Field { json: false, ..self }
    }
    pub(super) const fn no_toml(self) -> Self {
        Field {
            section: Section::None,
            ..self
        }
    }
    pub(super) const fn refused_by_server(self, why: &'static str) -> Self {
        Field {
            json: false,
            json_refused: Some(why),
            ..self
        }
    }
    pub(super) const fn json(self) -> Self {
        Field { json: true, ..self }
    }
    pub(super) const fn commands(self, commands: &'static [&'static str]) -> Self {
        Field { commands, ..self }
    }
    pub(super) const fn help(self, help: &'static str) -> Self {
        Field {
            help: help.trim_ascii(),
            ..self
        }
    }

    /// The Python keyword: the name in snake_case.
    pub fn python_name(&self) -> String {
        self.name.replace('-', "_")
    }

    /// Whether a mission file holds it.
    pub const fn in_file(&self) -> bool {
        !matches!(self.section, Section::None)
    }
}

const FEEDBACK: &[&str] = &["feedback", "reference"];
const PRESCRIBED: &[&str] = &["prescribed"];

/// Generates [`FIELDS`], [`MissionInput`] and [`FlexFields`] from one list: each entry is a
/// field's help (its doc comment), its member in the struct with its type, and its table entry.
macro_rules! mission_fields {
    (
        top { $( #[doc = $th:literal] $tid:ident : $tty:ty = $tf:expr; )* }
        flex { $( #[doc = $fh:literal] $fid:ident : $fty:ty = $ff:expr; )* }
        tail { $( #[doc = $lh:literal] $lid:ident : $lty:ty = $lf:expr; )* }
    ) => {
        /// Every field of the mission, in the order front ends list them.
        pub static FIELDS: &[Field] = &[
            $( $tf.help($th), )*
            $( $ff.help($fh), )*
            $( $lf.help($lh), )*
        ];

        /// The struct members of [`FIELDS`], in its order (checked against the names).
        #[cfg(test)]
        const MEMBERS: &[&str] = &[$(stringify!($tid),)* $(stringify!($fid),)* $(stringify!($lid),)*];

        /// The number of fields before the flexible ones in [`FIELDS`].
        const TOP_N: usize = [$(stringify!($tid)),*].len();

        /// A short-tether mission as the user gives it: every field optional, quantities as text
        /// with a unit (`"75mN"`) or a bare SI number (`"0.075"`); a field not given takes the
        /// default mission's value ([`crate::mission::DEFAULT_MISSION`]). The members are the
        /// fields of [`FIELDS`] in snake_case (`friction_k` is `--friction-k` and `[deployer]
        /// k`); errors name them in kebab-case. Set them by name with
        /// [`MissionInput::from_fields`].
        #[derive(Debug, Clone, Default, PartialEq, serde::Serialize, serde::Deserialize)]
        pub struct MissionInput {
            $( #[doc = $th] pub $tid: Option<$tty>, )*
            $( #[doc = $lh] pub $lid: Option<$lty>, )*
            /// The flexible model's fields (`--model flexible`; [`crate::flexible::resolve_mission`]).
            pub flex: FlexFields,
        }

        /// The fields only the flexible model uses (`--model flexible`): the groups
        /// [`Group::FlexibleTether`], [`Group::FlexibleOrbit`], [`Group::FlexibleRun`] and
        /// [`Group::FlexibleLimit`] of [`FIELDS`]. Meaning and defaults: docs/flexible.md,
        /// "Command line and mission file".
        #[derive(Debug, Clone, Default, PartialEq, serde::Serialize, serde::Deserialize)]
        pub struct FlexFields {
            $( #[doc = $fh] pub $fid: Option<$fty>, )*
        }

        impl MissionInput {
            /// Sets field `FIELDS[index]` from `v`, converted by its kind.
            #[allow(unused_assignments)]
            fn set_index(&mut self, index: usize, v: &Value, d: Dialect) -> Result<(), InputError> {
                let f = &FIELDS[index];
                let mut i = 0usize;
                $( if i == index { self.$tid = Some(<$tty as FromValue>::from_value(v, f, d)?); return Ok(()); } i += 1; )*
                $( if i == index { self.flex.$fid = Some(<$fty as FromValue>::from_value(v, f, d)?); return Ok(()); } i += 1; )*
                $( if i == index { self.$lid = Some(<$lty as FromValue>::from_value(v, f, d)?); return Ok(()); } i += 1; )*
                unreachable!("FIELDS has {i} fields")
            }

            /// Whether each field of [`FIELDS`] is given, in its order.
            pub fn given(&self) -> Vec<bool> {
                vec![
                    $( self.$tid.is_some(), )*
                    $( self.flex.$fid.is_some(), )*
                    $( self.$lid.is_some(), )*
                ]
            }

            /// This input's fields over `base`'s (flags over a mission file).
            pub fn over(self, base: MissionInput) -> MissionInput {
                MissionInput {
                    $( $tid: self.$tid.or(base.$tid), )*
                    $( $lid: self.$lid.or(base.$lid), )*
                    flex: self.flex.over(base.flex),
                }
            }
        }

        impl FlexFields {
            /// This input's fields over `base`'s (flags over a mission file).
            pub fn over(self, base: FlexFields) -> FlexFields {
                FlexFields { $( $fid: self.$fid.or(base.$fid), )* }
            }

            /// The first field given, by its name (to refuse them for the dumbbell).
            pub fn first_given(&self) -> Option<&'static str> {
                [$( self.$fid.is_some() ),*]
                    .iter()
                    .position(|&g| g)
                    .map(|j| FIELDS[TOP_N + j].name)
            }
        }
    };
}

mission_fields! {
    top {
        /// Name shown before the label (mission files and Python).
        name: String = f("name", Group::Mission).no_cli().no_json();
        /// Deployer friction tension T0.
        tension: String = f("tension", Group::Mission).q(Dim::Force, "N").default("75mN");
        /// Effective mass mbar = ma mb / (ma + mb).
        mass: String = f("mass", Group::Mission).q(Dim::Mass, "kg").default("17.5kg");
        /// Initial separation velocity L'0.
        speed: String = f("speed", Group::Mission).q(Dim::Speed, "m/s").default("4m/s");
        /// Altitude h of the circular orbit.
        altitude: String = f("altitude", Group::Mission).q(Dim::Length, "m").default("1200km");
        /// Total tether length Lf.
        length: String = f("length", Group::Mission).q(Dim::Length, "m").default("2.85km");
        /// Nondimensional tension T~0 = T0 / (mbar Lf Omega^2) (instead of the dimensional mission).
        nd_tension: f64 = f("nd-tension", Group::Mission).num();
        /// Nondimensional initial speed L~'0 = L'0 / (Omega Lf).
        nd_speed: f64 = f("nd-speed", Group::Mission).num();
        /// Physical constants: earth (modern) or mantri2007 (the dissertation's).
        constants: String = f("constants", Group::Mission).kind(Kind::Choice(choices::CONSTANTS)).default("earth");
        /// Deployer tension law.
        law: String = f("law", Group::DeployerLaw).kind(Kind::Choice(choices::LAW)).default("constant");
        /// Quadratic friction coefficient k (bare k~ for a nondimensional mission).
        friction_k: String = f("friction-k", Group::DeployerLaw).key("k").q(Dim::QuadraticDrag, "N s^2/m^2")
            .range(">= 0").laws(&["quadratic", "barberpole"]);
        /// Feedback gain a on L - Lc.
        feedback_a: f64 = f("feedback-a", Group::DeployerLaw).key("a").num().default("1 (reference: 64)").laws(FEEDBACK);
        /// Feedback gain b on L'/Omega.
        feedback_b: f64 = f("feedback-b", Group::DeployerLaw).key("b").num().default("3 (reference: 16)").laws(FEEDBACK);
        /// Feedback gain c on L.
        feedback_c: f64 = f("feedback-c", Group::DeployerLaw).key("c").num().default("3").laws(&["feedback"]);
        /// Commanded length Lc of the feedback law.
        feedback_lc: String = f("feedback-lc", Group::DeployerLaw).key("lc").q(Dim::Length, "m")
            .range("(0, Lf]").default("Lf").laws(FEEDBACK);
        /// Smallest tension of the feedback law.
        t_min: String = f("t-min", Group::DeployerLaw).q(Dim::Force, "N").range(">= 0").default("0").laws(FEEDBACK);
        /// Largest tension of the feedback law (required by it).
        t_max: String = f("t-max", Group::DeployerLaw).q(Dim::Force, "N").range(">= t-min").laws(FEEDBACK);
        /// length_reached: |L - Lc| within this fraction of Lc.
        reach_tol: f64 = f("reach-tol", Group::DeployerLaw).num().range("(0, 1)").default("0.01").laws(FEEDBACK);
        /// length_reached: |L'| below this speed.
        reach_speed: String = f("reach-speed", Group::DeployerLaw).q(Dim::Speed, "m/s").range("> 0")
            .default("1e-3 Omega Lf").laws(FEEDBACK);
        /// Orbits integrated after length_reached to measure the residual libration.
        settle_orbits: f64 = f("settle-orbits", Group::DeployerLaw).num().unit("orbits").range(">= 0")
            .default("1").laws(FEEDBACK);
        /// Prescribed law: constant deployment rate L' (0 = fixed length).
        rate: String = f("rate", Group::DeployerLaw).q(Dim::Speed, "m/s").range(">= 0").laws(PRESCRIBED);
        /// Prescribed law: exponential deployment L' = c Omega L with this c.
        exp_c: f64 = f("exp-c", Group::DeployerLaw).num().range("> 0").laws(PRESCRIBED);
        /// Prescribed law: piecewise-linear length table (CSV t_s,length_m or t_nd,length_frac).
        length_table: PathBuf = f("length-table", Group::DeployerLaw).kind(Kind::Path).laws(PRESCRIBED)
            .refused_by_server("the server reads no files; give rate or exp-c");
        /// Prescribed law (rate, exp-c): length at t = 0.
        start_length: String = f("start-length", Group::DeployerLaw).q(Dim::Length, "m").range("> 0")
            .default("eps Lf").laws(PRESCRIBED);
        /// Reference law: duration tf of the reference (it reaches feedback-lc at tf).
        reference_duration: String = f("reference-duration", Group::DeployerLaw).q(Dim::Duration, "s")
            .range("(0, 3 Lc / v0]").laws(&["reference"]);
        /// Reference law: shape exponent m of the reference's rate.
        reference_shape: f64 = f("reference-shape", Group::DeployerLaw).num().range("[1, 20]").default("4")
            .laws(&["reference"]);
        /// Reference law: the reference's rate at t = 0.
        reference_speed: String = f("reference-speed", Group::DeployerLaw).q(Dim::Speed, "m/s").range(">= 0")
            .default("speed").laws(&["reference"]);
        /// Barberpole law: brake turns n of the tether round the post.
        turns: f64 = f("turns", Group::DeployerLaw).num().unit("turns").range("[0, 20]").laws(&["barberpole"]);
        /// Barberpole law: friction coefficient mu of the tether on the post.
        wrap_friction: f64 = f("wrap-friction", Group::DeployerLaw).num().range("[0, 2]").default("0.2")
            .laws(&["barberpole"]);
        /// Brake at L' = 0 (friction laws).
        brake: String = f("brake", Group::Brake).kind(Kind::Choice(choices::BRAKE)).default("locking");
        /// Static friction Ts of the stick-slip brake.
        static_friction: String = f("static-friction", Group::Brake).q(Dim::Force, "N").range(">= tension")
            .default("tension");
        /// Static friction of the stick-slip brake, nondimensional T~s.
        nd_static_friction: f64 = f("nd-static-friction", Group::Brake).num().range("[T~0, 1e6]")
            .default("nd-tension");
        /// Model: dumbbell or flexible (the front end picks the model; the mission ignores it).
        model: String = f("model", Group::Model).kind(Kind::Choice(choices::SHORT_MODEL)).default("dumbbell")
            .no_toml().no_json();
        /// Mass of A, the deployer side with the undeployed tether (with mass-b instead of mass).
        mass_a: String = f("mass-a", Group::EndMasses).q(Dim::Mass, "kg").range("(0, 1e12]");
        /// Mass of the end body B.
        mass_b: String = f("mass-b", Group::EndMasses).q(Dim::Mass, "kg").range("(0, 1e12]");
    }
    flex {
        /// Tether linear density.
        linear_density: String = f("linear-density", Group::FlexibleTether).q(Dim::LinearDensity, "kg/m")
            .default("0.33kg/km");
        /// Axial stiffness EA (instead of material).
        stiffness: String = f("stiffness", Group::FlexibleTether).q(Dim::Force, "N");
        /// Tether material with a Young's modulus (EA = E pi d^2 / 4).
        material: String = f("material", Group::FlexibleTether).kind(Kind::Choice(choices::ELASTIC_MATERIAL))
            .default("spectra");
        /// Tether diameter (EA with material; drag width).
        diameter: String = f("diameter", Group::FlexibleTether).q(Dim::Length, "m").default("0.75mm");
        /// Damping ratio of a segment's axial mode.
        damping_ratio: f64 = f("damping-ratio", Group::FlexibleTether).num().range("[0, 10]").default("0.1");
        /// Segments N of the full tether.
        segments: u64 = f("segments", Group::FlexibleTether).kind(Kind::Count).range("[1, 2000]").default("10");
        /// Perigee altitude (instead of altitude; with apogee or eccentricity).
        perigee: String = f("perigee", Group::FlexibleOrbit).q(Dim::Length, "m");
        /// Apogee altitude (with perigee).
        apogee: String = f("apogee", Group::FlexibleOrbit).q(Dim::Length, "m");
        /// Eccentricity (with perigee, instead of apogee).
        eccentricity: f64 = f("eccentricity", Group::FlexibleOrbit).num().range("[0, 0.9]");
        /// Orbit inclination, degrees.
        inclination: f64 = f("inclination", Group::FlexibleOrbit).num().unit("deg").default("0");
        /// Include the body's J2.
        j2: bool = f("j2", Group::FlexibleOrbit).kind(Kind::Bool).default("false");
        /// Aerodynamic drag (exponential atmosphere; perigee >= 100 km).
        drag: bool = f("drag", Group::FlexibleOrbit).kind(Kind::Bool).default("false");
        /// Drag: A's area.
        area_a: String = f("area-a", Group::FlexibleOrbit).q(Dim::Area, "m^2").default("1m2");
        /// Drag: B's area.
        area_b: String = f("area-b", Group::FlexibleOrbit).q(Dim::Area, "m^2").default("0.25m2");
        /// Drag: A's drag coefficient.
        cd_a: f64 = f("cd-a", Group::FlexibleOrbit).num().default("2.2");
        /// Drag: B's drag coefficient.
        cd_b: f64 = f("cd-b", Group::FlexibleOrbit).num().default("2.2");
        /// Drag: the tether's coefficient on the normal wind.
        tether_cd: f64 = f("tether-cd", Group::FlexibleOrbit).num().default("2.2");
        /// Start: deploying (B leaves A at speed along theta, phi) or deployed (the full length).
        start: String = f("start", Group::FlexibleRun).kind(Kind::Choice(choices::FLEX_START)).default("deploying");
        /// Deployed start: extra relative stretch of every segment.
        stretch: f64 = f("stretch", Group::FlexibleRun).num().range("(-0.5, 1]").default("0");
        /// Deployed start: run length.
        duration: String = f("duration", Group::FlexibleRun).q(Dim::Duration, "s").default("one orbit");
        /// Deploying start: time limit.
        max_duration: String = f("max-duration", Group::FlexibleLimit).q(Dim::Duration, "s").default("4h");
        /// Interval between samples of the trajectory and the nodes.
        sample_interval: String = f("sample-interval", Group::FlexibleRun).q(Dim::Duration, "s").default("10s")
            .no_toml();
    }
    tail {
        /// One deployment's initial in-plane angle theta0, degrees (`deploy`; `map` sweeps it).
        theta: f64 = f("theta", Group::InitialPosition).kind(Kind::Angle).unit("deg")
            .range("[-90, 90] (flexible: [-360, 360])").default("0");
        /// One deployment's initial out-of-plane angle phi0, degrees (`deploy`; `map` sweeps it).
        phi: f64 = f("phi", Group::InitialPosition).kind(Kind::Angle).unit("deg").range("[-90, 90]").default("0");
    }
}

/// The field named `name`.
pub fn field(name: &str) -> Option<&'static Field> {
    FIELDS.iter().find(|f| f.name == name)
}

/// The mission file's field at `key` of `section`.
pub fn toml_field(section: Section, key: &str) -> Option<&'static Field> {
    FIELDS.iter().find(|f| f.section == section && f.toml_key == key)
}

/// Whether a server request takes `f` among the mission's fields (`position` false) or
/// `deploy`'s initial position (`position` true).
const fn server_takes(f: &Field, position: bool) -> bool {
    f.json && matches!(f.group, Group::InitialPosition) == position
}

/// The number of fields a server request takes ([`server_names`]).
pub const fn server_count(position: bool) -> usize {
    let (mut n, mut i) = (0, 0);
    while i < FIELDS.len() {
        if server_takes(&FIELDS[i], position) {
            n += 1;
        }
        i += 1;
    }
    n
}

/// The names of the `N` fields (`N` from [`server_count`]) a server request takes, in table
/// order: the mission's fields (`position` false) or `deploy`'s initial position (true).
pub const fn server_names<const N: usize>(position: bool) -> [&'static str; N] {
    let mut out = [""; N];
    let (mut n, mut i) = (0, 0);
    while i < FIELDS.len() {
        if server_takes(&FIELDS[i], position) {
            out[n] = FIELDS[i].name;
            n += 1;
        }
        i += 1;
    }
    out
}

impl MissionInput {
    /// Sets `field` from a front end's value, converted by the field's kind (the errors name
    /// the field, worded for the dialect `d`).
    pub fn set(&mut self, field: &Field, v: &Value, d: Dialect) -> Result<(), InputError> {
        let index = FIELDS
            .iter()
            .position(|f| f.name == field.name)
            .expect("a field of FIELDS");
        self.set_index(index, v, d)
    }

    /// Sets the fields `(name, value)` in order. A name is the field's name ([`Dialect::Python`]:
    /// in snake_case) among those the dialect takes; an unknown one is `mission: unknown field
    /// 'x' (allowed: ...)`.
    pub fn set_fields<K: AsRef<str>>(
        &mut self,
        fields: impl IntoIterator<Item = (K, Value)>,
        d: Dialect,
    ) -> Result<(), InputError> {
        for (key, v) in fields {
            let key = key.as_ref();
            let taken = |f: &&Field| match d {
                Dialect::Python => f.python && f.python_name() == key,
                Dialect::Cli => f.cli && f.name == key,
                Dialect::Json => f.json && f.name == key,
                Dialect::Toml => f.in_file() && f.name == key,
            };
            match FIELDS.iter().find(taken) {
                Some(f) => self.set(f, &v, d)?,
                None => {
                    let allowed: Vec<String> = FIELDS
                        .iter()
                        .filter(|f| match d {
                            Dialect::Python => f.python,
                            Dialect::Cli => f.cli,
                            Dialect::Json => f.json,
                            Dialect::Toml => f.in_file(),
                        })
                        .map(|f| match d {
                            Dialect::Python => f.python_name(),
                            _ => f.name.to_string(),
                        })
                        .collect();
                    crate::error::bail_input!(
                        "mission: unknown field '{key}' (allowed: {})",
                        allowed.join(", ")
                    );
                }
            }
        }
        Ok(())
    }

    /// A mission input from a front end's fields ([`MissionInput::set_fields`]).
    pub fn from_fields<K: AsRef<str>>(
        fields: impl IntoIterator<Item = (K, Value)>,
        d: Dialect,
    ) -> Result<MissionInput, InputError> {
        let mut m = MissionInput::default();
        m.set_fields(fields, d)?;
        Ok(m)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;

    #[test]
    fn the_default_mission_is_the_dimensional_fields() {
        for (i, (name, value)) in crate::mission::DEFAULT_MISSION.iter().enumerate() {
            let f = &FIELDS[i + 1];
            assert_eq!((f.name, f.default), (*name, Some(*value)));
            assert!(
                f.group == Group::Mission && matches!(f.kind, Kind::Quantity(_)),
                "{name}"
            );
        }
    }

    #[test]
    fn names_are_unique_and_members_their_snake_case() {
        assert_eq!(MEMBERS.len(), FIELDS.len());
        for (f, m) in FIELDS.iter().zip(MEMBERS) {
            assert_eq!(f.python_name(), *m, "{}", f.name);
            assert!(!f.help.is_empty() && !f.help.contains('\n'), "{}", f.name);
            assert_eq!(
                FIELDS.iter().filter(|g| g.name == f.name).count(),
                1,
                "{}",
                f.name
            );
            if f.in_file() {
                assert_eq!(toml_field(f.section, f.toml_key), Some(f), "{}", f.name);
            }
        }
    }

    /// A sample value of each kind, as every front end holds it: (TOML literal, value).
    fn sample(f: &Field) -> (String, Value) {
        match f.kind {
            Kind::Quantity(_) => ("\"3.5\"".into(), Value::Text("3.5".into())),
            Kind::Number => ("0.25".into(), Value::Float(0.25)),
            Kind::Angle => ("5".into(), Value::Int(5)),
            Kind::Count => ("7".into(), Value::Int(7)),
            Kind::Bool => ("true".into(), Value::Bool(true)),
            Kind::Choice(c) => (format!("\"{}\"", c[0]), Value::Text(c[0].into())),
            Kind::Path => ("\"/tmp/table.csv\"".into(), Value::Text("/tmp/table.csv".into())),
            Kind::Text => ("\"demo\"".into(), Value::Text("demo".into())),
        }
    }

    /// Every field, set alone, reads the same from a mission file, a JSON request, Python
    /// keywords and flags, and sets its own member only.
    #[test]
    fn every_field_round_trips_through_every_front_end() {
        for (i, f) in FIELDS.iter().enumerate() {
            let (literal, v) = sample(f);
            let mut results = Vec::new();
            if f.in_file() {
                let text = match f.section {
                    Section::Top => format!("{} = {literal}\n", f.toml_key),
                    s => format!("[{}]\n{} = {literal}\n", s.key(), f.toml_key),
                };
                let m = MissionInput::from_toml(&text, Path::new("m.toml")).expect(f.name);
                results.push(("toml", m.input));
            }
            if f.json {
                let json: serde_json::Value = serde_json::from_str(&literal).unwrap();
                let m = MissionInput::from_fields([(f.name, Value::from_json(&json))], Dialect::Json);
                results.push(("json", m.expect(f.name)));
            }
            if f.python {
                let m = MissionInput::from_fields([(f.python_name(), v.clone())], Dialect::Python);
                results.push(("python", m.expect(f.name)));
            }
            if f.cli {
                let m = MissionInput::from_fields([(f.name, v.clone())], Dialect::Cli);
                results.push(("cli", m.expect(f.name)));
            }
            assert!(results.len() >= 2, "{}: in at least two front ends", f.name);
            let (_, first) = &results[0];
            for (front, m) in &results {
                assert_eq!(m, first, "{}: {front}", f.name);
            }
            let given = first.given();
            assert!(given[i], "{}", f.name);
            assert_eq!(given.iter().filter(|&&g| g).count(), 1, "{}", f.name);
        }
    }

    /// A whole mission reads the same from every front end and resolves alike.
    #[test]
    fn a_mission_resolves_alike_from_every_front_end() {
        let toml = "tension = \"50mN\"\nmass = 20\n[deployer]\nlaw = \"quadratic\"\nk = 0.003\nbrake = \"stick-slip\"\nstatic-friction = \"60mN\"\n";
        let file = MissionInput::from_toml(toml, Path::new("m.toml")).unwrap().input;
        let fields = [
            ("tension", Value::Text("50mN".into())),
            ("mass", Value::Int(20)),
            ("law", Value::Text("quadratic".into())),
            ("friction-k", Value::Float(0.003)),
            ("brake", Value::Text("stick-slip".into())),
            ("static-friction", Value::Text("60mN".into())),
        ];
        let json = MissionInput::from_fields(fields.clone(), Dialect::Json).unwrap();
        let python = MissionInput::from_fields(
            fields.iter().map(|(k, v)| (k.replace('-', "_"), v.clone())),
            Dialect::Python,
        )
        .unwrap();
        assert_eq!(file, json);
        assert_eq!(file, python);
        let (a, b) = (file.resolve().unwrap(), python.resolve().unwrap());
        assert_eq!(a.label, b.label);
        assert_eq!(format!("{:?}", a.law), format!("{:?}", b.law));
    }

    /// Type errors keep each front end's wording and name the field.
    #[test]
    fn type_errors_keep_each_front_ends_wording() {
        let err = |k: &str, v: Value, d| MissionInput::from_fields([(k, v)], d).unwrap_err().to_string();
        assert_eq!(
            err("nd-speed", Value::Text("x".into()), Dialect::Json),
            "nd-speed: expected a number, got a string"
        );
        assert_eq!(
            err("nd_speed", Value::Text("x".into()), Dialect::Python),
            "nd-speed: expected a number, got str"
        );
        assert_eq!(
            err("segments", Value::Float(2.5), Dialect::Python),
            "segments: expected a whole number >= 0, got float"
        );
        assert_eq!(
            err("j2", Value::Int(1), Dialect::Python),
            "j2: expected True or False, got int"
        );
        assert_eq!(
            err("theta", Value::Bool(true), Dialect::Json),
            "theta: expected an angle in degrees (a number or a string such as \"5deg\"), got a boolean"
        );
        assert!(err("tension_n", Value::Int(1), Dialect::Python)
            .starts_with("mission: unknown field 'tension_n' (allowed: name, tension, mass, speed,"));
        let toml = |t: &str| {
            MissionInput::from_toml(t, Path::new("m.toml"))
                .unwrap_err()
                .to_string()
        };
        assert_eq!(
            toml("nd-tension = \"abc\""),
            "mission: m.toml: invalid type: string \"abc\", expected f64"
        );
        assert_eq!(
            toml("[tether]\nsegments = -3"),
            "mission: m.toml: [tether] invalid value: integer `-3`, expected u64"
        );
        assert_eq!(
            toml("[orbit]\nfoo = 1"),
            "mission: m.toml: [orbit] unknown field `foo`, expected one of `perigee`, `apogee`, \
             `eccentricity`, `inclination`, `j2`, `drag`, `area-a`, `area-b`, `cd-a`, `cd-b`, `tether-cd`"
        );
        assert_eq!(
            toml("deployer = 3"),
            "mission: m.toml: invalid type: integer `3`, expected struct DeployerFile"
        );
    }
}
