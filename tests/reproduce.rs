//! `gaitlab reproduce --preset quick` end to end: every figure is a real PNG, the report names
//! every figure and every claim, and the metrics parse.

mod common;

use std::path::PathBuf;

use gaitlab::app::reproduce::assemble;
use gaitlab::app::reproduce_units::ReproducePlan;
use gaitlab::app::{merge, reproduce, BatchOptions, MergeOptions, Preset, ReproduceOptions};
use gaitlab::batch::{collect_finished, Plan, Store};

const FIGURES: [&str; 10] = [
    "fig07_convergence.png",
    "fig08_torque.png",
    "fig09_errors.png",
    "fig10_torques.png",
    "fig11_stairs_up_side.png",
    "fig12_stairs_up_top.png",
    "fig13_stairs_down_side.png",
    "fig14_stairs_down_top.png",
    "fig15_flat_top.png",
    "fig16_zmp.png",
];

fn out_dir() -> PathBuf {
    let nanos = std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).map_or(0, |d| d.as_nanos());
    std::env::temp_dir().join(format!("gaitlab-reproduce-{}-{nanos}", std::process::id()))
}

#[test]
fn quick_preset_writes_every_figure_metric_and_claim() {
    let out = out_dir();
    let options = ReproduceOptions {
        preset: Preset::Quick,
        out: out.clone(),
        seed: 1,
        live: None,
        plant: Default::default(),
        batch: Default::default(),
        robot: Default::default(),
        weights: Vec::new(),
    };
    let summary = reproduce(&options).expect("reproduce runs").expect("a run without --shard writes the outputs");

    for f in FIGURES {
        let bytes = std::fs::read(out.join(f)).unwrap_or_else(|e| panic!("{f}: {e}"));
        assert!(bytes.starts_with(b"\x89PNG\r\n\x1a\n"), "{f} is not a PNG");
        // A blank 1200 × 700 canvas compresses to about 3 KB; drawn axes, text and data do not.
        assert!(bytes.len() > 20_000, "{f} is only {} bytes: nearly empty", bytes.len());
    }

    let report = std::fs::read_to_string(out.join("report.md")).expect("report.md");
    for n in 7..=16 {
        assert!(report.contains(&format!("Fig. {n}")), "report.md does not mention Fig. {n}");
    }
    for f in FIGURES {
        assert!(report.contains(f), "report.md does not link {f}");
    }
    assert_eq!(summary.claims.len(), 6);
    // The controller claims rest on the held-out evaluation, never on one episode.
    for section in ["## The paper's controller claims", "## Robustness: who holds up better, per scenario"] {
        assert!(report.contains(section), "report.md lacks {section}");
    }
    // The pooled ANFFOPID-vs-MCIWO-NN columns of the robustness table are on ANFFOPID's row,
    // never on PID's or MCIWO-NN's.
    for scenario in ["nominal", "sensing"] {
        let row = |c: &str| {
            let start = format!("| {scenario} | {c} |");
            report.lines().find(|l| l.starts_with(&start)).unwrap_or_else(|| panic!("no row `{start}`")).to_owned()
        };
        assert!(row("anffopid").contains(" pairs, p = "), "{}", row("anffopid"));
        for other in ["pid", "mciwo-nn"] {
            assert!(row(other).ends_with("|  |  |"), "{}", row(other));
        }
    }
    for c in &summary.claims[2..] {
        assert!(c.evidence.contains("training runs") || c.evidence.contains("tests)"), "{}", c.evidence);
    }
    let evaluation: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("evaluate/evaluation.json")).unwrap()).unwrap();
    assert_eq!(evaluation["preset"], "quick");
    assert_eq!(evaluation["interrupted"], false);
    assert!(out.join("evaluate/report.md").is_file() && out.join("evaluate/worst-anffopid-nominal.rrd").is_file());
    for c in &summary.claims {
        assert!(report.contains(c.statement), "report.md lacks the claim `{}`", c.statement);
    }
    // Every weights file used says whether it was trained on the current code.
    assert!(report.contains("## Weights files and the current code"), "{report}");
    for f in ["assets/weights/anffopid.json", "assets/weights/mciwo-nn.json"] {
        assert!(report.contains(&format!("- `{f}`: ")), "report.md does not state {f}'s fingerprint");
    }
    // CMA-ES is in the comparison and has its own line beside the claims, which it does not
    // decide: the optimiser claims' evidence names the paper's five only.
    let comparison: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("report.json")).unwrap()).unwrap();
    let names: Vec<&str> =
        comparison["summaries"].as_array().unwrap().iter().map(|s| s["optimizer"].as_str().unwrap()).collect();
    assert_eq!(names, ["isma", "sma", "pso", "ga", "mciwo", "cmaes"]);
    let section = "## Beside the paper: ISMA against CMA-ES\n\nISMA against CMA-ES (not in the paper";
    assert!(report.contains(section), "report.md lacks the CMA-ES line: {report}");
    assert!(summary.versus_cmaes.contains("median best cost ISMA ") && summary.versus_cmaes.contains("leg torque"));
    for c in &summary.claims[..2] {
        assert!(!c.evidence.contains("CMA-ES"), "{}", c.evidence);
    }
    assert!(std::fs::read_to_string(out.join("rank_sum.csv")).unwrap().contains("\nisma,cmaes,"));

    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("metrics.json")).expect("metrics.json"))
            .expect("metrics.json parses");
    assert_eq!(json["interrupted"], false);
    assert_eq!(json["incomplete"].as_array().map(Vec::len), Some(0), "{}", json["incomplete"]);
    let episodes = json["episodes"].as_array().expect("an array of episodes");
    assert_eq!(episodes.len(), 6, "3 terrains × 2 controllers");
    let csv = std::fs::read_to_string(out.join("metrics.csv")).expect("metrics.csv");
    assert_eq!(csv.lines().count(), 7, "a header and one row per episode");
    for t in ["flat", "stairs-up", "stairs-down"] {
        assert!(out.join(format!("{t}.rrd")).is_file(), "{t}.rrd missing");
    }

    // Two shards (12 optimiser runs, 3 walks, 78 blocks of evaluation episodes) and a merge
    // write the same files.
    let (shards, merged) = (out_dir(), out_dir());
    let partial = out_dir();
    for index in 0..2 {
        let batch = BatchOptions { shard: Some(format!("{index}/2").parse().unwrap()), resume: false };
        let o = ReproduceOptions { out: shards.clone(), batch, ..options.clone() };
        assert!(reproduce(&o).unwrap().is_none(), "a shard returned the outputs");
        if index == 0 {
            partial_outputs_are_marked_incomplete(&shards, &partial);
        }
    }
    merge(&MergeOptions { dir: shards.clone(), out: Some(merged.clone()) }).unwrap();
    common::assert_same_outputs(&out, &merged);
    for d in [out, shards, merged, partial] {
        std::fs::remove_dir_all(d).ok();
    }
}

