//! Parametric studies over long-tether cases.

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use super::*;

/// A parametric study: the Cartesian product of the lists, each case otherwise `base`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Study {
    /// Everything not swept.
    pub base: Case,
    /// m~ values.
    pub mass_ratios: Vec<f64>,
    /// L'0 values, m/s.
    pub speeds_m_s: Vec<f64>,
    /// Eccentricities.
    pub eccentricities: Vec<f64>,
    /// Starting altitudes, m.
    pub altitudes_m: Vec<f64>,
    /// theta(0) values, rad.
    pub thetas_rad: Vec<f64>,
    /// Samples kept per case's trace.
    pub trace_samples: usize,
}

impl Default for Study {
    fn default() -> Self {
        let base = Case::default();
        Study {
            mass_ratios: vec![-0.8, -0.4, 0.0, 0.4, 0.8],
            speeds_m_s: vec![1.0, 5.0, 10.0, 25.0],
            eccentricities: vec![base.eccentricity],
            altitudes_m: vec![base.altitude_m],
            thetas_rad: vec![base.theta0_rad],
            trace_samples: 8000,
            base,
        }
    }
}

/// One case of a study and its result.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StudyRow {
    /// Position in the product (mass ratio slowest, then speed, e, altitude, theta).
    pub index: usize,
    /// The case run.
    #[serde(skip)]
    pub case: Case,
    /// Its result (trace in `samples`, at most `trace_samples`).
    pub result: RunResult,
}

impl Study {
    /// Every case, in index order.
    pub fn cases(&self) -> Vec<Case> {
        let mut out = Vec::new();
        for &m in &self.mass_ratios {
            for &v in &self.speeds_m_s {
                for &e in &self.eccentricities {
                    for &h in &self.altitudes_m {
                        for &th in &self.thetas_rad {
                            let mut c = Case {
                                mass_ratio: m,
                                speed_m_s: v,
                                eccentricity: e,
                                altitude_m: h,
                                theta0_rad: th,
                                samples: self.trace_samples,
                                ..self.base.clone()
                            };
                            c.samples = trace_samples_for(&c, self.trace_samples);
                            out.push(c);
                        }
                    }
                }
            }
        }
        out
    }

    /// Validates every case (error names the first bad one).
    pub fn validate(&self) -> Result<(), CaseError> {
        need(!self.mass_ratios.is_empty(), || {
            "mass-ratios: at least one value".into()
        })?;
        need(!self.speeds_m_s.is_empty(), || {
            "speeds: at least one value".into()
        })?;
        need(!self.eccentricities.is_empty(), || {
            "eccentricities: at least one value".into()
        })?;
        need(!self.altitudes_m.is_empty(), || {
            "altitudes: at least one value".into()
        })?;
        need(!self.thetas_rad.is_empty(), || {
            "thetas: at least one value".into()
        })?;
        let n = self.mass_ratios.len()
            * self.speeds_m_s.len()
            * self.eccentricities.len()
            * self.altitudes_m.len()
            * self.thetas_rad.len();
        need(n <= 100_000, || format!("study: {n} cases, at most 100 000"))?;
        for c in self.cases() {
            c.validate()?;
        }
        Ok(())
    }
}

/// Most samples a study case keeps when its orbit is eccentric (see [`trace_samples_for`]).
pub const MAX_TRACE_SAMPLES: usize = 120_000;

/// Samples kept for one study case: `base`, or for an eccentric orbit (where R oscillates once
/// per orbit) at least 100 per initial orbit over the run's span, so that R(L) does not alias,
/// up to [`MAX_TRACE_SAMPLES`]. Only the samples up to the run's end are stored.
pub fn trace_samples_for(c: &Case, base: usize) -> usize {
    if c.eccentricity.is_nan() || c.eccentricity <= 0.0 {
        return base;
    }
    let r0 = c.initial_radius_m();
    let period = std::f64::consts::TAU * (r0 * r0 * r0 / c.body.gm_m3_s2).sqrt();
    let span = c
        .duration_s
        .unwrap_or((c.final_length_m - c.initial_length_m) / c.speed_m_s);
    let want = (100.0 * span / period).ceil();
    if want.is_finite() {
        (want as usize).clamp(base, MAX_TRACE_SAMPLES.max(base))
    } else {
        base
    }
}

