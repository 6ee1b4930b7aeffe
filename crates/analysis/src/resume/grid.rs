//! The files of a grid run's folder (`grid`, `grid --shard K/N`, and the folder `merge` writes):
//! `grid_manifest.json` (the exact spec, floats as bit patterns, and the shard) beside the
//! checkpoint of finished points.

use super::{
    exact, inexact, read_manifest_file, refuse_used_out_of, spec_difference, ResumeError, RunManifest,
};
use crate::short::grid::{GridSpec, Shard};
use serde::{Deserialize, Serialize};
use serde_json::Value;
use std::path::Path;

/// Name of the manifest file in a grid output folder.
pub const MANIFEST: &str = "grid_manifest.json";
const FORMAT: &str = "tetherdyn-grid-1";

/// The manifest of a grid output folder.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Manifest {
    /// The file format, `tetherdyn-grid-1`.
    pub format: String,
    /// The spec, readable (floats in decimal).
    pub spec: GridSpec,
    /// The same spec with every float as `"f64:<hex bits>"`: the one used on resume and merge.
    pub spec_exact: Value,
    /// The shard the folder holds.
    pub shard: Shard,
    /// Points of the whole grid.
    pub points_total: usize,
    /// Points of the shard.
    pub points_in_shard: usize,
}

impl Manifest {
    /// The manifest of shard `shard` of the grid `spec`.
    pub fn new(spec: &GridSpec, shard: Shard) -> Result<Self, ResumeError> {
        Ok(Self {
            format: FORMAT.to_string(),
            spec: *spec,
            spec_exact: exact(serde_json::to_value(spec)?),
            shard,
            points_total: spec.len(),
            points_in_shard: shard.indices(spec.len()).len(),
        })
    }

    /// The bit-exact spec.
    pub fn exact_spec(&self) -> Result<GridSpec, ResumeError> {
        Ok(serde_json::from_value(inexact(self.spec_exact.clone())?)?)
    }

    /// The exact spec read back and written again, so that fields added since the manifest was
    /// written (the brake) appear with their defaults and compare equal to a run that gives them so.
    pub fn normalized_exact(&self) -> Result<Value, ResumeError> {
        Ok(exact(serde_json::to_value(self.exact_spec()?)?))
    }
}

impl RunManifest for Manifest {
    const NAME: &'static str = MANIFEST;
    const WHAT: &'static str = "grid";
    const CONTINUES: &'static str = "run";
    fn shard(&self) -> Shard {
        self.shard
    }
    fn read(dir: &Path, field: &str) -> Result<Self, ResumeError> {
        read_manifest_for(dir, field)
    }
    fn difference(stored: &Self, given: &Self) -> Result<Option<String>, ResumeError> {
        Ok(spec_difference(&stored.normalized_exact()?, &given.spec_exact))
    }
    fn refuse_used_out(dir: &Path, resume_hint: bool) -> Result<(), ResumeError> {
        refuse_used_out(dir, resume_hint)
    }
}

/// Reads `DIR/grid_manifest.json`; an input error when missing or unreadable, naming `field`
/// (the flag or argument that gave the folder: `resume`, `folders`).
pub fn read_manifest_for(dir: &Path, field: &str) -> Result<Manifest, ResumeError> {
    read_manifest_file(
        dir,
        MANIFEST,
        "a grid output folder",
        field,
        FORMAT,
        |m: &Manifest| &m.format,
    )
}

/// Refuses an `--out` folder that is neither new nor empty (a grid run is continued only with
/// `--resume`, which reads its manifest instead): nothing of another run or another tool is
/// ever overwritten. `resume_hint`: mention `--resume` for an existing grid run.
pub fn refuse_used_out(d: &Path, resume_hint: bool) -> Result<(), ResumeError> {
    refuse_used_out_of(d, MANIFEST, "a grid run", resume_hint)
}
