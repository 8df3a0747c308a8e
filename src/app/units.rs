//! `--shard` and `--resume` for the batch commands: runs a [`Plan`]'s units into the output
//! folder, and hands the finished units back for the command to assemble its outputs.

use std::path::Path;

use anyhow::Result;

use super::progress::bar;
use crate::batch::{collect, run_shard, Finished, Plan, RunSettings, Shard, Store, UnitId};

/// The code version recorded in every unit file.
pub const CODE_VERSION: &str = concat!("gaitlab ", env!("CARGO_PKG_VERSION"));

/// How a batch command splits and resumes its work.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct BatchOptions {
    /// Compute only this shard's units (`--shard I/N`); `None`: all of them, then the outputs.
    pub shard: Option<Shard>,
    /// Skip units already finished in the output folder (`--resume`).
    pub resume: bool,
}

/// Runs the units of `plan` that `o` selects into `out/units`, after printing how many there
/// are and `seconds(units)`, their expected time. Without `--shard`, returns every
/// unit of the experiment read back from its file, for the command to build its outputs from
/// (what `gaitlab merge` does too); with `--shard`, says what the shard did and returns `None`.
pub fn run_units<P: Plan>(
    plan: &P,
    out: &Path,
    o: BatchOptions,
    label: &str,
    seconds: &dyn Fn(&[&UnitId]) -> f64,
) -> Result<Option<Vec<Finished<P::Outcome>>>> {
    let store = Store::create(out)?;
    let shard = o.shard.unwrap_or(Shard::ALL);
    let pb = bar(0, label, "units");
    let on_start = |todo: &[&UnitId], skipped: usize| {
        let of_shard = o.shard.map_or(String::new(), |s| format!(" of shard {s}"));
        let resumed = if skipped > 0 { format!(" ({skipped} finished ones skipped)") } else { String::new() };
        let threads = rayon::current_num_threads();
        // `suspend`, not `println`: a hidden bar (no terminal, as in a batch job) prints nothing.
        pb.suspend(|| {
            println!("{} units{of_shard} to compute{resumed}, about {:.0} s on {threads} threads", todo.len(), seconds(todo))
        });
        pb.set_length(todo.len() as u64);
    };
    let on_unit = |unit: &UnitId, k: usize| {
        pb.set_position(k as u64);
        pb.set_message(unit.to_string());
    };
    let settings =
        RunSettings { shard, resume: o.resume, code_version: CODE_VERSION, stop: None, on_start: &on_start, on_unit: &on_unit };
    let done = run_shard(plan, &store, &settings)?;
    pb.finish_and_clear();
    if o.shard.is_none() {
        return Ok(Some(collect(plan, &store)?));
    }
    println!(
        "shard {shard} of `{}`: {} of its {} units computed, {} skipped as finished; {} of {} units are in {}",
        plan.experiment(),
        done.ran.len(),
        done.owned,
        done.skipped.len(),
        done.finished_in_folder,
        done.total,
        store.dir().join("units").display()
    );
    if done.finished_in_folder == done.total {
        println!("every unit is finished: `gaitlab merge {}` writes the results", out.display());
    }
    Ok(None)
}
