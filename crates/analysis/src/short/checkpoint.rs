//! Resumable runs (argmin-style checkpointing): [`run_resumable`] computes the points of a grid
//! (or of one shard) that are not finished yet, in chunks, and hands every finished chunk to a
//! [`Checkpoint`] store before it starts the next; a stop flag, checked between chunks, ends the
//! run early with every finished point saved. Where the points are kept is the store's business
//! (the CLI appends them to `checkpoint.jsonl`; [`MemoryCheckpoint`] keeps them in memory); the
//! line format of a stored point ([`Finished::to_line`], [`parse_lines`]) is defined here so that
//! every front end reads and writes the same checkpoint files.
//!
//! The same machinery runs any work whose points are numbered `0..total` and computed
//! independently ([`Resumable`]): the (T~0, L~'0) grid ([`crate::short::grid::GridSpec`], a point's result is its
//! IP-sweep [`Summary`]) and the IP map of either model ([`crate::map::MapSpec`], a point's
//! result is one IP's end, [`crate::map::IpEnd`]). What a point stores is its [`Stored`] record.
//!
//! Because every point's result depends only on the point (see [`crate::short::grid`] and
//! [`crate::map`]), a run resumed from any set of finished points gives the same results, bit for
//! bit, as one that was never interrupted.

use crate::error::InputError;
use crate::short::ip::Summary;
use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

/// Work made of points `0..total()`, each computed independently of the others (so that a
/// point's result does not depend on the chunk or shard it was computed in).
pub trait Resumable {
    /// The result of one point.
    type Output: Clone;
    /// The work's error: its settings are invalid or a point could not be computed.
    type Error;
    /// Number of points.
    fn total(&self) -> usize;
    /// Checks the work's settings (called once before any point is computed).
    fn check(&self) -> Result<(), Self::Error>;
    /// Points per chunk when [`ResumeOptions::chunk_points`] is 0.
    fn default_chunk(&self) -> usize;
    /// The results of the points `indices` (all `< total()`), `result[k]` of `indices[k]`.
    /// `progress(n)` reports progress in the work's own unit.
    fn compute(
        &self,
        indices: &[usize],
        progress: &(dyn Fn(usize) + Sync),
    ) -> Result<Vec<Self::Output>, Self::Error>;
}

/// Why a resumable run or the assembly of its points failed; the messages are the ones the
/// front ends show. Each work converts its own error into it ([`Resumable::Error`]).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum CheckpointError {
    /// The work's settings are invalid (the message names the field).
    #[error(transparent)]
    Input(#[from] InputError),
    /// Assembling: one point came twice.
    #[error("grid point {index} is given twice")]
    Duplicate {
        /// Index of the point.
        index: usize,
    },
    /// Assembling: a point's index is not below the number of points.
    #[error("grid point {index} is outside the grid of {total} points")]
    OutOfGrid {
        /// Index of the point given.
        index: usize,
        /// Number of points.
        total: usize,
    },
    /// Assembling: some points were not given.
    #[error("{missing} of {total} grid points are missing (first: {first})")]
    Incomplete {
        /// How many points are missing.
        missing: usize,
        /// Number of points.
        total: usize,
        /// Index of the first missing point.
        first: usize,
    },
}

impl From<CheckpointError> for InputError {
    fn from(e: CheckpointError) -> Self {
        match e {
            CheckpointError::Input(e) => e,
            other => InputError::new(other.to_string()),
        }
    }
}

/// Shard `k` of `n` (1 <= k <= n): the points with `index % n == k - 1` (constructors:
/// [`Shard::new`], [`Shard::from_slurm`] in [`crate::short::grid`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Shard {
    /// This shard's number, 1-based (1 <= k <= n).
    pub k: usize,
    /// Number of shards the grid is split into (1 <= n <= 100000).
    pub n: usize,
}

impl Default for Shard {
    /// The whole grid.
    fn default() -> Self {
        Self { k: 1, n: 1 }
    }
}

impl Shard {
    /// True when grid point `index` belongs to this shard.
    pub fn contains(&self, index: usize) -> bool {
        index % self.n == self.k - 1
    }

