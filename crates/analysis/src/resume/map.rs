//! The files of a sharded or resumable map's folder (`map --shard K/N`, and the folder `merge`
//! writes): `map_manifest.json` (the map's head and the computation's fingerprint, floats as bit
//! patterns) beside the checkpoint of finished IPs (one line per IP).

use super::{
    exact, inexact, read_manifest_file, refuse_used_out_of, spec_difference, ResumeError, RunManifest,
};
use crate::formats::MapHead;
use crate::map::MapSpec;
use crate::short::grid::Shard;
use serde::{Deserialize, Serialize};
use serde_json::Value;
use std::path::Path;

/// Name of the manifest file in a sharded map's output folder.
pub const MANIFEST: &str = "map_manifest.json";
const FORMAT: &str = "tetherdyn-map-1";

/// The manifest of a sharded map's folder.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Manifest {
    /// The file format, `tetherdyn-map-1`.
    pub format: String,
    /// The map's head, readable (floats in decimal).
    pub head: MapHead,
    /// The same with every float as `"f64:<hex bits>"`: the one read back by resume and merge.
    pub head_exact: Value,
    /// The computation's fingerprint (`MapSpec::fingerprint`): every setting that decides an IP's
    /// end, each float in its shortest round-trip form.
    pub spec: String,
    /// The shard the folder holds.
    pub shard: Shard,
    /// IPs of the whole map.
    pub ips_total: usize,
    /// IPs of the shard.
    pub ips_in_shard: usize,
    /// Distinct trajectories of the whole map (`MapSpec::trajectories`).
    pub trajectories: usize,
}

impl Manifest {
    /// The manifest of shard `shard` of the map `spec` described by `head`.
    pub fn new(head: &MapHead, spec: &MapSpec, shard: Shard) -> Result<Self, ResumeError> {
        Ok(Self {
            format: FORMAT.to_string(),
            head: head.clone(),
            head_exact: exact(serde_json::to_value(head)?),
            spec: spec.fingerprint(),
            shard,
            ips_total: spec.len(),
            ips_in_shard: shard.indices(spec.len()).len(),
            trajectories: spec.trajectories(),
        })
    }

    /// The bit-exact head.
    pub fn exact_head(&self) -> Result<MapHead, ResumeError> {
        Ok(serde_json::from_value(inexact(self.head_exact.clone())?)?)
    }

    /// Where this manifest's map differs from `other`'s (head or computation), readable; `None`
    /// when they are the same map.
    pub fn difference(&self, other: &Manifest) -> Result<Option<String>, ResumeError> {
        let a = exact(serde_json::to_value(self.exact_head()?)?);
        let b = exact(serde_json::to_value(other.exact_head()?)?);
        if let Some(d) = spec_difference(&a, &b) {
            return Ok(Some(d));
        }
        Ok(fingerprint_difference(&self.spec, &other.spec))
    }
}

impl RunManifest for Manifest {
    const NAME: &'static str = MANIFEST;
    const WHAT: &'static str = "map";
    const CONTINUES: &'static str = "map";
    fn shard(&self) -> Shard {
        self.shard
    }
    fn read(dir: &Path, field: &str) -> Result<Self, ResumeError> {
        read_manifest_for(dir, field)
    }
    fn difference(stored: &Self, given: &Self) -> Result<Option<String>, ResumeError> {
        stored.difference(given)
    }
    fn refuse_used_out(dir: &Path, resume_hint: bool) -> Result<(), ResumeError> {
        refuse_used_out(dir, resume_hint)
    }
}

/// The first place where two fingerprints differ, with a little context of each.
fn fingerprint_difference(a: &str, b: &str) -> Option<String> {
    if a == b {
        return None;
    }
    let at = a
        .char_indices()
        .zip(b.chars())
        .find(|((_, x), y)| x != y)
        .map(|((i, _), _)| i)
        .unwrap_or(a.len().min(b.len()));
    // From the start of the field (`name: value`) that holds the difference.
    let head = &a[..at];
    let start = [
        head.rfind(", ").map(|i| i + 2),
        head.rfind("{ ").map(|i| i + 2),
        head.rfind('(').map(|i| i + 1),
    ]
    .into_iter()
    .flatten()
    .max()
    .unwrap_or(0);
    let excerpt = |s: &str| -> String { s.get(start..).unwrap_or("").chars().take(48).collect() };
    Some(format!("settings: '{}...' vs '{}...'", excerpt(a), excerpt(b)))
}

/// Reads `DIR/map_manifest.json`; an input error naming `field` when it is missing or unreadable.
pub fn read_manifest_for(dir: &Path, field: &str) -> Result<Manifest, ResumeError> {
    read_manifest_file(
        dir,
        MANIFEST,
        "a sharded map's output folder",
        field,
        FORMAT,
        |m: &Manifest| &m.format,
    )
}

/// Refuses an `--out` folder that is neither new nor empty (a sharded map is continued only with
/// `--resume`): nothing of another run is ever overwritten.
pub fn refuse_used_out(d: &Path, resume_hint: bool) -> Result<(), ResumeError> {
    refuse_used_out_of(d, MANIFEST, "a sharded map", resume_hint)
}

/// A library error of the run folders as a command's error, its causes in its message (as the
/// CLI prints a chain: `context: cause`).
pub fn resume_error(e: ResumeError) -> crate::Error {
    match e {
        ResumeError::Input(_) | ResumeError::Work(_) => e.into(),
        e => {
            let mut text = e.to_string();
            let mut cause = std::error::Error::source(&e);
            while let Some(c) = cause {
                text = format!("{text}: {c}");
                cause = c.source();
            }
            match crate::Error::from(e) {
                crate::Error::Io(_) => crate::Error::Io(text),
                _ => crate::Error::Internal(text),
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::fingerprint_difference;

    #[test]
    fn fingerprint_difference_quotes_the_differing_field() {
        assert_eq!(
            fingerprint_difference("A { x: 1, y: 2 }", "A { x: 1, y: 2 }"),
            None
        );
        assert_eq!(
            fingerprint_difference("A { x: 1, y: 2 }", "A { x: 1, y: 3 }").as_deref(),
            Some("settings: 'y: 2 }...' vs 'y: 3 }...'")
        );
    }
}