/// What an interrupted `reproduce` writes, from the units of shard 0/2 in `shards` (6 of the 12
/// optimiser runs, the flat and stairs-down walks, half the evaluation's blocks), into `out`:
/// the figures those units make, the pooled ones and every claim marked INCOMPLETE, metrics of
/// the two walks, and a report titled INTERRUPTED that names what is missing.
fn partial_outputs_are_marked_incomplete(shards: &std::path::Path, out: &std::path::Path) {
    let plan = ReproducePlan::new(Preset::Quick, 1, None, Default::default(), &Default::default(), &[]).unwrap();
    let finished = collect_finished(&plan, &Store::create(shards).unwrap()).unwrap();
    assert_eq!((finished.len(), plan.units().len()), (47, 93));
    std::fs::create_dir_all(out).unwrap();
    let summary = assemble(&plan, finished, out, None).unwrap();
    let report = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(report.starts_with("# gaitlab reproduce — paper section 6 — INTERRUPTED"), "{report}");
    assert!(report.contains("with 47 of its 93 units finished"), "{report}");
    assert!(summary.claims.iter().all(|c| c.incomplete.is_some()), "a claim on part of its units is not marked");
    assert!(report.contains("INCOMPLETE: 6 of 12 optimiser runs."), "{report}");
    // Shard 0/2 holds CMA-ES's run 0 and ISMA's: the CMA-ES line is there, and says it lacks runs.
    assert!(summary.versus_cmaes.starts_with("ISMA against CMA-ES"), "{}", summary.versus_cmaes);
    assert!(summary.versus_cmaes.ends_with("INCOMPLETE: 6 of 12 optimiser runs."), "{}", summary.versus_cmaes);
    assert_eq!(report.matches("so far — INCOMPLETE:").count(), 6, "{report}");
    assert!(report.contains("### stairs-up\n\nINCOMPLETE: not walked"), "{report}");
    for f in FIGURES {
        let stairs_up = f.contains("stairs_up");
        assert_eq!(out.join(f).is_file(), !stairs_up, "{f}");
        assert_eq!(report.contains(&format!("(`{f}`): INCOMPLETE, not drawn")), stairs_up, "{f}");
    }
    let walks: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("metrics.json")).unwrap()).unwrap();
    assert_eq!(walks["episodes"].as_array().unwrap().len(), 4, "2 walks × 2 controllers");
    assert_eq!(walks["interrupted"], true);
    let incomplete: Vec<&str> = walks["incomplete"].as_array().unwrap().iter().map(|v| v.as_str().unwrap()).collect();
    assert!(incomplete.contains(&"2 of 3 terrains walked"), "{incomplete:?}");
    let comparison: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("report.json")).unwrap()).unwrap();
    assert_eq!(comparison["interrupted"], true);
    let evaluation: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("evaluate/evaluation.json")).unwrap()).unwrap();
    assert_eq!(evaluation["interrupted"], true);
    assert!(!out.join("evaluate/worst-anffopid-nominal.rrd").exists(), "worst episodes of a partial evaluation");
}