    /// This shard's indices of a grid of `total` points, ascending.
    pub fn indices(&self, total: usize) -> Vec<usize> {
        (self.k - 1..total).step_by(self.n).collect()
    }
}

/// A finished point: its index, its result (for a grid point its IP-sweep summary, for a map IP
/// its end), and the compute time spent on it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Finished<T = Summary> {
    /// Index of the point (grid points row-major, see [`crate::short::grid`]; IPs theta-major).
    pub index: usize,
    /// Its result.
    pub summary: T,
    /// Compute time spent on this point (its share of its chunk's), in s.
    pub runtime_s: f64,
}

/// Where a resumable run keeps its finished points.
pub trait Checkpoint<T = Summary> {
    /// The store's error; a failed save ends the run with it.
    type Error: From<CheckpointError>;
    /// Saves the points of one finished chunk (called once per chunk, in order, before the next
    /// chunk starts). The run's result holds them too.
    fn save(&mut self, chunk: &[Finished<T>]) -> Result<(), Self::Error>;
}

/// A checkpoint kept in memory: every saved point, in the order saved.
#[derive(Debug, Clone, PartialEq)]
pub struct MemoryCheckpoint<T = Summary> {
    /// The points saved so far.
    pub points: Vec<Finished<T>>,
}

impl<T> Default for MemoryCheckpoint<T> {
    fn default() -> Self {
        Self { points: Vec::new() }
    }
}

impl<T: Clone> Checkpoint<T> for MemoryCheckpoint<T> {
    type Error = CheckpointError;
    fn save(&mut self, chunk: &[Finished<T>]) -> Result<(), CheckpointError> {
        self.points.extend_from_slice(chunk);
        Ok(())
    }
}

/// How a resumable run proceeds.
#[derive(Debug, Clone, Copy, Default)]
pub struct ResumeOptions<'a> {
    /// Points per chunk (0 = the work's default, e.g. [`crate::short::grid::GridSpec::default_chunk_points`]): the
    /// unit of work between two saves and two looks at the stop flag.
    pub chunk_points: usize,
    /// When set to true (by a signal handler, another thread, a time limit), the run ends after
    /// the chunk in progress.
    pub stop: Option<&'a AtomicBool>,
}

/// What a resumable run did.
#[derive(Debug, Clone, PartialEq)]
pub struct GridRun<T = Summary> {
    /// Every finished point of the shard, resumed and computed, sorted by index.
    pub done: Vec<Finished<T>>,
    /// How many of them came from the points given to resume from.
    pub resumed: usize,
    /// How many were computed by this run.
    pub computed: usize,
    /// Points of the shard still missing (0 unless the run was stopped).
    pub remaining: usize,
    /// Wall-clock time of this run's computation, in s.
    pub runtime_s: f64,
}

impl<T: Clone> GridRun<T> {
    /// Whether every point of the shard is finished.
    pub fn is_complete(&self) -> bool {
        self.remaining == 0
    }

    /// The (index, result) pairs, sorted by index.
    pub fn points(&self) -> Vec<(usize, T)> {
        self.done.iter().map(|f| (f.index, f.summary.clone())).collect()
    }
}

/// Computes the points of `shard` of `spec` (a grid, [`crate::short::grid::GridSpec`]) that
/// `resumed` does not hold, `opts.chunk_points` at a time, saving each chunk to `store`; stops
/// early when `opts.stop` is set. Points of `resumed` outside the grid or the shard are ignored,
/// and the first of each index is kept. `progress(n)` reports `n` more finished trajectories.
pub fn run_resumable<W: Resumable<Output = Summary>, C: Checkpoint>(
    spec: &W,
    shard: Shard,
    resumed: Vec<Finished>,
    opts: &ResumeOptions,
    store: &mut C,
    progress: &(dyn Fn(usize) + Sync),
) -> Result<GridRun, C::Error>
where
    C::Error: From<W::Error>,
{
    run_work(spec, shard, resumed, opts, store, progress)
}

