//! Mission flags shared by `deploy`, `map`, `study`, `grid` and the design tools, mapped onto the
//! library's [`MissionInput`] (the file format and every rule are documented in
//! [`tetherdyn_analysis::mission`]); flags override the `--mission` file's fields.

use crate::errln;
use anyhow::Result;
use std::path::PathBuf;
use tetherdyn_analysis::fields::{values_of, Dialect};
pub use tetherdyn_analysis::mission::{body_constants, constants_line, fmt_num, MissionInput, Resolved};

/// Mission flags (serialised by their names onto the library's field table).
#[derive(clap::Args, Debug, Clone, Default, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
#[command(
    next_help_heading = "Mission (dimensional; default: h=1200km Lf=2.85km T0=75mN mbar=17.5kg L'0=4m/s)"
)]
pub struct MissionArgs {
    /// Deployer friction tension T0, e.g. 75mN, 0.1N.
    #[arg(long, value_name = "FORCE", allow_hyphen_values = true)]
    pub tension: Option<String>,
    /// Effective mass mbar = ma·mb/(ma+mb), e.g. 17.5kg.
    #[arg(long, value_name = "MASS", allow_hyphen_values = true)]
    pub mass: Option<String>,
    /// Initial separation velocity L'0, e.g. 4m/s.
    #[arg(long, value_name = "SPEED", allow_hyphen_values = true)]
    pub speed: Option<String>,
    /// Orbital altitude h of the circular orbit, e.g. 1200km.
    #[arg(long, value_name = "LENGTH", allow_hyphen_values = true)]
    pub altitude: Option<String>,
    /// Total tether length Lf, e.g. 2.85km or 2850m.
    #[arg(long, value_name = "LENGTH", allow_hyphen_values = true)]
    pub length: Option<String>,
    /// Nondimensional tension T~0 = T0/(mbar Lf Omega^2) (instead of the dimensional mission).
    #[arg(
        long,
        value_name = "X",
        allow_hyphen_values = true,
        help_heading = "Mission (nondimensional)"
    )]
    pub nd_tension: Option<f64>,
    /// Nondimensional initial speed L~'0 = L'0/(Omega Lf).
    #[arg(
        long,
        value_name = "X",
        allow_hyphen_values = true,
        help_heading = "Mission (nondimensional)"
    )]
    pub nd_speed: Option<f64>,
    /// Read the mission from a TOML file (flags override its fields).
    #[arg(long, value_name = "FILE.toml")]
    #[serde(skip)]
    pub mission: Option<PathBuf>,
    /// Physical constants: earth (modern: GM=3.986004418e14, R=6378.137 km) or mantri2007
    /// (what the dissertation computed with: GM=3.98654e14 m^3/s^2, implied by its eq. 2.11, Re=6378 km).
    #[arg(long, value_parser = crate::args::choices::OneOf(crate::args::choices::CONSTANTS), value_name = "SET")]
    pub constants: Option<String>,
    #[command(flatten)]
    #[serde(skip)]
    pub deployer: DeployerArgs,
}

