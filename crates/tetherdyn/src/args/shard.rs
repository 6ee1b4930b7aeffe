//! `--shard K/N` of `grid` and `map`: the library's rule (`tetherdyn_analysis::resume::parse_shard`),
//! with K from SLURM's array task id when only `/N` is given.

use anyhow::Result;
use tetherdyn_analysis::short::grid::Shard;

/// The shard of a `--shard` flag, K from SLURM's environment when missing.
pub fn from_flag(text: &str) -> Result<Shard> {
    let env = |name: &str| std::env::var(name).ok();
    Ok(tetherdyn_analysis::resume::parse_shard(
        text,
        env("SLURM_ARRAY_TASK_ID"),
        env("SLURM_ARRAY_TASK_MIN"),
    )?)
}
