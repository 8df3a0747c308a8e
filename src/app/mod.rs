//! The commands of the `gaitlab` binary, as library functions (the binary only parses
//! arguments), so tests and other programs run exactly what the command line runs.

pub mod bench;
pub mod compare;
pub mod evaluate;
pub mod inputs;
pub mod model_info;
pub mod optimizers;
pub mod output;
pub mod progress;
pub mod reproduce;
pub mod simulate;
pub mod train;

pub use crate::record::Sink;
pub use bench::bench;
pub use compare::{compare, default_run, CompareOptions};
pub use evaluate::{evaluate, EvaluateOptions};
pub use model_info::model;
pub use optimizers::{benchmarks, optimizers, BenchmarkOptions, OptimizersOptions, Preset};
pub use reproduce::{reproduce, ReproduceOptions, ReproduceSummary};
pub use simulate::{simulate, SimulateOptions};
pub use train::{train, TrainOptions};
