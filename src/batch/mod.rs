//! Sharded, resumable batches: a long command cut into deterministic units that any number of
//! processes (a Slurm job array, GNU parallel, one laptop after a reboot) compute into one
//! shared folder, and a merge that rebuilds from the unit files exactly what the command writes
//! in one process.
//!
//! The scheduler is the distributed engine; this module only
//! - names the work: a [`Plan`] lists its units by [`UnitId`] in a canonical order, all of one
//!   [`Experiment`] (command, preset, seed, settings);
//! - assigns it: `--shard I/N` takes the units at positions `I, I + N, I + 2N, …` ([`Shard`]);
//! - stores it: each finished unit is one file `DIR/units/<id>.<shard tag>.json` (plus any
//!   artifacts such as a recording), written to a temporary name and renamed, so a unit is
//!   wholly there or absent; the file carries its [`Provenance`] (code version, threads,
//!   shard, host, Slurm job, wall-clock times);
//! - resumes it: [`run_shard`] with `resume` skips finished units, so a killed run loses only
//!   the unit in flight;
//! - merges it: [`collect`] reads every unit back in canonical order after checking that the
//!   folder holds one experiment of one code version, no unit is missing (it names them), and
//!   duplicates agree.
//!
//! A command without `--shard` is shard 0/1: it writes the same unit files and then assembles
//! its outputs from them, through the code `gaitlab merge` runs, so a merged result and a
//! one-process result are the same by construction (and tests check it).
//!
//! # Adding a batch command
//! The three batch commands (`optimizers`, `reproduce`, `evaluate`) plug in without changes
//! here; `evaluate` (`crate::app::evaluate_units`) shows the pattern:
//! 1. A plan implements [`Plan`]: its [`Experiment`] holds the preset, seed and every setting
//!    that changes units (for `evaluate`: controllers, training runs, terrains, scenarios,
//!    episodes per scenario, plant and stabiliser, digests of the weights files and of the
//!    conditions as loaded); its units come in the order its outputs list them (`evaluate`:
//!    blocks of ≤ 10 episodes of one cell, `ep-push-stairs-up-anffopid-run2-003`); its
//!    `Outcome` is what the assembly needs (a block's episode rows). Artifacts are for what the
//!    assembly cannot recompute cheaply: `evaluate` re-runs its few worst episodes from their
//!    seeds rather than recording one per unit.
//! 2. Its assembly (statistics, report, figures, recordings) takes the [`Finished`] units in
//!    canonical order, and is what the command ends with and what `gaitlab merge` runs.
//! 3. The command layer adds one arm to `gaitlab merge`'s dispatch on
//!    [`Experiment::command`] and one to `gaitlab slurm`'s list of commands.

mod error;
pub mod exact;
mod plan;
mod shard;
mod store;
mod unit;

pub use error::{BatchError, Clash};
pub use plan::{collect, collect_finished, experiment_of, run_shard, Plan, RunSettings, ShardRun};
pub use shard::Shard;
pub use store::{Finished, Header, Pending, Store};
pub use unit::{Experiment, Provenance, UnitFile, UnitId, UNIT_FORMAT};
