//! The `gaitlab` command line. Only argument parsing lives here; every command is a function of
//! the library (`gaitlab::app`), so tests and other programs call the same code.

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Args, Parser, Subcommand};
use gaitlab::app;

#[derive(Parser)]
#[command(name = "gaitlab", version, about = "ANFFOPID vs MCIWO-NN on an 18-DOF biped: simulate, train, compare, reproduce")]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
}

/// Where a recording goes: a file, a spawned viewer, or a running viewer.
#[derive(Args, Clone, Default)]
struct RecordArgs {
    /// Write the Rerun recording to this `.rrd` file.
    #[arg(long, conflicts_with_all = ["spawn", "connect"])]
    out: Option<PathBuf>,
    /// Start a Rerun viewer and stream to it.
    #[arg(long, conflicts_with = "connect")]
    spawn: bool,
    /// Stream to a running Rerun viewer (default URL when none is given).
    #[arg(long, num_args = 0..=1, default_missing_value = "")]
    connect: Option<String>,
}

impl RecordArgs {
    fn sink(self) -> Option<app::Sink> {
        match (self.out, self.spawn, self.connect) {
            (Some(p), _, _) => Some(app::Sink::File(p)),
            (None, true, _) => Some(app::Sink::Spawn),
            (None, false, Some(url)) => Some(app::Sink::Connect((!url.is_empty()).then_some(url))),
            (None, false, None) => None,
        }
    }
}

#[derive(Subcommand)]
enum Command {
    /// Print the robot model: joints in coordinate order, DOF, mass, centre of mass.
    Model {
        /// URDF file (default: the built-in biped, assets/biped.urdf).
        #[arg(long)]
        urdf: Option<PathBuf>,
        /// Print JSON instead of text.
        #[arg(long)]
        json: bool,
    },
    /// Run one episode of a controller on a terrain.
    Simulate {
        /// Terrain TOML file.
        #[arg(long, default_value = "terrains/flat.toml")]
        terrain: PathBuf,
        /// Controller: pid, anffopid or mciwo-nn.
        #[arg(long, default_value = "pid")]
        controller: String,
        /// Controller parameters (JSON written by `gaitlab train`); default: the shipped weights.
        #[arg(long)]
        weights: Option<PathBuf>,
        /// Simulated time in seconds (default: the whole walk).
        #[arg(long)]
        duration: Option<f64>,
        /// Seed of the initial-pose perturbation (0 = none).
        #[arg(long, default_value_t = 0)]
        seed: u64,
        /// Write the episode metrics as JSON to this file.
        #[arg(long)]
        metrics: Option<PathBuf>,
        #[command(flatten)]
        record: RecordArgs,
    },
    /// Benchmarks: dynamics, controllers, simulation speed.
    Bench {
        /// Print JSON instead of text.
        #[arg(long)]
        json: bool,
    },
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        None => app::default_run(),
        Some(Command::Model { urdf, json }) => app::model(urdf.as_deref(), json),
        Some(Command::Simulate { terrain, controller, weights, duration, seed, metrics, record }) => {
            app::simulate(&app::SimulateOptions {
                terrain,
                controller,
                weights,
                duration,
                seed,
                metrics,
                sink: record.sink(),
            })
        }
        Some(Command::Bench { json }) => app::bench(json),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::FAILURE
        }
    }
}