/// Runs every case in parallel (rayon); rows in index order whatever the thread count.
pub fn run_study(study: &Study) -> Result<Vec<StudyRow>, CaseError> {
    let never = std::sync::atomic::AtomicBool::new(false);
    Ok(run_study_until(study, &never)?.expect("never stopped"))
}

/// [`run_study`] that looks at `stop` before each case (and inside each run between its
/// segments) and gives up (`Ok(None)`) once it is set.
pub fn run_study_until(
    study: &Study,
    stop: &std::sync::atomic::AtomicBool,
) -> Result<Option<Vec<StudyRow>>, CaseError> {
    use std::sync::atomic::Ordering;
    study.validate()?;
    let rows: Vec<Option<StudyRow>> = study
        .cases()
        .into_par_iter()
        .enumerate()
        .map(|(index, case)| {
            if stop.load(Ordering::SeqCst) {
                return Ok(None);
            }
            Ok(run_case_until(&case, stop)?.map(|result| StudyRow { index, case, result }))
        })
        .collect::<Result<_, CaseError>>()?;
    Ok(rows.into_iter().collect())
}

/// The failure policy of a study: the first case whose integration failed is an error
/// ([`crate::ErrorKind::Integration`]) naming the case ([`integration_failure`]).
pub fn check_study_integration(rows: &[StudyRow]) -> Result<(), crate::Error> {
    for r in rows {
        if let Some(m) = integration_failure(&r.result) {
            return Err(crate::Error::integration(format!(
                "case {} (m~ = {}, L'0 = {} m/s, e = {}, h0 = {} km, theta0 = {} deg): {m}",
                r.index,
                r.case.mass_ratio,
                r.case.speed_m_s,
                r.case.eccentricity,
                r.case.altitude_m / 1e3,
                r.case.theta0_rad.to_degrees()
            )));
        }
    }
    Ok(())
}

/// The keys of a long-tether study's case file besides the case's own: the lists and the model.
pub const STUDY_FILE_KEYS: [&str; 6] = [
    "mass-ratios",
    "speeds",
    "eccentricities",
    "altitudes",
    "thetas",
    "model",
];

/// A long-tether study as the user gives it (the CLI's flags, the Python keywords): the base case,
/// the model and the lists, each list a comma-separated text (`"1m/s,5m/s"`); a case file
/// ([`StudyInput::read_file`]) fills what is not given.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct StudyInput {
    /// The base case (each field over the file's).
    pub case: CaseInput,
    /// Model: massless (default) or bead.
    pub model: Option<String>,
    /// Mass ratios m~.
    pub mass_ratios: Option<String>,
    /// Deployment rates L'0 (quantities).
    pub speeds: Option<String>,
    /// Eccentricities of C's initial orbit.
    pub eccentricities: Option<String>,
    /// Starting altitudes (quantities).
    pub altitudes: Option<String>,
    /// Initial angles theta(0), degrees.
    pub thetas: Option<String>,
}

impl StudyInput {
    /// Reads a study's case file: the case keys and [`STUDY_FILE_KEYS`] (read by
    /// [`StudyInput::study`] from the table).
    pub fn read_file(path: &std::path::Path) -> Result<CaseFile, crate::InputError> {
        CaseFile::read(path, &STUDY_FILE_KEYS)
    }

