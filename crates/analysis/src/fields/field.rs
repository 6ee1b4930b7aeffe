//! The types of the field tables ([`super::FIELDS`], [`super::OPTIONS`]): a field, its kind,
//! its group and its mission-file section.

use crate::units::Dim;

/// The TOML section of a mission file that holds a field.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Section {
    /// The top level.
    Top,
    /// `[deployer]`: the tension law and the brake.
    Deployer,
    /// `[tether]`: the flexible tether.
    Tether,
    /// `[orbit]`: the flexible model's orbit.
    Orbit,
    /// Not a mission-file key (a flag or keyword only).
    None,
}

impl Section {
    /// The sections that are TOML tables, in the order a mission file is read.
    pub const TABLES: [Section; 3] = [Section::Deployer, Section::Tether, Section::Orbit];

    /// The table's name (`deployer`); empty for the top level.
    pub const fn key(self) -> &'static str {
        match self {
            Section::Deployer => "deployer",
            Section::Tether => "tether",
            Section::Orbit => "orbit",
            Section::Top | Section::None => "",
        }
    }

    /// The type serde names for a section that is not a table (`expected struct DeployerFile`).
    pub const fn serde_name(self) -> &'static str {
        match self {
            Section::Deployer => "struct DeployerFile",
            Section::Tether => "struct TetherFile",
            Section::Orbit => "struct OrbitFile",
            Section::Top | Section::None => "struct MissionFile",
        }
    }
}

/// What a field holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// A quantity of a dimension: text with a unit, or a bare SI number.
    Quantity(Dim),
    /// A plain finite number.
    Number,
    /// An angle in degrees: a number (or, on the command line and in JSON, text such as `5deg`).
    Angle,
    /// A whole number >= 0.
    Count,
    /// true or false.
    Bool,
    /// One of the listed names.
    Choice(&'static [&'static str]),
    /// A file path.
    Path,
    /// Free text.
    Text,
}

/// The group a field belongs to: the CLI's flag groups and the commands that take them.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Group {
    /// The mission (dimensional or nondimensional) and its constants.
    Mission,
    /// The deployer's tension law and its parameters.
    DeployerLaw,
    /// The brake at L' = 0.
    Brake,
    /// The model: dumbbell or flexible.
    Model,
    /// The end masses (mbar from them; required by the flexible model).
    EndMasses,
    /// The flexible tether.
    FlexibleTether,
    /// The flexible model's orbit.
    FlexibleOrbit,
    /// One flexible run's start and sampling (`deploy --model flexible` only).
    FlexibleRun,
    /// The flexible model's time limit of a deploying start.
    FlexibleLimit,
    /// `deploy`'s initial position.
    InitialPosition,
    /// The integrator's options ([`super::options::OPTIONS`]).
    Numerics,
    /// The grid of initial positions of a sweep ([`super::options::OPTIONS`]).
    IpGrid,
    /// The (T~0, L~'0) grid of `grid` ([`super::options::OPTIONS`]).
    Grid,
}

/// One field of the mission.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Field {
    /// The name: the flag (`--nd-tension`), the JSON field and (in snake_case) the Python keyword.
    pub name: &'static str,
    /// The mission file's key in [`Field::section`] (the name, or a short one: `[deployer] k`).
    pub toml_key: &'static str,
    /// The mission file's section.
    pub section: Section,
    /// What it holds.
    pub kind: Kind,
    /// The SI unit of a quantity or the unit of a number (empty if none).
    pub unit: &'static str,
    /// The range the library checks, as text (`[0, 20]`), if any.
    pub range: Option<&'static str>,
    /// The default, as text, if any.
    pub default: Option<&'static str>,
    /// One line of help.
    pub help: &'static str,
    /// The group.
    pub group: Group,
    /// The laws that use it (deployer-law parameters); empty: every law.
    pub laws: &'static [&'static str],
    /// Whether the CLI has a flag of this name.
    pub cli: bool,
    /// Whether a server request takes it.
    pub json: bool,
    /// Why the server refuses it, if it does (it names the CLI's flag in its message).
    pub json_refused: Option<&'static str>,
    /// Whether the Python package takes it as a keyword.
    pub python: bool,
    /// The commands that take it, of [`super::COMMANDS`] (what each command accepts:
    /// [`super::accepts::refuse`]).
    pub commands: &'static [&'static str],
}
