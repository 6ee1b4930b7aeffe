//! The option fields of the short-tether commands, in the style of the mission's table
//! ([`super::FIELDS`]): the integrator's options (group [`Group::Numerics`]), the grid of
//! initial positions ([`Group::IpGrid`]) and the (T~0, L~'0) grid of `grid` ([`Group::Grid`]),
//! each with its name, kind, unit, range, default, help and group. The CLI's flags, the server's
//! JSON fields and Python's keywords are these names; [`OptionInput`] is generated from the same
//! list, and the one conversion of each group is [`options_from`] ([`SweepOptions`]),
//! [`ip_grid_from`] ([`IpGrid`]) and [`grid_spec_from`] ([`GridSpec`], with the grid's brake
//! rule), with the CLI's one-line messages.

use super::choices;
use super::table::{f, Field, Group, Kind, FIELDS, GRID, SWEEPS};
use super::value::{Dialect, FromValue, Value};
use crate::error::input;
use crate::short::grid::GridSpec;
use crate::short::ip::{IpGrid, SweepOptions};
use crate::short::sweep::Numerics;
use crate::InputError;
use tetherdyn_models::short::Brake;

/// The option field of `group` named `name` (not in a mission file; a JSON field).
const fn o(name: &'static str, group: Group) -> Field {
    f(name, group).no_toml().json()
}