/// Deployer tension-law flags (serialised by their names onto the library's field table).
#[derive(clap::Args, Debug, Clone, Default, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
#[command(next_help_heading = "Deployer tension law")]
pub struct DeployerArgs {
    /// Tension law: constant (T = T0, default), quadratic (T = T0 + k L'^2), feedback
    /// (T = mbar Omega^2 [a (L - Lc) + b L'/Omega + c L] in [t-min, t-max]) or prescribed
    /// (deploy only: L follows --rate, --exp-c or --length-table; T is computed).
    #[arg(long, value_parser = crate::args::choices::OneOf(crate::args::choices::LAW), value_name = "LAW")]
    pub law: Option<String>,
    /// Quadratic friction coefficient k in N·s²/m² (law quadratic), e.g. 0.003.
    #[arg(long = "friction-k", value_name = "K", allow_hyphen_values = true)]
    pub friction_k: Option<String>,
    /// Feedback gain a on L - Lc [default: 1].
    #[arg(long, value_name = "X", allow_hyphen_values = true)]
    pub feedback_a: Option<f64>,
    /// Feedback gain b on L'/Omega [default: 3].
    #[arg(long, value_name = "X", allow_hyphen_values = true)]
    pub feedback_b: Option<f64>,
    /// Feedback gain c on L [default: 3, the gravity-gradient balance at Lc].
    #[arg(long, value_name = "X", allow_hyphen_values = true)]
    pub feedback_c: Option<f64>,
    /// Commanded length Lc of the feedback law, e.g. 20km [default: Lf].
    #[arg(long, value_name = "LENGTH", allow_hyphen_values = true)]
    pub feedback_lc: Option<String>,
    /// Smallest tension of the feedback law (>= 0: a brake cannot push), e.g. 5mN [default: 0].
    #[arg(long, value_name = "FORCE", allow_hyphen_values = true)]
    pub t_min: Option<String>,
    /// Largest tension of the feedback law, e.g. 4N (required for law feedback).
    #[arg(long, value_name = "FORCE", allow_hyphen_values = true)]
    pub t_max: Option<String>,
    /// length_reached: |L - Lc| within this fraction of Lc [default: 0.01].
    #[arg(long, value_name = "FRACTION", allow_hyphen_values = true)]
    pub reach_tol: Option<f64>,
    /// length_reached: |L'| below this speed, e.g. 0.02m/s [default: 1e-3 Omega Lf].
    #[arg(long, value_name = "SPEED", allow_hyphen_values = true)]
    pub reach_speed: Option<String>,
    /// Orbits integrated after length_reached to measure the residual libration [default: 1].
    #[arg(long, value_name = "ORBITS", allow_hyphen_values = true)]
    pub settle_orbits: Option<f64>,
    /// Prescribed law: constant deployment rate L', e.g. 2m/s (0 = fixed length).
    #[arg(long, value_name = "SPEED", allow_hyphen_values = true)]
    pub rate: Option<String>,
    /// Prescribed law: exponential deployment L' = c Omega L with this c (nondimensional).
    #[arg(long, value_name = "C", allow_hyphen_values = true)]
    pub exp_c: Option<f64>,
    /// Prescribed law: piecewise-linear length table, CSV with columns t_s,length_m (or
    /// t_nd,length_frac).
    #[arg(long, value_name = "FILE.csv")]
    pub length_table: Option<PathBuf>,
    /// Prescribed law (rate, exp-c): length at t = 0, e.g. 20m [default: eps Lf].
    #[arg(long, value_name = "LENGTH", allow_hyphen_values = true)]
    pub start_length: Option<String>,
    /// Reference law: duration tf of the reference length profile (it reaches --feedback-lc at tf),
    /// e.g. 112min.
    #[arg(long, value_name = "TIME", allow_hyphen_values = true)]
    pub reference_duration: Option<String>,
    /// Reference law: shape exponent m of the reference rate, in [1, 20] [default: 4].
    #[arg(long, value_name = "M", allow_hyphen_values = true)]
    pub reference_shape: Option<f64>,
    /// Reference law: the reference's rate at t = 0, e.g. 2m/s [default: --speed].
    #[arg(long, value_name = "SPEED", allow_hyphen_values = true)]
    pub reference_speed: Option<String>,
    /// Barberpole law: brake turns n of the tether round the post, e.g. 0.8.
    #[arg(long, value_name = "N", allow_hyphen_values = true)]
    pub turns: Option<f64>,
    /// Barberpole law: friction coefficient mu of the tether on the post [default: 0.2].
    #[arg(long, value_name = "MU", allow_hyphen_values = true)]
    pub wrap_friction: Option<f64>,
    /// Brake at L' = 0 (friction laws): locking (the dissertation's rule: the deployment ends,
    /// default) or stick-slip (held while the tension the gravity gradient demands stays below
    /// --static-friction, sliding out again beyond it).
    #[arg(long, value_parser = crate::args::choices::OneOf(crate::args::choices::BRAKE), value_name = "BRAKE")]
    pub brake: Option<String>,
    /// Static friction of the stick-slip brake, e.g. 75mN (>= T0) [default: T0].
    #[arg(long, value_name = "FORCE", allow_hyphen_values = true)]
    pub static_friction: Option<String>,
    /// Static friction of the stick-slip brake, nondimensional T~s = Ts/(mbar Lf Omega^2) (>= T~0).
    #[arg(long, value_name = "X", allow_hyphen_values = true)]
    pub nd_static_friction: Option<f64>,
}

impl MissionArgs {
    /// The flags as a library mission input (without the file): each flag is the table's field
    /// of its name ([`tetherdyn_analysis::fields::FIELDS`]).
    pub fn flags(&self) -> Result<MissionInput> {
        let mut m = MissionInput::default();
        m.set_fields(values_of(self)?, Dialect::Cli)?;
        m.set_fields(values_of(&self.deployer)?, Dialect::Cli)?;
        Ok(m)
    }

    /// The flags over the mission file, and the file's deprecation note.
    #[allow(dead_code)] // no command left on this path (the merger removes it once none is)
    pub fn input(&self) -> Result<(MissionInput, Option<String>)> {
        self.input_with(|_| {})
    }

    /// [`MissionArgs::input`] with more flags (`extra` fills them into the flag-only input before
    /// it is laid over the file: the flexible model's flags, `deploy`'s `--theta`, `--phi`).
    pub fn input_with(
        &self,
        extra: impl FnOnce(&mut MissionInput),
    ) -> Result<(MissionInput, Option<String>)> {
        let mut flags = self.flags()?;
        extra(&mut flags);
        match &self.mission {
            Some(p) => {
                let f = MissionInput::from_file(p)?;
                Ok((flags.over(f.input), f.note))
            }
            None => Ok((flags, None)),
        }
    }

