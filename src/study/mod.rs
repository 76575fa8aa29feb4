//! Studies: a case's sparse grid of runs, level by level, on a thread pool, streamed to a
//! resumable store (SPEC §3-§5; Brault, Dumas & Lucor 2017, §4).
//!
//! ```text
//! case (presets/cases/*.toml) --resolve--> Case
//! Study::new(case, level)          grid, id, statistics layout
//! runner::run(study, store, ...)   levels 1..=L: run the new points on a rayon pool, append
//!                                  each finished sample to the store, then project the level
//!                                  (StudyEvent::LevelCompleted with its statistics)
//! store::Store::open(dir)          manifest + append-only record files; resume
//! ```
//!
//! - [`case`]: case presets (inputs, grid, order, kept quantities, the aortic c0 field).
//! - [`sample`]: a grid point -> a scenario; a run -> a [`record::SampleRecord`].
//! - [`interpolant`]: the sparse-grid interpolant of a completed level (warm starts).
//! - [`runner`]: the pool, the cancel flag, events; results identical for any thread count.
//! - [`adaptive_run`]: a `grid.rule = "adaptive"` study, generation by generation.
//! - [`shard`]: `--shard K/N`, the points a runner owns.
//! - [`event`]: [`event::StudyEvent`] and what it carries.
//! - [`id`]: [`id::StudyId`] and [`id::FailedPoint`], shared by events, statistics and runner.
//! - [`store`]: the study directory.
//! - [`invocation`]: a `pulsescope study` command line as data (Slurm tasks, detached studies).
//! - [`stats`]: per-artery and per-group statistics, level by level.
//! - [`convergence`]: converged or not, per statistic: the hold-out error of each level's chaos
//!   at the next level's new points and the level-to-level change, against stated thresholds.
//! - [`surrogate`]: the last complete level's polynomial chaos evaluated at given inputs.
//!
//! Nothing here draws: the CLI and the workbench are two consumers of the events.

pub mod adaptive_run;
pub mod batch;
pub mod case;
pub mod convergence;
pub mod event;
pub mod id;
pub mod interpolant;
pub mod invocation;
pub mod record;
pub mod runner;
pub mod sample;
pub mod scan;
pub mod shard;
pub mod slurm;
pub mod stats;
pub mod store;
pub mod surrogate;

pub use crate::analysis::Qoi;
pub use case::{Case, CaseError, Input, Parameter};
pub use event::{Outcome, Plan, Progress, StudyEvent, Summary};
pub use id::{FailedPoint, StudyId};
pub use record::{SampleOutcome, SampleOutput, SampleRecord, Waveforms};
pub use runner::{run, run_shard, Shard, ShardError, Study, StudyError};
pub use stats::{
    ArteryInfo, ArteryStatistics, GroupStatistics, LevelStatistics, LevelStatus, QoiStatistics,
    StudyStatistics,
};
pub use store::{Manifest, SampleSink, Store, StoreError};
