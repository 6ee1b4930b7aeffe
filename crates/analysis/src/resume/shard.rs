//! Shards: the `K/N` rule of `--shard` (shard K of N holds the points with index % N == K - 1)
//! and the checks that the folders of a merge fit together (the output folder is no input, one
//! split, no shard twice, every shard given, each shard's checkpoint complete and its own).

use super::{bail, ResumeError};
use crate::error::{input, InputError};
use crate::short::grid::Shard;
use std::path::Path;

/// Parses `K/N`, `/N` or `N`; the last two take K from a SLURM array task id `slurm_id` (and the
/// array's first id `slurm_min`, see [`Shard::from_slurm`]), which the front end looks up.
pub fn parse_shard(
    text: &str,
    slurm_id: Option<String>,
    slurm_min: Option<String>,
) -> Result<Shard, InputError> {
    let bad = || {
        input(format!(
            "shard: expected K/N with 1 <= K <= N (or /N under SLURM), got '{text}'"
        ))
    };
    let (k, n) = match text.split_once('/') {
        Some((k, n)) => (k.trim(), n.trim()),
        None => ("", text.trim()),
    };
    let n: usize = n.parse().map_err(|_| bad())?;
    let shard = if k.is_empty() {
        let Some(id) = slurm_id else {
            return Err(input(format!(
                "shard: K missing in '{text}' and SLURM_ARRAY_TASK_ID is not set; give --shard K/N"
            )));
        };
        let id: usize = id
            .trim()
            .parse()
            .map_err(|_| input(format!("shard: SLURM_ARRAY_TASK_ID '{id}' is not a number")))?;
        let min = slurm_min.and_then(|m| m.trim().parse().ok());
        Shard::from_slurm(id, min, n)
    } else {
        Shard::new(k.parse().map_err(|_| bad())?, n)
    };
    shard.map_err(|e| input(e.to_string()))
}

fn same_dir(a: &Path, b: &Path) -> bool {
    match (a.canonicalize(), b.canonicalize()) {
        (Ok(x), Ok(y)) => x == y,
        _ => false,
    }
}

/// Which folder holds which shard, as the folders of a merge are read: the checks grid and map
/// shards share.
pub struct Shards<'a> {
    first: &'a Path,
    first_shard: Shard,
    out: Option<&'a Path>,
    owner: Vec<Option<&'a Path>>,
}

impl<'a> Shards<'a> {
    /// The shards of a merge whose first folder `first` holds `first_shard`, into `out` (if
    /// given).
    pub fn new(first: &'a Path, first_shard: Shard, out: Option<&'a Path>) -> Self {
        Shards {
            first,
            first_shard,
            out,
            owner: vec![None; first_shard.n],
        }
    }

    /// Refuses `d` when it is the output folder.
    pub fn not_the_output(&self, d: &Path) -> Result<(), ResumeError> {
        if let Some(o) = self.out {
            if same_dir(o, d) {
                bail!("out: {} is one of the inputs; choose another folder", o.display());
            }
        }
        Ok(())
    }

    /// Records `d` as `shard`; `fits` is false when its split differs from the first folder's in
    /// anything else than N (the map's IP count).
    pub fn claim(&mut self, d: &'a Path, shard: Shard, fits: bool) -> Result<(), ResumeError> {
        let Shard { k, n: nk } = shard;
        let n = self.first_shard.n;
        if nk != n || !fits {
            bail!(
                "shards do not fit together: {} is shard {}/{} but {} is shard {k}/{nk}",
                self.first.display(),
                self.first_shard.k,
                n,
                d.display()
            );
        }
        if let Some(prev) = self.owner[k - 1] {
            bail!(
                "overlapping shards: {} and {} are both shard {k}/{n}",
                prev.display(),
                d.display()
            );
        }
        self.owner[k - 1] = Some(d);
        Ok(())
    }

    /// Refuses a checkpoint of `d` (shard `shard` of `total` items called `what`, computed by
    /// `tetherdyn cmd`) holding a foreign item or not every item of the shard.
    pub fn complete(
        d: &Path,
        shard: Shard,
        indices: impl Iterator<Item = usize>,
        total: usize,
        what: &str,
        cmd: &str,
    ) -> Result<(), ResumeError> {
        let Shard { k, n } = shard;
        let mut count = 0;
        for i in indices {
            if !shard.contains(i) || i >= total {
                bail!(
                    "{}: checkpoint holds {what} {i}, which is not in shard {k}/{n}",
                    d.display()
                );
            }
            count += 1;
        }
        let want = shard.indices(total).len();
        if count != want {
            let plural = if what == "IP" { "IPs" } else { "points" };
            bail!(
                "{}: shard {k}/{n} is unfinished ({count} of {want} {plural}); finish it with tetherdyn {cmd} ... --shard {k}/{n} --resume --out {}",
                d.display(),
                d.display()
            );
        }
        Ok(())
    }

    /// Refuses a set of folders that lacks a shard.
    pub fn all_given(&self) -> Result<(), ResumeError> {
        let n = self.first_shard.n;
        let missing: Vec<String> = (1..=n)
            .filter(|k| self.owner[k - 1].is_none())
            .map(|k| format!("{k}/{n}"))
            .collect();
        if !missing.is_empty() {
            bail!(
                "missing shard(s) {}: give the folders of all {n} shards",
                missing.join(", ")
            );
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parse_shard_reads_k_of_n_and_slurm_ids() {
        assert_eq!(parse_shard("2/4", None, None).unwrap(), Shard { k: 2, n: 4 });
        assert_eq!(parse_shard(" 3 / 4 ", None, None).unwrap(), Shard { k: 3, n: 4 });
        assert_eq!(
            parse_shard("/4", Some("0".into()), Some("0".into())).unwrap(),
            Shard { k: 1, n: 4 }
        );
        assert!(parse_shard("/4", None, None)
            .unwrap_err()
            .to_string()
            .contains("SLURM_ARRAY_TASK_ID is not set"));
        assert!(parse_shard("x/4", None, None)
            .unwrap_err()
            .to_string()
            .starts_with("shard: expected K/N"));
        assert!(parse_shard("5/4", None, None)
            .unwrap_err()
            .to_string()
            .starts_with("shard:"));
    }

    #[test]
    fn shards_refuse_overlaps_and_gaps() {
        let (a, b) = (Path::new("a"), Path::new("b"));
        let mut s = Shards::new(a, Shard { k: 1, n: 2 }, None);
        s.claim(a, Shard { k: 1, n: 2 }, true).unwrap();
        assert!(s
            .all_given()
            .unwrap_err()
            .to_string()
            .starts_with("missing shard(s) 2/2"));
        assert!(s
            .claim(b, Shard { k: 1, n: 2 }, true)
            .unwrap_err()
            .to_string()
            .starts_with("overlapping"));
        assert!(s
            .claim(b, Shard { k: 1, n: 3 }, true)
            .unwrap_err()
            .to_string()
            .starts_with("shards do not fit"));
        s.claim(b, Shard { k: 2, n: 2 }, true).unwrap();
        s.all_given().unwrap();
    }
}
