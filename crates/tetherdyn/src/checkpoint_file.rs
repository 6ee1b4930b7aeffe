//! The checkpoint file of a resumable run (`grid`, `map --shard K/N`) as the CLI opens it (the
//! library's `tetherdyn_analysis::resume::FileCheckpoint`), and the stop flag that SIGINT and
//! SIGTERM set, checked between chunks.
//!
//! Test-only environment variables (not part of the interface): `TETHERDYN_TEST_CHUNK_POINTS`
//! (points per chunk) and `TETHERDYN_TEST_CHUNK_DELAY_MS` (sleep after every chunk), used by the
//! kill-and-resume tests to make a run last long enough to be interrupted.

use crate::grid_store::env_usize;

/// Points per chunk: the test hook `TETHERDYN_TEST_CHUNK_POINTS` when set, else 0 (the work's
/// default).
pub fn chunk_points() -> usize {
    env_usize("TETHERDYN_TEST_CHUNK_POINTS").unwrap_or(0)
}

/// A cancellation token that SIGINT and SIGTERM (Ctrl-C, Slurm's time limit, preemption,
/// requeue) cancel: the run stops after the block or chunk in progress.
pub fn cancel_on_signal() -> tetherdyn_analysis::api::Cancel {
    let cancel = tetherdyn_analysis::api::Cancel::new();
    let c = cancel.clone();
    // Fails only when a handler is already installed (never in this process).
    let _ = ctrlc::set_handler(move || c.cancel());
    cancel
}

/// The test hook `TETHERDYN_TEST_CHUNK_DELAY_MS`: sleep after every chunk, ms (0 unset).
pub fn chunk_delay_ms() -> u64 {
    env_usize("TETHERDYN_TEST_CHUNK_DELAY_MS").unwrap_or(0) as u64
}
