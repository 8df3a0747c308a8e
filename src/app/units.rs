//! `--shard` and `--resume` for the batch commands: runs a [`Plan`]'s units into the output
//! folder, and hands the finished units back for the command to assemble its outputs.

use std::path::Path;

use anyhow::Result;

use super::interrupt::{interrupt_flag, interrupted, Interrupted};
use super::output::count;
use super::progress::bar;
use super::train::CODE_VERSION;
use crate::batch::{run_shard, BatchError, Finished, Plan, RunSettings, Shard, Store, UnitId};

/// How a batch command splits and resumes its work.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct BatchOptions {
    /// Compute only this shard's units (`--shard I/N`); `None`: all of them, then the outputs.
    pub shard: Option<Shard>,
    /// Skip units already finished in the output folder (`--resume`).
    pub resume: bool,
}

/// What [`run_units`] leaves for the command to do.
pub enum Ran<T> {
    /// Every unit, read back from its file: the command writes its outputs from them.
    Complete(Vec<Finished<T>>),
    /// Ctrl-C stopped the run (no `--shard`): the units finished so far, in canonical order, for
    /// the command's partial outputs, and the error to end with.
    Interrupted(Vec<Finished<T>>, Interrupted),
    /// A shard's units are done: the outputs come with `gaitlab merge`.
    Shard,
}

/// Runs the units of `plan` that `o` selects into `out/units`, after printing how many there
/// are and `seconds(units)`, an estimate of their time. Ctrl-C stops it after the unit in flight
/// (which is lost: a cut unit is no result), keeping every finished unit.
pub fn run_units<P: Plan>(
    plan: &P,
    out: &Path,
    o: BatchOptions,
    label: &str,
    seconds: &dyn Fn(&[&UnitId]) -> f64,
) -> Result<Ran<P::Outcome>> {
    let flag = interrupt_flag()?;
    let store = Store::create(out)?;
    // Units of another robot: one line naming both robots, before the batch layer's check of
    // every setting (which would show the robot's files only as differing settings).
    let found = store.scan()?.into_iter().next().map(|h| h.experiment);
    super::robot::check_same_robot(store.dir(), found.as_ref(), plan.experiment())?;
    let shard = o.shard.unwrap_or(Shard::ALL);
    let pb = bar(0, label, "units");
    let on_start = |todo: &[&UnitId], skipped: usize| {
        let of_shard = o.shard.map_or(String::new(), |s| format!(" of shard {s}"));
        let resumed = if skipped > 0 { format!(" ({skipped} finished ones skipped)") } else { String::new() };
        let threads = rayon::current_num_threads();
        // `suspend`, not `println`: a hidden bar (no terminal, as in a batch job) prints nothing.
        pb.suspend(|| {
            println!(
                "{}{of_shard} to compute{resumed}, about {:.0} s on {} (walks timed to their end; falls end some \
                 early)",
                count(todo.len() as u64, "unit"),
                // `+ 0.0`: no "-0 s" when nothing is left.
                seconds(todo) + 0.0,
                count(threads as u64, "thread")
            )
        });
        pb.set_length(todo.len() as u64);
    };
    let on_unit = |unit: &UnitId, k: usize| {
        pb.set_position(k as u64);
        pb.set_message(unit.to_string());
    };
    let settings = RunSettings {
        shard,
        resume: o.resume,
        code_version: CODE_VERSION,
        stop: Some(&flag),
        on_start: &on_start,
        on_unit: &on_unit,
    };
    let result = run_shard(plan, &store, &settings);
    pb.finish_and_clear();
    let done = match result {
        Ok(done) => done,
        // Stopped between units, or the unit in flight cut short by the same Ctrl-C.
        Err(e) if matches!(e, BatchError::Interrupted { .. }) || interrupted() => {
            let finished = store.finished(plan.experiment(), CODE_VERSION)?.len();
            let total = plan.units().len();
            let e = Interrupted(format!(
                "{finished} of the {total} units are finished in {} (the one in flight is lost); \
                 the same command with --resume continues",
                store.dir().join("units").display()
            ));
            if o.shard.is_some() {
                return Err(e.into());
            }
            return Ok(Ran::Interrupted(crate::batch::collect_finished(plan, &store)?, e));
        }
        Err(e) => return Err(e.into()),
    };
    if o.shard.is_none() {
        return Ok(Ran::Complete(crate::batch::collect(plan, &store)?));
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
    Ok(Ran::Shard)
}

/// `seconds` for [`run_units`] from each unit's seconds on one core (`per_unit`, in the order of
/// `units`), shared over this process's threads.
pub fn estimate(units: &[UnitId], per_unit: Vec<f64>) -> impl Fn(&[&UnitId]) -> f64 + '_ {
    let threads = rayon::current_num_threads() as f64;
    move |todo: &[&UnitId]| {
        todo.iter().filter_map(|u| units.iter().position(|x| x == *u)).map(|k| per_unit[k]).sum::<f64>() / threads
    }
}