/// [`run_resumable`] for any [`Resumable`] work: computes the points of `shard` that `resumed`
/// does not hold, chunk by chunk, saving each chunk to `store` before the next starts.
pub fn run_work<W: Resumable, C: Checkpoint<W::Output>>(
    work: &W,
    shard: Shard,
    resumed: Vec<Finished<W::Output>>,
    opts: &ResumeOptions,
    store: &mut C,
    progress: &(dyn Fn(usize) + Sync),
) -> Result<GridRun<W::Output>, C::Error>
where
    C::Error: From<W::Error>,
{
    work.check()?;
    let total = work.total();
    let mut have = vec![false; total];
    let mut done: Vec<Finished<W::Output>> = Vec::new();
    for f in resumed {
        if f.index < total && shard.contains(f.index) && !have[f.index] {
            have[f.index] = true;
            done.push(f);
        }
    }
    let resumed = done.len();
    let todo: Vec<usize> = shard.indices(total).into_iter().filter(|&i| !have[i]).collect();
    let chunk = if opts.chunk_points == 0 {
        work.default_chunk().max(1)
    } else {
        opts.chunk_points
    };
    let mut runtime_s = 0.0;
    let mut computed = 0;
    for c in todo.chunks(chunk) {
        if opts.stop.is_some_and(|s| s.load(Ordering::SeqCst)) {
            break;
        }
        let start = Instant::now();
        let results = work.compute(c, progress)?;
        // Each point carries its share of the chunk's compute time.
        let share = start.elapsed().as_secs_f64() / c.len() as f64;
        let first = done.len();
        done.extend(c.iter().zip(results).map(|(&index, summary)| Finished {
            index,
            summary,
            runtime_s: share,
        }));
        store.save(&done[first..])?;
        runtime_s += start.elapsed().as_secs_f64();
        computed += c.len();
    }
    done.sort_by_key(|f| f.index);
    Ok(GridRun {
        done,
        resumed,
        computed,
        remaining: todo.len() - computed,
        runtime_s,
    })
}

/// Puts (index, result) pairs of any order into index order: every index of `0..total` exactly
/// once, else the first index out of range, given twice, or missing is the error.
pub fn assemble<T>(
    total: usize,
    points: impl IntoIterator<Item = (usize, T)>,
) -> Result<Vec<T>, CheckpointError> {
    let mut slots: Vec<Option<T>> = std::iter::repeat_with(|| None).take(total).collect();
    for (index, s) in points {
        let slot = slots
            .get_mut(index)
            .ok_or(CheckpointError::OutOfGrid { index, total })?;
        if slot.is_some() {
            return Err(CheckpointError::Duplicate { index });
        }
        *slot = Some(s);
    }
    let missing = slots.iter().filter(|s| s.is_none()).count();
    if missing > 0 {
        let first = slots.iter().position(|s| s.is_none()).unwrap_or(0);
        return Err(CheckpointError::Incomplete {
            missing,
            total,
            first,
        });
    }
    Ok(slots.into_iter().flatten().collect())
}

/// A point's result as a checkpoint record: a serde struct with every float as its bit pattern,
/// so that a stored point reads back bit for bit.
pub trait Stored: Sized {
    /// The record: JSON object fields of one checkpoint line.
    type Record: Serialize + DeserializeOwned;
    /// The record of this result at `index` with its compute time.
    fn to_record(&self, index: usize, runtime_s: f64) -> Self::Record;
    /// The (index, result, compute time) of a record; `None` when it is not valid.
    fn from_record(r: Self::Record) -> Option<(usize, Self, f64)>;
}

/// The record of one grid point (a [`Summary`]) in a checkpoint line: every float as its bit
/// pattern.
#[derive(Serialize, Deserialize)]
pub struct SummaryRecord {
    i: usize,
    ad: u64,
    pfd: u64,
    bands: [u64; 5],
    band_counts: [usize; 5],
    did_not_finish: usize,
    n_ips: usize,
    /// Compute time of the point, s, as bits; 0 in older checkpoints.
    #[serde(default)]
    t: u64,
    /// Solid-angle weighted AD and PFD as bits. Checkpoints written before these existed lack
    /// them; such lines are treated like damaged ones (dropped and the points recomputed).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    ads: Option<u64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pfds: Option<u64>,
    /// Stick-slip runs held at the time limit (0 in older checkpoints: no brake option then).
    #[serde(default)]
    held: usize,
    /// IP runs whose integration failed (absent when 0).
    #[serde(default, skip_serializing_if = "is_zero")]
    failed: usize,
    /// IP runs that graze L~' = 0 (absent when 0).
    #[serde(default, skip_serializing_if = "is_zero")]
    grazing: usize,
}

