//! The commands of the `gaitlab` binary, as library functions (the binary only parses
//! arguments), so tests and other programs run exactly what the command line runs.

pub mod bench;
pub mod compare;
pub mod evaluate;
pub mod evaluate_units;
pub mod inputs;
pub mod interrupt;
pub mod merge;
pub mod model_info;
pub mod optimizer_runs;
pub mod optimizers;
pub mod output;
pub mod progress;
pub mod reproduce;
pub mod reproduce_units;
pub mod robot;
pub mod simulate;
pub mod slurm;
pub mod train;
pub mod units;
pub mod weights_check;

pub use crate::record::Sink;
pub use bench::bench;
pub use compare::{compare, default_run, CompareOptions};
pub use evaluate::{evaluate, EvaluateOptions, EvaluationResult};
pub use inputs::PlantChoice;
pub use interrupt::{Interrupted, INTERRUPTED_EXIT};
pub use merge::{merge, MergeOptions};
pub use model_info::model;
pub use optimizers::{benchmarks, optimizers, BenchmarkOptions, OptimizersOptions, Preset};
pub use reproduce::{reproduce, ReproduceOptions, ReproduceSummary};
pub use robot::RobotSource;
pub use simulate::{simulate, SimulateOptions};
pub use slurm::{slurm, SlurmJob, SlurmOptions};
pub use train::{train, TrainOptions};
pub use units::BatchOptions;

/// The one-line message of a command's error: the context chain joined by `: `, each cause
/// once. Typed errors that already print their cause (`cannot read …: No such file or
/// directory`) also expose it as their `source()`, which anyhow's `{:#}` would print again.
pub fn error_line(e: &anyhow::Error) -> String {
    let mut line = String::new();
    for cause in e.chain() {
        let text = cause.to_string();
        if !line.contains(&text) {
            if !line.is_empty() {
                line.push_str(": ");
            }
            line.push_str(&text);
        }
    }
    line
}

#[cfg(test)]
mod tests {

    #[test]
    fn each_cause_is_printed_once() {
        let io = std::fs::read("/nonexistent/gaitlab.toml").unwrap_err();
        let os = io.to_string();
        let typed = crate::terrain::TerrainError::Io { path: "/nonexistent/gaitlab.toml".into(), source: io };
        let e = anyhow::Error::new(typed).context("loading the terrain");
        let line = super::error_line(&e);
        assert_eq!(line.matches(&os).count(), 1, "{line}");
        assert!(line.starts_with("loading the terrain: cannot read terrain file /nonexistent/gaitlab.toml"), "{line}");
    }
}
