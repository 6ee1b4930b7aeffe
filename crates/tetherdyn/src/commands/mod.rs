//! One module per subcommand (as ruff does); each has its `Args` and `run`, and none imports
//! another. `deploy` and `map` keep their `--model flexible` paths in a `flexible` submodule;
//! `serve` starts the server of its own crate (`tetherdyn-server`).

pub mod deploy;
pub mod design;
pub mod elevator;
pub mod grid;
pub mod identify;
pub mod long;
pub mod long_study;
pub mod map;
pub mod merge;
pub mod serve;
pub mod study;
pub mod validate;