fn is_zero(n: &usize) -> bool {
    *n == 0
}

impl Stored for Summary {
    type Record = SummaryRecord;
    fn to_record(&self, index: usize, runtime_s: f64) -> SummaryRecord {
        let s = self;
        SummaryRecord {
            t: runtime_s.to_bits(),
            i: index,
            ad: s.ad.to_bits(),
            pfd: s.pfd.to_bits(),
            bands: s.bands.map(f64::to_bits),
            band_counts: s.band_counts,
            did_not_finish: s.did_not_finish,
            n_ips: s.n_ips,
            ads: Some(s.ad_solid_angle.to_bits()),
            pfds: Some(s.pfd_solid_angle.to_bits()),
            held: s.held,
            failed: s.failed,
            grazing: s.grazing,
        }
    }
    fn from_record(r: SummaryRecord) -> Option<(usize, Self, f64)> {
        let s = Summary {
            ad: f64::from_bits(r.ad),
            pfd: f64::from_bits(r.pfd),
            band_counts: r.band_counts,
            bands: r.bands.map(f64::from_bits),
            did_not_finish: r.did_not_finish,
            n_ips: r.n_ips,
            ad_solid_angle: f64::from_bits(r.ads?),
            pfd_solid_angle: f64::from_bits(r.pfds?),
            held: r.held,
            failed: r.failed,
            grazing: r.grazing,
        };
        Some((r.i, s, f64::from_bits(r.t)))
    }
}

fn fnv1a(bytes: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in bytes {
        h ^= b as u64;
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}

impl<T: Stored> Finished<T> {
    /// The point as one checkpoint line, with its newline: JSON with floats as bit patterns,
    /// then a space and the FNV-1a hash of the JSON in 16 hex digits.
    pub fn to_line(&self) -> String {
        let r = self.summary.to_record(self.index, self.runtime_s);
        let json = serde_json::to_string(&r).unwrap_or_default();
        format!("{json} {:016x}\n", fnv1a(json.as_bytes()))
    }

    /// Reads one checkpoint line (without its newline); `None` when it is damaged.
    pub fn from_line(line: &str) -> Option<Self> {
        let (json, hash) = line.rsplit_once(' ')?;
        if hash.len() != 16 || u64::from_str_radix(hash, 16).ok()? != fnv1a(json.as_bytes()) {
            return None;
        }
        let r: T::Record = serde_json::from_str(json).ok()?;
        let (index, summary, runtime_s) = T::from_record(r)?;
        Some(Finished {
            index,
            summary,
            runtime_s: if runtime_s.is_finite() && runtime_s >= 0.0 {
                runtime_s
            } else {
                0.0
            },
        })
    }
}

/// Reads the bytes of a checkpoint: the valid points (the first of each index kept) and the
/// number of lines dropped (a torn last line, damaged lines).
pub fn parse_lines<T: Stored>(bytes: &[u8]) -> (Vec<Finished<T>>, usize) {
    let mut out = Vec::new();
    let mut seen = std::collections::HashSet::new();
    let mut dropped = 0;
    let mut parts: Vec<&[u8]> = bytes.split(|&b| b == b'\n').collect();
    // The part after the last newline is empty for a complete file, else a torn line.
    if let Some(last) = parts.pop() {
        if !last.is_empty() {
            dropped += 1;
        }
    }
    for p in parts {
        match std::str::from_utf8(p).ok().and_then(Finished::<T>::from_line) {
            Some(f) => {
                if seen.insert(f.index) {
                    out.push(f);
                }
            }
            None => dropped += 1,
        }
    }
    (out, dropped)
}