    /// The study of these fields over `file`'s, not yet validated as a whole ([`Study::validate`]):
    /// the base case, the model, then each list (the study's defaults where neither gives one).
    pub fn study(&self, file: Option<&CaseFile>) -> Result<Study, crate::InputError> {
        use crate::error::input;
        use crate::fields::{number, quantity};
        use crate::units::Dim;
        let get = |k: &str| file.and_then(|f| f.table.get(k));
        let file_case = file.map(|f| f.input.clone()).unwrap_or_default();
        let mut base = self.case.clone().over(file_case).case()?;
        let model_name = match (&self.model, get("model")) {
            (Some(m), _) => Some(m.clone()),
            (None, Some(toml::Value::String(s))) => Some(s.clone()),
            (None, Some(_)) => return Err(input("model: must be a string (massless, bead)")),
            (None, None) => None,
        };
        base.model = match model_name.as_deref().unwrap_or("massless") {
            "massless" => ModelKind::Massless,
            "bead" => ModelKind::Bead,
            other => {
                return Err(input(format!(
                    "model: unknown '{other}' (allowed: massless, bead)"
                )))
            }
        };
        let mut study = Study {
            base: base.clone(),
            ..Study::default()
        };
        study.eccentricities = vec![base.eccentricity];
        study.altitudes_m = vec![base.altitude_m];
        study.thetas_rad = vec![base.theta0_rad];
        if let Some(v) = study_list("mass-ratios", &self.mass_ratios, get("mass-ratios"), number)? {
            study.mass_ratios = v;
        }
        let speed = |f: &str, t: &Option<String>| quantity(f, t, Dim::Speed);
        if let Some(v) = study_list("speeds", &self.speeds, get("speeds"), speed)? {
            study.speeds_m_s = v;
        }
        if let Some(v) = study_list(
            "eccentricities",
            &self.eccentricities,
            get("eccentricities"),
            number,
        )? {
            study.eccentricities = v;
        }
        let alt = |f: &str, t: &Option<String>| quantity(f, t, Dim::Length);
        if let Some(v) = study_list("altitudes", &self.altitudes, get("altitudes"), alt)? {
            study.altitudes_m = v;
        }
        if let Some(v) = study_list("thetas", &self.thetas, get("thetas"), number)? {
            study.thetas_rad = v.into_iter().map(f64::to_radians).collect();
        }
        Ok(study)
    }
}

/// A study list from a flag (`"a,b,c"`) or a case file's TOML array (the flag wins); each item
/// parsed by `item` (called with the list's `field`); at most 1000 values. `None` when neither
/// gives one.
pub fn study_list(
    field: &str,
    flag: &Option<String>,
    file: Option<&toml::Value>,
    item: impl Fn(&str, &Option<String>) -> Result<Option<f64>, crate::InputError>,
) -> Result<Option<Vec<f64>>, crate::InputError> {
    use crate::error::input;
    let texts: Vec<String> = if let Some(f) = flag {
        f.split(',').map(|s| s.trim().to_string()).collect()
    } else if let Some(v) = file {
        match v {
            toml::Value::Array(a) => a
                .iter()
                .map(|x| match x {
                    toml::Value::String(s) => Ok(s.clone()),
                    toml::Value::Integer(i) => Ok(i.to_string()),
                    toml::Value::Float(f) => Ok(f.to_string()),
                    _ => Err(input(format!("{field}: items must be numbers or strings"))),
                })
                .collect::<Result<_, _>>()?,
            _ => return Err(input(format!("{field}: must be an array"))),
        }
    } else {
        return Ok(None);
    };
    if texts.is_empty() || texts.iter().any(|t| t.is_empty()) {
        return Err(input(format!("{field}: a comma-separated list of values")));
    }
    let vals = texts
        .iter()
        .map(|t| item(field, &Some(t.clone())).map(|v| v.unwrap_or(f64::NAN)))
        .collect::<Result<Vec<_>, _>>()?;
    if vals.len() > 1000 {
        return Err(input(format!("{field}: at most 1000 values")));
    }
    Ok(Some(vals))
}

#[cfg(test)]
mod list_tests {
    use super::*;

    #[test]
    fn study_lists_come_from_flags_over_the_file() {
        let arr = toml::Value::Array(vec![toml::Value::Integer(1), toml::Value::String("2".into())]);
        let n = crate::fields::number;
        assert_eq!(
            study_list("x", &None, Some(&arr), n).unwrap(),
            Some(vec![1.0, 2.0])
        );
        assert_eq!(
            study_list("x", &Some("3, 4".into()), Some(&arr), n).unwrap(),
            Some(vec![3.0, 4.0])
        );
        assert_eq!(study_list("x", &None, None, n).unwrap(), None);
        assert_eq!(
            study_list("x", &Some("1,".into()), None, n)
                .unwrap_err()
                .to_string(),
            "x: a comma-separated list of values"
        );
        let s = StudyInput {
            speeds: Some("1m/s,2m/s".into()),
            thetas: Some("90".into()),
            ..StudyInput::default()
        }
        .study(None)
        .unwrap();
        assert_eq!(s.speeds_m_s, vec![1.0, 2.0]);
        assert_eq!(s.thetas_rad, vec![90f64.to_radians()]);
    }
}