/// Generates [`OPTIONS`] and [`OptionInput`] from one list: each entry is a field's help (its
/// doc comment), its member with its type, and its table entry.
macro_rules! option_fields {
    ( $( #[doc = $h:literal] $id:ident : $ty:ty = $f:expr; )* ) => {
        /// Every option field, in the order front ends list them.
        pub static OPTIONS: &[Field] = &[ $( $f.help($h), )* ];

        /// The struct members of [`OPTIONS`], in its order (checked against the names).
        #[cfg(test)]
        const MEMBERS: &[&str] = &[$(stringify!($id),)*];

        /// The option fields as the user gives them, every one optional (not given: the
        /// library's default), with the grid's brake fields of the mission's table (`brake`,
        /// `nd-static-friction`). Set them by name with [`OptionInput::set_fields`].
        #[derive(Debug, Clone, Default, PartialEq)]
        pub struct OptionInput {
            $( #[doc = $h] pub $id: Option<$ty>, )*
            /// The grid's brake at L' = 0 (the mission table's field `brake`).
            pub brake: Option<String>,
            /// The grid's static friction T~s (the mission table's field `nd-static-friction`).
            pub nd_static_friction: Option<f64>,
        }

        impl OptionInput {
            /// Sets field `OPTIONS[index]` from `v`, converted by its kind.
            #[allow(unused_assignments)]
            fn set_index(&mut self, index: usize, v: &Value, d: Dialect) -> Result<(), InputError> {
                let f = &OPTIONS[index];
                let mut i = 0usize;
                $( if i == index { self.$id = Some(<$ty as FromValue>::from_value(v, f, d)?); return Ok(()); } i += 1; )*
                unreachable!("OPTIONS has {i} fields")
            }
        }
    };
}

option_fields! {
    /// Equations: cartesian (orbital frame) or spherical (the dissertation's eqs. 2.7-2.9).
    formulation: String = o("formulation", Group::Numerics).kind(Kind::Choice(choices::FORMULATION)).default("cartesian");
    /// Scalar integrator for the spherical form and single runs: dopri5 (ode45's method) or dop853.
    method: String = o("method", Group::Numerics).kind(Kind::Choice(choices::METHOD)).default("dopri5");
    /// Relative tolerance.
    rtol: f64 = o("rtol", Group::Numerics).num().range("(0, 1)").default("1e-8");
    /// Absolute tolerance.
    atol: f64 = o("atol", Group::Numerics).num().range("> 0").default("1e-10");
    /// Initial length L(0)/Lf.
    eps: f64 = o("eps", Group::Numerics).num().range("(0, 1)").default("1e-6");
    /// Time limit in nondimensional time t~ = Omega t.
    time_limit: f64 = o("time-limit", Group::Numerics).num().range("(0, 1e6]").default("100");
    /// Worker threads (default: all cores); results do not depend on it.
    threads: u64 = o("threads", Group::Numerics).kind(Kind::Count).range("[1, 1024]").default("all cores")
        .commands(SWEEPS).refused_by_server("the server's thread count is set by `tetherdyn serve --threads`");
    /// Write the results even when some IPs' integration failed (counted as failed).
    keep_going: bool = o("keep-going", Group::Numerics).kind(Kind::Bool).default("false").commands(SWEEPS);
    /// Step of theta0 and phi0 in degrees.
    ip_step: f64 = o("ip-step", Group::IpGrid).kind(Kind::Angle).unit("deg").range("(0, 180]").default("5");
    /// theta0 range in degrees as MIN,MAX.
    theta_range: String = o("theta-range", Group::IpGrid).unit("deg").range("[-90, 90]").default("-90,90");
    /// phi0 range in degrees as MIN,MAX.
    phi_range: String = o("phi-range", Group::IpGrid).unit("deg").range("[-90, 90]").default("-90,90");
    /// T~0 = T0/(mbar Lf Omega^2) range (rows) as MIN,MAX.
    nd_tension_range: String = o("nd-tension-range", Group::Grid).range("(0, 1e6]").default("0.1,220");
    /// L~'0 = L'0/(Omega Lf) range (columns) as MIN,MAX.
    nd_speed_range: String = o("nd-speed-range", Group::Grid).range("(0, 1e6]").default("0.2,22");
    /// Points on both axes.
    points: u64 = o("points", Group::Grid).kind(Kind::Count).default("30");
    /// Points on the T~0 axis (overrides points).
    tension_points: u64 = o("tension-points", Group::Grid).kind(Kind::Count).default("points");
    /// Points on the L~'0 axis (overrides points).
    speed_points: u64 = o("speed-points", Group::Grid).kind(Kind::Count).default("points");
    /// Logarithmic spacing on both axes.
    log: bool = o("log", Group::Grid).kind(Kind::Bool).default("false");
    /// Logarithmic spacing of T~0 only.
    log_tension: bool = o("log-tension", Group::Grid).kind(Kind::Bool).default("false");
    /// Logarithmic spacing of L~'0 only.
    log_speed: bool = o("log-speed", Group::Grid).kind(Kind::Bool).default("false");
    /// Quadratic law T~ = T~0 + k~ L~'^2 with this k~ = k Lf/mbar at every grid point.
    friction_k_nd: f64 = o("friction-k-nd", Group::Grid).num().range("[0, 1e6]").default("constant friction")
        .commands(GRID);
}

/// The option field named `name`.
pub fn option(name: &str) -> Option<&'static Field> {
    OPTIONS.iter().find(|f| f.name == name)
}

/// The grid's fields of the mission's table (its brake).
const GRID_BRAKE: [&str; 2] = ["brake", "nd-static-friction"];

impl OptionInput {
    /// Sets the fields `(name, value)` in order: the names of [`OPTIONS`] ([`Dialect::Python`]:
    /// in snake_case) and the grid's `brake` and `nd-static-friction`; an unknown one is
    /// `options: unknown field 'x' (allowed: ...)`.
    pub fn set_fields<K: AsRef<str>>(
        &mut self,
        fields: impl IntoIterator<Item = (K, Value)>,
        d: Dialect,
    ) -> Result<(), InputError> {
        for (key, v) in fields {
            let name = match d {
                Dialect::Python => key.as_ref().replace('_', "-"),
                _ => key.as_ref().to_string(),
            };
            if let Some(i) = OPTIONS.iter().position(|f| f.name == name) {
                self.set_index(i, &v, d)?;
            } else if let Some(f) = GRID_BRAKE
                .contains(&name.as_str())
                .then(|| FIELDS.iter().find(|f| f.name == name))
                .flatten()
            {
                if name == "brake" {
                    self.brake = Some(String::from_value(&v, f, d)?);
                } else {
                    self.nd_static_friction = Some(f64::from_value(&v, f, d)?);
                }
            } else {
                let allowed: Vec<&str> = OPTIONS.iter().map(|f| f.name).chain(GRID_BRAKE).collect();
                crate::error::bail_input!(
                    "options: unknown field '{}' (allowed: {})",
                    key.as_ref(),
                    allowed.join(", ")
                );
            }
        }
        Ok(())
    }

    /// The input from a front end's fields ([`OptionInput::set_fields`]).
    pub fn from_fields<K: AsRef<str>>(
        fields: impl IntoIterator<Item = (K, Value)>,
        d: Dialect,
    ) -> Result<OptionInput, InputError> {
        let mut o = OptionInput::default();
        o.set_fields(fields, d)?;
        Ok(o)
    }

    /// The validated sweep options (the brake is the mission's: locking here).
    pub fn options(&self) -> Result<SweepOptions, InputError> {
        let mut o = SweepOptions::default();
        if let Some(f) = &self.formulation {
            o.set_formulation(f)?;
        }
        if let Some(m) = &self.method {
            o.set_method(m)?;
        }
        o.rtol = self.rtol.unwrap_or(o.rtol);
        o.atol = self.atol.unwrap_or(o.atol);
        o.eps = self.eps.unwrap_or(o.eps);
        o.t_max = self.time_limit.unwrap_or(o.t_max);
        o.validate().map_err(|e| input(e.to_string()))?;
        Ok(o)
    }

    /// The numerics group as the command layer's [`Numerics`] (`deploy` and `map`; validated
    /// there), with the flexible model's `integrator` (not an option field: the flexible
    /// model's flag).
    pub fn numerics(&self, integrator: Option<String>) -> Numerics {
        Numerics {
            formulation: self.formulation.clone(),
            method: self.method.clone(),
            rtol: self.rtol,
            atol: self.atol,
            eps: self.eps,
            time_limit: self.time_limit,
            integrator,
        }
    }

    /// The worker-thread count, if given, checked (`threads: must be in [1, 1024], got 0`).
    pub fn threads(&self) -> Result<Option<usize>, InputError> {
        match self.threads {
            Some(n) if n == 0 || n > 1024 => Err(input(format!("threads: must be in [1, 1024], got {n}"))),
            n => Ok(n.map(|n| n as usize)),
        }
    }

    /// Whether failed integrations are written rather than refused.
    pub fn keep_going(&self) -> bool {
        self.keep_going.unwrap_or(false)
    }

    /// The validated grid of initial positions.
    pub fn ip_grid(&self) -> Result<IpGrid, InputError> {
        let mut g = IpGrid::default();
        g.step_deg = self.ip_step.unwrap_or(g.step_deg);
        if let Some(r) = &self.theta_range {
            (g.theta_min_deg, g.theta_max_deg) = angle_pair("theta-range", r)?;
        }
        if let Some(r) = &self.phi_range {
            (g.phi_min_deg, g.phi_max_deg) = angle_pair("phi-range", r)?;
        }
        g.validate().map_err(|e| input(e.to_string()))?;
        Ok(g)
    }

    /// The validated grid spec: its axes, law, IPs, options and brake.
    pub fn grid_spec(&self) -> Result<GridSpec, InputError> {
        let mut s = GridSpec::default();
        if let Some(r) = &self.nd_tension_range {
            (s.nd_tension.min, s.nd_tension.max) = pair("nd-tension-range", r)?;
        }
        if let Some(r) = &self.nd_speed_range {
            (s.nd_speed.min, s.nd_speed.max) = pair("nd-speed-range", r)?;
        }
        let count = |n: u64| usize::try_from(n).unwrap_or(usize::MAX);
        if let Some(n) = self.points {
            s.nd_tension.points = count(n);
            s.nd_speed.points = count(n);
        }
        if let Some(n) = self.tension_points {
            s.nd_tension.points = count(n);
        }
        if let Some(n) = self.speed_points {
            s.nd_speed.points = count(n);
        }
        let on = |b: Option<bool>| b.unwrap_or(false);
        s.nd_tension.log = on(self.log) || on(self.log_tension);
        s.nd_speed.log = on(self.log) || on(self.log_speed);
        s.nd_k = self.friction_k_nd;
        s.ip_grid = self.ip_grid()?;
        s.options = self.options()?;
        s.options.brake = self.grid_brake(s.nd_tension.max)?;
        s.validate().map_err(|e| input(e.to_string()))?;
        Ok(s)
    }

    /// The grid's brake rule: `nd-static-friction` only with the stick-slip brake, at least the
    /// largest T~0 (`largest`).
    fn grid_brake(&self, largest: f64) -> Result<Brake, InputError> {
        match self.brake.as_deref().unwrap_or("locking") {
            "locking" => match self.nd_static_friction {
                Some(_) => Err(input(
                    "nd-static-friction: only used by brake stick-slip (the brake is locking)",
                )),
                None => Ok(Brake::Locking),
            },
            "stick-slip" => {
                if let Some(v) = self.nd_static_friction {
                    if !(v.is_finite() && v >= largest && v <= 1e6) {
                        return Err(input(format!(
                            "nd-static-friction: must be in [the largest T~0 = {largest}, 1e6] (static friction is at least the sliding friction), got {v}"
                        )));
                    }
                }
                Ok(Brake::StickSlip {
                    nd_static_friction: self.nd_static_friction,
                })
            }
            other => Err(input(format!(
                "brake: unknown brake '{other}' (allowed: {})",
                choices::BRAKE.join(", ")
            ))),
        }
    }
}

/// The validated sweep options from a front end's numerics fields ([`OptionInput::options`]).
pub fn options_from<K: AsRef<str>>(
    fields: impl IntoIterator<Item = (K, Value)>,
    d: Dialect,
) -> Result<SweepOptions, InputError> {
    OptionInput::from_fields(fields, d)?.options()
}

/// The validated IP grid from a front end's IP fields ([`OptionInput::ip_grid`]).
pub fn ip_grid_from<K: AsRef<str>>(
    fields: impl IntoIterator<Item = (K, Value)>,
    d: Dialect,
) -> Result<IpGrid, InputError> {
    OptionInput::from_fields(fields, d)?.ip_grid()
}

/// The validated grid spec from a front end's grid, brake, IP and numerics fields
/// ([`OptionInput::grid_spec`]).
pub fn grid_spec_from<K: AsRef<str>>(
    fields: impl IntoIterator<Item = (K, Value)>,
    d: Dialect,
) -> Result<GridSpec, InputError> {
    OptionInput::from_fields(fields, d)?.grid_spec()
}

/// Parses `A,B` into two angles in degrees, each a bare number or with `deg`/`°`.
pub fn angle_pair(field: &str, s: &str) -> Result<(f64, f64), InputError> {
    let parts: Vec<&str> = s.split(',').map(str::trim).collect();
    if parts.len() != 2 {
        return Err(input(format!("{field}: expected MIN,MAX, got '{s}'")));
    }
    let one = |t: &str| crate::units::angle_deg(t).map_err(|e| input(format!("{field}: {e}")));
    Ok((one(parts[0])?, one(parts[1])?))
}

/// Parses `A,B` into two finite numbers.
pub fn pair(field: &str, s: &str) -> Result<(f64, f64), InputError> {
    let parts: Vec<&str> = s.split(',').map(str::trim).collect();
    if parts.len() != 2 {
        return Err(input(format!("{field}: expected MIN,MAX, got '{s}'")));
    }
    let num = |t: &str| {
        t.parse::<f64>()
            .map_err(|_| input(format!("{field}: '{t}' is not a number")))
    };
    let (a, b) = (num(parts[0])?, num(parts[1])?);
    if !(a.is_finite() && b.is_finite()) {
        return Err(input(format!("{field}: values must be finite")));
    }
    Ok((a, b))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_are_unique_and_members_their_snake_case() {
        assert_eq!(MEMBERS.len(), OPTIONS.len());
        for (f, m) in OPTIONS.iter().zip(MEMBERS) {
            assert_eq!(f.python_name(), *m, "{}", f.name);
            assert!(!f.help.is_empty() && !f.in_file(), "{}", f.name);
            assert!(FIELDS.iter().chain(OPTIONS).filter(|g| g.name == f.name).count() == 1);
        }
    }

    #[test]
    fn the_conversions_give_the_defaults_and_the_messages() {
        let none: [(&str, Value); 0] = [];
        assert_eq!(
            options_from(none.clone(), Dialect::Cli).unwrap(),
            SweepOptions::default()
        );
        assert_eq!(
            ip_grid_from(none.clone(), Dialect::Cli).unwrap(),
            IpGrid::default()
        );
        assert_eq!(grid_spec_from(none, Dialect::Cli).unwrap(), GridSpec::default());
        let err = |k: &str, v: Value, d| grid_spec_from([(k, v)], d).unwrap_err().to_string();
        assert_eq!(
            err("theta-range", Value::Text("1".into()), Dialect::Cli),
            "theta-range: expected MIN,MAX, got '1'"
        );
        assert_eq!(
            err("nd_tension_range", Value::Text("a,2".into()), Dialect::Python),
            "nd-tension-range: 'a' is not a number"
        );
        assert_eq!(
            err("nd-static-friction", Value::Float(3.0), Dialect::Json),
            "nd-static-friction: only used by brake stick-slip (the brake is locking)"
        );
        assert_eq!(
            err("rtol", Value::Text("x".into()), Dialect::Json),
            "rtol: expected a number, got a string"
        );
        assert_eq!(
            err("log", Value::Int(1), Dialect::Json),
            "log: expected true or false, got a number"
        );
        assert!(err("bogus", Value::Int(1), Dialect::Json).starts_with("options: unknown field 'bogus'"));
        let s = grid_spec_from(
            [
                ("points", Value::Int(3)),
                ("log-speed", Value::Bool(true)),
                ("ip-step", Value::Text("30deg".into())),
            ],
            Dialect::Json,
        )
        .unwrap();
        assert_eq!(
            (s.nd_tension.points, s.nd_speed.log, s.ip_grid.step_deg),
            (3, true, 30.0)
        );
    }
}
