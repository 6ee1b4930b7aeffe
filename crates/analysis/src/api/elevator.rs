//! `elevator`: space-elevator sizing (chapter 3, docs/model.md §3): synchronous radius,
//! characteristic length, Pearson's constant-stress taper, tether and counterweight masses, the
//! taper profile, and on request the material comparison and the figure's curves (see
//! [`crate::api`] for the conventions).

use serde::{Deserialize, Serialize};
use std::path::PathBuf;

use super::Control;
use crate::elevator::{
    self as el, CompareRow, ElevatorInput, ElevatorRequest, ProfilePoint, ProfileRow, Sizing, TaperCurve,
};
use crate::error::input;
use crate::Error;

/// Most points of the figure's curves (the profile itself has `points`).
pub const MAX_CURVE_POINTS: usize = 801;

/// What `elevator` sizes.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Request {
    /// The body, material, safety factor, top radius and anchor as given.
    pub elevator: ElevatorRequest,
    /// A TOML body file (gm-m3-s2, radius-m, rotation-period-s, name), instead of the body's name.
    pub body_file: Option<PathBuf>,
    /// Points of the taper profile, in [2, [`el::MAX_PROFILE_POINTS`]].
    pub points: usize,
    /// Also compare every built-in material ([`el::compare`]).
    pub compare: bool,
    /// Also compute the figure's curves ([`el::taper_curves`], at most [`MAX_CURVE_POINTS`]).
    pub curves: bool,
}

impl Default for Request {
    fn default() -> Self {
        Request {
            elevator: ElevatorRequest::default(),
            body_file: None,
            points: 501,
            compare: false,
            curves: false,
        }
    }
}

/// What `elevator` found.
#[derive(Debug, Clone, Serialize)]
pub struct Report {
    /// The validated sizing input.
    pub input: ElevatorInput,
    /// Whether the top radius is Pearson's balance radius (the default).
    pub top_default: bool,
    /// The sizing.
    pub sizing: Sizing,
    /// The material's taper ratio at safety factor 1 (`None`: overflows).
    pub taper_ratio_sf1: Option<f64>,
    /// At safety factor 2.
    pub taper_ratio_sf2: Option<f64>,
    /// The material comparison, when asked for.
    pub compare: Option<Vec<CompareRow>>,
    /// The taper profile (`points` points).
    pub profile: Vec<ProfilePoint>,
    /// The figure's curves, when asked for (else empty).
    pub curves: Vec<TaperCurve>,
    /// Each compared material left out of the figure, and why (one line each).
    pub left_out: Vec<String>,
}

impl Report {
    /// The rows of taper_profile.csv.
    pub fn profile_rows(&self) -> Vec<ProfileRow> {
        el::profile_rows(&self.profile, &self.sizing, self.input.material.density_kg_m3)
    }

    /// The summary as JSON (the CLI's `--json` object, without its `files`).
    pub fn summary_json(&self) -> Result<serde_json::Value, Error> {
        el::summary_json(
            &self.input,
            self.top_default,
            &self.sizing,
            self.compare.as_deref(),
        )
        .map_err(|e| Error::Internal(format!("elevator: {e}")))
    }
}

/// The request's [`ElevatorRequest`] with its body file read, and the file's deprecation note.
fn with_body_file(req: &Request) -> Result<(ElevatorRequest, Option<String>), Error> {
    let mut r = req.elevator.clone();
    let mut note = None;
    if let Some(path) = &req.body_file {
        let (b, n) = crate::long::read_body_file(path, "body-file")?;
        r.custom_body = Some(b);
        note = n;
    }
    Ok((r, note))
}

/// Runs `elevator`: reads the body file, validates the request and the points, sizes, compares
/// when asked, shows the body file's deprecation note, then computes the profile and the
/// figure's curves.
pub fn run(req: &Request, ctl: &Control) -> Result<Report, Error> {
    let (er, note) = with_body_file(req)?;
    let el::ResolvedElevator {
        input: inp,
        top_default,
    } = er.resolve()?;
    el::check_points(req.points)?;
    let sizing = el::size(&inp).map_err(|e| input(e.to_string()))?;
    let taper_ratio_sf1 = el::taper_ratio(&inp.body, &inp.material, 1.0).ok();
    let taper_ratio_sf2 = el::taper_ratio(&inp.body, &inp.material, 2.0).ok();
    let compare = if req.compare {
        Some(el::compare(&inp)?)
    } else {
        None
    };
    // The body file's deprecation note once everything is valid (never before an error line).
    if let Some(n) = note {
        ctl.note(&n);
    }
    let (body, m, sf, top) = (&inp.body, &inp.material, inp.safety_factor, inp.top_radius_m);
    let profile = el::taper_profile(body, m, sf, top, req.points).map_err(|e| input(e.to_string()))?;
    let (curves, left_out) = if req.curves {
        el::taper_curves(body, m, sf, top, req.points.min(MAX_CURVE_POINTS))?
    } else {
        (Vec::new(), Vec::new())
    };
    Ok(Report {
        input: inp,
        top_default,
        sizing,
        taper_ratio_sf1,
        taper_ratio_sf2,
        compare,
        profile,
        curves,
        left_out,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_points_range_is_checked_after_the_request() {
        let r = run(&Request::default(), &Control::quiet()).unwrap();
        assert_eq!(r.profile.len(), 501);
        assert!(r.curves.is_empty() && r.compare.is_none());
        let bad = Request {
            points: 1,
            ..Request::default()
        };
        let e = run(&bad, &Control::quiet()).unwrap_err();
        assert!(e.to_string().starts_with("points: must be in [2, 100000]"), "{e}");
        let both = Request {
            points: 1,
            elevator: ElevatorRequest {
                safety_factor: Some(0.0),
                ..ElevatorRequest::default()
            },
            ..Request::default()
        };
        let e = run(&both, &Control::quiet()).unwrap_err();
        assert_eq!(e.field_name(), Some("safety-factor"));
        let full = Request {
            compare: true,
            curves: true,
            ..Request::default()
        };
        let r = run(&full, &Control::quiet()).unwrap();
        assert!(!r.curves.is_empty());
        assert!(r.compare.is_some());
    }
}
