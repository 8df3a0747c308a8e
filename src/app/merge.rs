//! `gaitlab merge DIR [--out DIR2]`: the outputs of a sharded run, built from its unit files
//! with the code the unsharded command ends with, so they are the same files.

use std::path::{Path, PathBuf};

use anyhow::{bail, Context, Result};

use super::evaluate;
use super::evaluate_units::EvaluatePlan;
use super::optimizer_runs::OptimizerRuns;
use super::optimizers;
use super::output::check_writable_dir;
use super::reproduce::assemble;
use super::reproduce_units::ReproducePlan;
use super::robot::{check_unchanged_robot, RobotSource};
use super::train::CODE_VERSION;
use crate::batch::{collect, experiment_of, Plan, Store};
use crate::train::RunOutcome;

/// Options of `gaitlab merge`.
#[derive(Clone, Debug)]
pub struct MergeOptions {
    /// The folder the shards wrote (`DIR/units/*.json`).
    pub dir: PathBuf,
    /// Where the outputs go (default: `dir`).
    pub out: Option<PathBuf>,
}

/// Checks every unit in `o.dir` (one experiment, one code version, none missing, duplicates
/// agreeing) and only then writes the command's outputs.
pub fn merge(o: &MergeOptions) -> Result<()> {
    let store = Store::existing(&o.dir)?;
    let (experiment, version) = experiment_of(&store)?;
    let out = o.out.clone().unwrap_or_else(|| o.dir.clone());
    let absolute = |p: &Path| std::path::absolute(p).unwrap_or_else(|_| p.to_owned());
    if absolute(&out).starts_with(absolute(&o.dir.join("units"))) {
        bail!(
            "--out `{}` is inside the unit folder of `{}`: outputs there would read as foreign units",
            out.display(),
            o.dir.display()
        );
    }
    // The robot is rebuilt from its recorded files: one that is gone is named as the units'.
    let robot = RobotSource::of_experiment(&experiment)?;
    if !robot.is_biped() {
        robot.load().with_context(|| format!("the robot the units in `{}` were made with", o.dir.display()))?;
    }
    let units = match experiment.command.as_str() {
        "optimizers" => {
            let plan = OptimizerRuns::of(&experiment)?;
            check_unchanged_robot(&o.dir, &experiment, plan.experiment())?;
            let finished = collect(&plan, &store)?;
            check_writable_dir(&out)?;
            let outcomes: Vec<RunOutcome> = finished.into_iter().map(|f| f.outcome).collect();
            optimizers::assemble(&plan, &outcomes, &out, None)?;
            plan.units().len()
        }
        "reproduce" => {
            let plan = ReproducePlan::of(&experiment)?;
            check_unchanged_robot(&o.dir, &experiment, plan.experiment())?;
            let finished = collect(&plan, &store)?;
            check_writable_dir(&out)?;
            assemble(&plan, finished, &out, None)?;
            plan.units().len()
        }
        "evaluate" => {
            let plan = EvaluatePlan::of(&experiment)?;
            check_unchanged_robot(&o.dir, &experiment, plan.experiment())?;
            let finished = collect(&plan, &store)?;
            check_writable_dir(&out)?;
            evaluate::assemble(&plan, finished, &out, None, true)?;
            plan.units().len()
        }
        other => bail!("`{}` holds units of `{other}`, which this gaitlab cannot merge", o.dir.display()),
    };
    println!("\nmerged {units} units of `{experiment}` ({version}) from {} into {}", o.dir.display(), out.display());
    if version != CODE_VERSION {
        eprintln!("note: the units were computed by `{version}`; this `{CODE_VERSION}` assembled the outputs");
    }
    Ok(())
}