    /// Resolves flags (and file) into a mission; missing everything gives the default mission.
    /// Refuses the prescribed law, which only `deploy` runs (see [`MissionArgs::resolve_input_for_deploy`]).
    #[allow(dead_code)] // no command left on this path (the merger removes it once none is)
    pub fn resolve(&self) -> Result<Resolved> {
        let (i, note) = self.input()?;
        let r = i.resolve_sweepable()?;
        // The deprecation note only once the mission is accepted (never before an error line).
        if let Some(note) = note {
            errln!("{note}")?;
        }
        Ok(r)
    }
}

#[cfg(test)]
mod tests {
    use crate::args::flexible::FlexArgs;
    use clap::{Args, CommandFactory};
    use tetherdyn_analysis::fields::{Group, FIELDS};

    /// The clap ids of an argument group (the flags' names in snake_case).
    fn ids<A: Args>() -> Vec<String> {
        A::augment_args(clap::Command::new("x"))
            .get_arguments()
            .map(|a| a.get_id().to_string())
            .collect()
    }

    /// The flags of the mission groups that are no mission field: the file (`--mission`) and the
    /// flexible model's integrator (a numerics flag, like `--method`).
    const NOT_FIELDS: [&str; 2] = ["mission", "integrator"];

    /// Every field of the library's table has a flag of its name in each command that takes its
    /// group, and every mission, deployer-law and flexible flag is a field of the table.
    #[test]
    fn every_field_is_a_flag_and_every_flag_a_field() {
        let all = [
            Group::Mission,
            Group::DeployerLaw,
            Group::Brake,
            Group::Model,
            Group::EndMasses,
            Group::FlexibleTether,
            Group::FlexibleOrbit,
            Group::FlexibleRun,
            Group::FlexibleLimit,
            Group::InitialPosition,
        ];
        // (command, the groups it takes whole, the groups it takes some fields of).
        let commands: [(&str, &[Group], &[Group]); 6] = [
            ("deploy", &all, &[]),
            ("map", &all[..9], &[]),
            ("study", &all[..9], &[]),
            ("design", &all[..3], &[]),
            // identify designs T0, mbar and L'0: of the mission it takes h, Lf and the constants.
            ("identify", &all[1..3], &all[..1]),
            // The grid's law and brake are its own flags over (T~0, L~'0).
            ("grid", &[], &all[2..3]),
        ];
        let mut group_ids = ids::<super::MissionArgs>();
        group_ids.extend(ids::<FlexArgs>());
        group_ids.retain(|id| !NOT_FIELDS.contains(&id.as_str()));
        for id in &group_ids {
            let f = FIELDS.iter().find(|f| f.python_name() == *id);
            assert!(f.is_some_and(|f| f.cli), "flag --{id} is no field of the table");
        }
        let cli = crate::Cli::command();
        for (name, groups, some) in commands {
            let sub = cli.find_subcommand(name).expect(name);
            for f in FIELDS.iter().filter(|f| f.cli && groups.contains(&f.group)) {
                let arg = sub.get_arguments().find(|a| a.get_long() == Some(f.name));
                assert!(arg.is_some(), "{name}: no flag --{}", f.name);
                assert_eq!(
                    arg.unwrap().get_id().as_str(),
                    f.python_name(),
                    "{name}: --{}",
                    f.name
                );
            }
            for a in sub.get_arguments() {
                let id = a.get_id().as_str();
                let Some(f) = FIELDS.iter().find(|f| f.python_name() == id) else {
                    assert!(!group_ids.iter().any(|g| g == id), "{name}: --{id}");
                    continue;
                };
                let own = groups.contains(&f.group) || some.contains(&f.group);
                assert!(own, "{name}: --{id} is a field of group {:?}", f.group);
            }
        }
    }

    /// The flags map onto the library's input as the table converts them.
    #[test]
    fn flags_are_the_tables_fields() {
        let args = super::MissionArgs {
            tension: Some("50mN".into()),
            nd_speed: Some(f64::NAN),
            deployer: super::DeployerArgs {
                friction_k: Some("0.003".into()),
                exp_c: Some(0.3),
                length_table: Some("t.csv".into()),
                ..Default::default()
            },
            ..Default::default()
        };
        let m = args.flags().unwrap();
        assert_eq!(m.tension.as_deref(), Some("50mN"));
        assert!(m.nd_speed.is_some_and(f64::is_nan));
        assert_eq!(m.friction_k.as_deref(), Some("0.003"));
        assert_eq!(m.exp_c, Some(0.3));
        assert_eq!(m.length_table, Some("t.csv".into()));
        let flex = FlexArgs {
            segments: Some(12),
            j2: Some(true),
            inclination: Some(34.9),
            integrator: Some("implicit".into()),
            ..Default::default()
        };
        let mut m = tetherdyn_analysis::mission::MissionInput::default();
        flex.fill(&mut m);
        assert_eq!(
            (m.flex.segments, m.flex.j2, m.flex.inclination),
            (Some(12), Some(true), Some(34.9))
        );
    }
}
