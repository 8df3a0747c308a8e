//! Snapshot tests of logged metrics: quick deterministic episodes and a quick optimiser run.
//! Floats are rounded to 6 significant digits, so the snapshots hold across libm versions while
//! any change of behaviour shows up. Update deliberately with `INSTA_UPDATE=always`.

use std::path::Path;

use gaitlab::app::inputs::{effort_limits, load_model, load_terrain};
use gaitlab::app::simulate::plan_for;
use gaitlab::app::train::Walks;
use gaitlab::app::PlantChoice;
use gaitlab::control::params::ControllerKind;
use gaitlab::optim::benchmark::Problem;
use gaitlab::optim::{run, Budget, OptimizerKind};
use gaitlab::sim::{Episode, PlantKind};
use gaitlab::train::compare_optimizers;
use serde_json::Value;

#[path = "common/rounding.rs"]
mod rounding;
use rounding::round;

/// The paper's plant without the stabiliser: these snapshots predate the real plant, and must
/// not move when it changes.
const IDEAL: PlantChoice = PlantChoice { plant: PlantKind::Ideal, balance: false };

fn episode(terrain: &str, kind: ControllerKind, seconds: f64, seed: Option<u64>, plant: PlantChoice) -> Value {
    let model = load_model(None).unwrap();
    let terrain = load_terrain(Path::new(terrain)).unwrap();
    let plan = plan_for(&terrain, &model).unwrap();
    let params = kind.preset();
    let mut c = kind.build(&params, &effort_limits(&model)).unwrap();
    let config = plant.config(Some(seconds));
    let m = Episode::new(&model, &terrain, &plan, &config).unwrap().run(c.as_mut(), seed, &mut (), None).unwrap();
    round(serde_json::to_value(m).unwrap())
}

#[test]
fn pid_on_flat_ground() {
    insta::assert_json_snapshot!(episode("flat", ControllerKind::Pid, 3.0, None, IDEAL));
}

#[test]
fn pid_on_flat_ground_real_plant_stabilised() {
    insta::assert_json_snapshot!(episode("flat", ControllerKind::Pid, 3.0, Some(3), PlantChoice::default()));
}

#[test]
fn anffopid_up_the_stairs() {
    insta::assert_json_snapshot!(episode("stairs-up", ControllerKind::Anffopid, 3.0, Some(1), IDEAL));
}

#[test]
fn mciwo_nn_down_the_stairs() {
    insta::assert_json_snapshot!(episode("stairs-down", ControllerKind::MciwoNn, 3.0, Some(2), IDEAL));
}

#[test]
fn isma_on_the_shifted_sphere() {
    let problem = Problem::new("shifted-sphere".parse().unwrap(), 5, 0).unwrap();
    let objective = |x: &[f64]| problem.cost(x);
    let r = run(OptimizerKind::Isma, &objective, &problem.bounds(), Budget { population: 8, iterations: 10 }, 42, None)
        .unwrap();
    insta::assert_json_snapshot!(round(
        serde_json::json!({ "best_cost": r.best_cost, "best_per_iteration": r.best_per_iteration })
    ));
}

#[test]
fn quick_optimizer_comparison_on_anffopid() {
    let walks = Walks::load(&["flat".into()]).unwrap();
    let cost = walks.cost(ControllerKind::Anffopid, Some(1.5), IDEAL);
    let report = compare_optimizers(
        &cost,
        &OptimizerKind::ALL,
        Budget { population: 3, iterations: 2 },
        2,
        7,
        &|_, _| {},
        &|| false,
    )
    .unwrap();
    // The study is the paper's five and CMA-ES: a row, its tests against the others and the
    // line on ISMA against it, which stays out of the paper's verdict.
    let names: Vec<&str> = report.summaries.iter().map(|s| s.optimizer.as_str()).collect();
    assert_eq!(names, OptimizerKind::ALL.map(OptimizerKind::name));
    assert!(report.rank_sum.iter().any(|t| (t.a.as_str(), t.b.as_str()) == ("isma", "cmaes")));
    assert!(report.versus_cmaes.as_deref().is_some_and(|l| l.starts_with("ISMA against CMA-ES")));
    assert!(!report.verdict.contains("CMA"), "{}", report.verdict);
    insta::assert_json_snapshot!(round(serde_json::to_value(&report).unwrap()));
}
