//! The output formats that more than one front end writes: the CSV rows and JSON summaries of
//! `map`, `grid`, `design` and `identify`, `long`, `long-study` and `study`. The CLI writes them
//! into run folders, the server serves them (so a download from the page is byte for byte the
//! CLI's file), and Python can write the same files.
//!
//! CSV and JSON keep Rust's round-trip float formatting (serde), so that a file read back gives
//! the same numbers bit for bit.
//!
//! One submodule per command family, every item re-exported here: `map` (ips.csv, map and shard
//! summary.json, the map's head), `grid` (grid.csv, summary.json), `design` (subgrid.csv,
//! ranges), `long` (trajectory.csv, summary.json, long-study's summary.csv), `study` (study.csv
//! of either model).

mod design;
mod grid;
mod long;
mod map;
mod study;

pub use design::*;
pub use grid::*;
pub use long::*;
pub use map::*;
pub use study::*;

use serde::Serialize;

/// Serialises rows to CSV in memory (then written atomically by the caller).
pub fn csv_bytes<T: Serialize>(rows: impl IntoIterator<Item = T>) -> std::io::Result<Vec<u8>> {
    let mut w = csv::Writer::from_writer(Vec::new());
    for r in rows {
        w.serialize(r).map_err(std::io::Error::other)?;
    }
    w.into_inner()
        .map_err(|e| std::io::Error::other(format!("csv: {e}")))
}
