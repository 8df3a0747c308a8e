//! The `gaitlab` command line. Only argument parsing lives here; every command is a function of
//! the library (`gaitlab::app`), so tests and other programs call the same code.

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Args, Parser, Subcommand};
use gaitlab::app;

mod help;

#[derive(Parser)]
#[command(
    name = "gaitlab",
    version,
    about = "ANFFOPID vs MCIWO-NN on an 18-DOF biped: simulate, train, compare, reproduce",
    after_help = help::GAITLAB
)]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
}

/// A live viewer for the recordings: a spawned one or a running one.
#[derive(Args, Clone, Default)]
struct LiveArgs {
    /// Start a Rerun viewer and stream to it.
    #[arg(long, conflicts_with = "connect")]
    spawn: bool,
    /// Stream to a running Rerun viewer (default URL when none is given).
    #[arg(long, num_args = 0..=1, default_missing_value = "")]
    connect: Option<String>,
}

impl LiveArgs {
    /// The sink: `file` if given, else the live viewer asked for, if any.
    fn sink(self, file: Option<PathBuf>) -> Option<app::Sink> {
        match (file, self.spawn, self.connect) {
            (Some(p), _, _) => Some(app::Sink::File(p)),
            (None, true, _) => Some(app::Sink::Spawn),
            (None, false, Some(url)) => Some(app::Sink::Connect((!url.is_empty()).then_some(url))),
            (None, false, None) => None,
        }
    }
}

/// Where a recording goes: a file, a spawned viewer, or a running viewer.
#[derive(Args, Clone, Default)]
struct RecordArgs {
    /// Write the Rerun recording to this `.rrd` file.
    #[arg(long, conflicts_with_all = ["spawn", "connect"])]
    out: Option<PathBuf>,
    #[command(flatten)]
    live: LiveArgs,
}

impl RecordArgs {
    fn sink(self) -> Option<app::Sink> {
        self.live.sink(self.out)
    }
}

/// The robot: the shipped biped unless told otherwise.
#[derive(Args, Clone, Default)]
struct RobotArgs {
    /// URDF file of the robot (default: the shipped biped, assets/biped.urdf).
    #[arg(long, conflicts_with = "robot")]
    urdf: Option<PathBuf>,
    /// A robot of the zoo, fetched once from PyPI's example-robot-data 6.0.0: g1, talos, icub, romeo, bolt.
    #[arg(long)]
    robot: Option<String>,
    /// A folder to look up `package://NAME/...` in, as DIR/NAME/... (repeatable; searched before
    /// ROS_PACKAGE_PATH and the folders above the URDF).
    #[arg(long = "package-dir", value_name = "DIR")]
    package_dirs: Vec<PathBuf>,
    /// Servo table of the robot (TOML; default: the shipped assets/servos.toml for the shipped
    /// biped, else servos from the URDF's effort and velocity limits).
    #[arg(long)]
    servos: Option<PathBuf>,
    /// Joint map (TOML) naming roles in place of the found ones (`gaitlab model
    /// --write-joint-map` writes the found one for editing).
    #[arg(long = "joint-map", value_name = "FILE")]
    joint_map: Option<PathBuf>,
    /// Links without <collision> elements collide with their <visual> geometry (meshes as convex
    /// hulls), for URDFs that give only visuals.
    #[arg(long = "visual-collision")]
    visual_collision: bool,
}

impl RobotArgs {
    fn source(self) -> app::RobotSource {
        app::RobotSource {
            urdf: self.urdf,
            robot: self.robot,
            package_dirs: self.package_dirs,
            servos: self.servos,
            joint_map: self.joint_map,
            visual_collision: self.visual_collision,
        }
    }
}

/// The plant and the stabiliser.
#[derive(Args, Clone)]
struct PlantArgs {
    /// Plant: real (servo envelopes, joint stops, sensors, latency) or ideal (the paper's).
    #[arg(long, default_value = "real")]
    plant: String,
    /// Balance stabiliser: on or off.
    #[arg(long, default_value = "on")]
    balance: String,
}

impl PlantArgs {
    fn choice(&self) -> anyhow::Result<app::PlantChoice> {
        app::PlantChoice::parse(&self.plant, &self.balance)
    }
}

/// `--shard` and `--resume` of the batch commands.
#[derive(Args, Clone, Default)]
struct BatchArgs {
    /// Compute only shard I of N (0-based) of the units, one file each in OUT/units;
    /// `gaitlab merge OUT` builds the outputs once every shard is done.
    #[arg(long, value_name = "I/N")]
    shard: Option<String>,
    /// Skip the units already finished in OUT (after a kill, a timeout, a failed shard).
    #[arg(long)]
    resume: bool,
}

impl BatchArgs {
    fn options(self) -> anyhow::Result<app::BatchOptions> {
        Ok(app::BatchOptions { shard: self.shard.as_deref().map(str::parse).transpose()?, resume: self.resume })
    }
}

/// The job array and merge job of `gaitlab slurm`.
#[derive(Args, Clone)]
struct SlurmArgs {
    /// Tasks of the job array, one shard of the units each.
    #[arg(long)]
    array_size: usize,
    /// Slurm partition (default: the cluster's default partition).
    #[arg(long)]
    partition: Option<String>,
    /// Time limit per task, HH:MM:SS or D-HH:MM:SS (default: the partition's).
    #[arg(long)]
    time: Option<String>,
    /// CPUs per task (its threads).
    #[arg(long, default_value_t = 1)]
    cpus_per_task: usize,
    /// Output folder of the command, on a file system the nodes share (scripts in OUT/slurm).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Submit the jobs with sbatch instead of printing the command.
    #[arg(long)]
    submit: bool,
}

impl SlurmArgs {
    fn options(self, job: app::SlurmJob, default_out: &str) -> app::SlurmOptions {
        app::SlurmOptions {
            job,
            out: self.out.unwrap_or_else(|| default_out.into()),
            array_size: self.array_size,
            partition: self.partition,
            time: self.time,
            cpus_per_task: self.cpus_per_task,
            submit: self.submit,
        }
    }
}

/// What `gaitlab evaluate` evaluates (everything but where the outputs go).
#[derive(Args, Clone)]
struct EvaluateArgs {
    /// Size: quick (≤ 1 min), default (30 nominal, 100 push, 10 other episodes per cell) or paper.
    #[arg(long, default_value = "default")]
    preset: String,
    /// Controller (repeat; default: pid, anffopid, mciwo-nn).
    #[arg(long)]
    controller: Vec<String>,
    /// Terrain (repeat; default: the three paper terrains).
    #[arg(long)]
    terrain: Vec<PathBuf>,
    /// Scenario: a shipped name or a TOML file (repeat; default: every shipped scenario).
    #[arg(long)]
    scenario: Vec<String>,
    /// Episodes per cell (overrides the preset).
    #[arg(long)]
    episodes: Option<u64>,
    /// Seed of episode 0 (episode k uses seed + k); must not overlap the training seeds.
    #[arg(long, default_value_t = app::evaluate::DEFAULT_SEED)]
    seed: u64,
    /// Weights of a controller, `CONTROLLER=FILE` (repeat; default: the shipped weights).
    #[arg(long, value_parser = parse_weights)]
    weights: Vec<(String, PathBuf)>,
    /// Shipped training runs per trained controller, 1-5 (default: quick 1, else 5).
    #[arg(long)]
    training_runs: Option<usize>,
    #[command(flatten)]
    plant: PlantArgs,
    #[command(flatten)]
    robot: RobotArgs,
}

impl EvaluateArgs {
    /// The options, writing into `out`.
    fn options(
        self,
        out: PathBuf,
        sink: Option<app::Sink>,
        batch: app::BatchOptions,
    ) -> anyhow::Result<app::EvaluateOptions> {
        Ok(app::EvaluateOptions {
            preset: self.preset.parse()?,
            controllers: self.controller,
            terrains: self.terrain,
            scenarios: self.scenario,
            episodes: self.episodes,
            seed: self.seed,
            weights: self.weights,
            training_runs: self.training_runs,
            out,
            sink,
            plant: self.plant.choice()?,
            batch,
            robot: self.robot.source(),
        })
    }
}

/// The commands `gaitlab slurm` can put on a cluster.
#[derive(Subcommand)]
enum SlurmCommand {
    /// `gaitlab optimizers` as a job array.
    #[command(after_help = help::SLURM_OPTIMIZERS)]
    Optimizers {
        /// Size: quick (seconds), default (minutes) or paper (hours).
        #[arg(long, default_value = "default")]
        preset: String,
        /// Runs per optimiser (overrides the preset).
        #[arg(long)]
        runs: Option<usize>,
        /// First seed (run r uses seed + r).
        #[arg(long, default_value_t = 1)]
        seed: u64,
        #[command(flatten)]
        robot: RobotArgs,
        #[command(flatten)]
        slurm: SlurmArgs,
    },
    /// `gaitlab reproduce` as a job array.
    #[command(after_help = help::SLURM_REPRODUCE)]
    Reproduce {
        /// Size of the optimiser comparison: quick, default or paper.
        #[arg(long, default_value = "default")]
        preset: String,
        /// First optimiser seed.
        #[arg(long, default_value_t = 1)]
        seed: u64,
        /// Weights of a contestant, `CONTROLLER=FILE` (repeat; default: the shipped weights,
        /// which are the shipped biped's: another robot needs its own, from `gaitlab train`).
        #[arg(long, value_parser = parse_weights)]
        weights: Vec<(String, PathBuf)>,
        #[command(flatten)]
        plant: PlantArgs,
        #[command(flatten)]
        robot: RobotArgs,
        #[command(flatten)]
        slurm: SlurmArgs,
    },
    /// `gaitlab evaluate` as a job array.
    #[command(after_help = help::SLURM_EVALUATE)]
    Evaluate {
        #[command(flatten)]
        evaluate: EvaluateArgs,
        #[command(flatten)]
        slurm: SlurmArgs,
    },
}

#[derive(Subcommand)]
enum Command {
    /// Print the robot model: joints in coordinate order, DOF, mass, centre of mass, links
    /// with their geometry, the feet, the robot map, and every file the URDF refers to.
    #[command(after_help = help::MODEL)]
    Model {
        #[command(flatten)]
        robot: RobotArgs,
        /// Write the robot map as found (or as overridden) to this TOML file, for editing.
        #[arg(long, value_name = "FILE")]
        write_joint_map: Option<PathBuf>,
        /// Print JSON instead of text.
        #[arg(long)]
        json: bool,
    },
    /// Run one episode of a controller on a terrain (`--controller hold`: stand any robot with
    /// every joint held).
    #[command(after_help = help::SIMULATE)]
    Simulate {
        #[command(flatten)]
        robot: RobotArgs,
        /// Terrain: a shipped name (flat, stairs-up, stairs-down, …) or a TOML file.
        #[arg(long, default_value = "flat")]
        terrain: PathBuf,
        /// Controller: pid, anffopid, mciwo-nn, or hold (stand with every joint held by a PD).
        #[arg(long, default_value = "pid")]
        controller: String,
        /// Controller parameters (JSON written by `gaitlab train`); default: the shipped weights.
        #[arg(long)]
        weights: Option<PathBuf>,
        /// Simulated time in seconds (default: the whole walk; 2 s for hold).
        #[arg(long, allow_negative_numbers = true)]
        duration: Option<f64>,
        /// Perturb the initial pose with this seed (every seed perturbs; default: the plan's
        /// exact pose).
        #[arg(long)]
        seed: Option<u64>,
        /// Write the episode metrics as JSON to this file.
        #[arg(long)]
        metrics: Option<PathBuf>,
        #[command(flatten)]
        plant: PlantArgs,
        /// Sensing-to-actuation latency in seconds, a whole number of 1 ms control periods
        /// (real plant; default 0.001).
        #[arg(long, allow_negative_numbers = true)]
        latency: Option<f64>,
        #[command(flatten)]
        record: RecordArgs,
    },
    /// Train a controller's parameters with an optimiser.
    #[command(after_help = help::TRAIN)]
    Train {
        /// Controller: anffopid, mciwo-nn or pid.
        #[arg(long)]
        controller: String,
        /// Optimiser: isma, sma, pso, ga, mciwo or cmaes (CMA-ES, not in the paper).
        #[arg(long, default_value = "isma")]
        optimizer: String,
        /// Terrain of the cost (repeat for several; default: all three).
        #[arg(long)]
        terrain: Vec<PathBuf>,
        /// Population size.
        #[arg(long, default_value_t = 10)]
        population: usize,
        /// Iterations.
        #[arg(long, default_value_t = 10)]
        iterations: usize,
        /// Optimiser seed.
        #[arg(long, default_value_t = 1)]
        seed: u64,
        /// Shorten every training episode to this many seconds.
        #[arg(long)]
        duration: Option<f64>,
        /// Weights file to write (JSON).
        #[arg(long)]
        out: PathBuf,
        #[command(flatten)]
        plant: PlantArgs,
        #[command(flatten)]
        robot: RobotArgs,
    },
    /// The optimiser comparison (Figs. 7-8: the paper's five and CMA-ES), or the optimisers on
    /// benchmark functions.
    #[command(after_help = help::OPTIMIZERS)]
    Optimizers {
        /// Size: quick (seconds), default (minutes) or paper (hours).
        #[arg(long, default_value = "default")]
        preset: String,
        /// Runs per optimiser (overrides the preset).
        #[arg(long)]
        runs: Option<usize>,
        /// Output folder.
        #[arg(long, default_value = "recordings/optimizers")]
        out: PathBuf,
        /// First seed (run r uses seed + r).
        #[arg(long, default_value_t = 1)]
        seed: u64,
        /// Run the benchmark functions instead of training ANFFOPID (writes no files).
        #[arg(long, conflicts_with_all = ["preset", "out", "rrd", "spawn", "connect", "shard", "resume", "urdf", "robot", "package_dirs"])]
        benchmark: bool,
        /// Benchmark function (e.g. rastrigin, shifted-f9; default: F1-F13 plain and shifted).
        #[arg(long)]
        function: Option<String>,
        /// Benchmark dimension [default: 30].
        #[arg(long)]
        dim: Option<usize>,
        /// Benchmark population [default: 30].
        #[arg(long)]
        population: Option<usize>,
        /// Benchmark iterations [default: 500].
        #[arg(long)]
        iterations: Option<usize>,
        /// Write the convergence recording to this `.rrd` file (default: OUT/optimizers.rrd).
        #[arg(long, conflicts_with_all = ["spawn", "connect"])]
        rrd: Option<PathBuf>,
        #[command(flatten)]
        live: LiveArgs,
        #[command(flatten)]
        batch: BatchArgs,
        #[command(flatten)]
        robot: RobotArgs,
    },
    /// ANFFOPID against MCIWO-NN (the shipped weights, or --weights), metrics side by side.
    #[command(after_help = help::COMPARE)]
    Compare {
        /// Terrain (repeat for several; default: all three).
        #[arg(long)]
        terrain: Vec<PathBuf>,
        /// Weights of a contestant, `CONTROLLER=FILE` (repeat; default: the shipped weights,
        /// which are the shipped biped's: another robot needs its own, from `gaitlab train`).
        #[arg(long, value_parser = parse_weights)]
        weights: Vec<(String, PathBuf)>,
        /// Metrics of every episode as JSON.
        #[arg(long)]
        metrics: Option<PathBuf>,
        #[command(flatten)]
        plant: PlantArgs,
        #[command(flatten)]
        robot: RobotArgs,
        #[command(flatten)]
        record: RecordArgs,
    },
    /// Reproduce the paper's section 6: Figs. 7-16 as PNGs, metrics, recordings and a report
    /// that checks each claim.
    #[command(after_help = help::REPRODUCE)]
    Reproduce {
        /// Size of the optimiser comparison: quick (seconds), default (minutes) or paper (hours).
        #[arg(long, default_value = "default")]
        preset: String,
        /// Output folder.
        #[arg(long, default_value = "recordings/reproduce")]
        out: PathBuf,
        /// First optimiser seed (run r uses seed + r).
        #[arg(long, default_value_t = 1)]
        seed: u64,
        /// Weights of a contestant, `CONTROLLER=FILE` (repeat; default: the shipped weights,
        /// which are the shipped biped's: another robot needs its own, from `gaitlab train`).
        #[arg(long, value_parser = parse_weights)]
        weights: Vec<(String, PathBuf)>,
        /// Stream the recordings to a viewer instead of writing them.
        #[command(flatten)]
        live: LiveArgs,
        #[command(flatten)]
        plant: PlantArgs,
        #[command(flatten)]
        robot: RobotArgs,
        #[command(flatten)]
        batch: BatchArgs,
    },
    /// Build the outputs of a sharded run from its unit files (DIR/units/*.json): the same
    /// files the command writes in one process.
    #[command(after_help = help::MERGE)]
    Merge {
        /// The folder the shards wrote.
        dir: PathBuf,
        /// Where the outputs go (default: DIR).
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Write (and with --submit, submit) a Slurm job array of a command's shards and a merge
    /// job that runs when every shard has succeeded.
    #[command(after_help = help::SLURM)]
    Slurm {
        #[command(subcommand)]
        command: SlurmCommand,
    },
    /// Held-out evaluation: every controller, terrain and scenario on seeds the training never
    /// saw; statistics, report, figures and the worst episodes' recordings.
    #[command(after_help = help::EVALUATE)]
    Evaluate {
        #[command(flatten)]
        evaluate: EvaluateArgs,
        /// Output folder.
        #[arg(long, default_value = "recordings/evaluate")]
        out: PathBuf,
        /// Stream the worst episodes' recordings to a viewer instead of writing them.
        #[command(flatten)]
        live: LiveArgs,
        #[command(flatten)]
        batch: BatchArgs,
    },
    /// Benchmarks: dynamics, controllers, simulation speed (with --urdf or --robot: that
    /// robot's loading time, ABA and standing rate).
    #[command(after_help = help::BENCH)]
    Bench {
        #[command(flatten)]
        robot: RobotArgs,
        /// Print JSON instead of text.
        #[arg(long)]
        json: bool,
    },
    /// Print the command reference as Markdown (docs/cli.md: `cargo run --release -- docs-cli > docs/cli.md`).
    #[command(hide = true)]
    DocsCli,
}

/// `CONTROLLER=FILE` of `evaluate --weights`.
fn parse_weights(s: &str) -> Result<(String, PathBuf), String> {
    match s.split_once('=') {
        Some((c, f)) if !c.is_empty() && !f.is_empty() => Ok((c.to_string(), PathBuf::from(f))),
        _ => Err(format!("`{s}` is not CONTROLLER=FILE")),
    }
}

fn main() -> ExitCode {
    // A closed pipe (`gaitlab model | head`) ends the program quietly, as for any Unix tool,
    // instead of a panic in println!.
    // SAFETY: setting a signal's disposition to its default before any thread starts.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) if !e.use_stderr() => e.exit(), // --help, --version
        Err(e) => {
            // One line, like every other gaitlab error (clap's own lines up to its usage, joined,
            // so that e.g. a missing argument's name stays); `--help` has the usage.
            let text = e.render().to_string();
            let line: Vec<&str> = text
                .lines()
                .map(str::trim)
                .take_while(|l| !l.starts_with("Usage:"))
                .filter(|l| !l.is_empty() && !l.starts_with("tip:") && !l.starts_with("For more information"))
                .collect();
            eprintln!("{} (see `gaitlab --help`)", line.join(" "));
            return ExitCode::from(2);
        }
    };
    let result = match cli.command {
        None => app::default_run(),
        Some(Command::Model { robot, write_joint_map, json }) => {
            app::model(&robot.source(), json, write_joint_map.as_deref())
        }
        Some(Command::Simulate {
            robot,
            terrain,
            controller,
            weights,
            duration,
            seed,
            metrics,
            plant,
            latency,
            record,
        }) => plant.choice().and_then(|plant| {
            app::simulate(&app::SimulateOptions {
                terrain,
                controller,
                weights,
                duration,
                seed,
                metrics,
                sink: record.sink(),
                plant,
                latency,
                robot: robot.source(),
            })
        }),
        Some(Command::Train {
            controller,
            optimizer,
            terrain,
            population,
            iterations,
            seed,
            duration,
            out,
            plant,
            robot,
        }) => plant.choice().and_then(|plant| {
            app::train(&app::TrainOptions {
                controller,
                optimizer,
                terrains: terrain,
                population,
                iterations,
                seed,
                duration,
                out,
                command: std::env::args().collect::<Vec<_>>().join(" "),
                plant,
                robot: robot.source(),
            })
        }),
        Some(Command::Optimizers {
            preset,
            runs,
            out,
            seed,
            benchmark,
            function,
            dim,
            population,
            iterations,
            rrd,
            live,
            batch,
            robot,
        }) => {
            // Checked here rather than with clap's `requires`, which let them through next to
            // the comparison's own options (`--preset quick --dim 5` ran the comparison).
            let benchmark_only = [
                ("--function", function.is_some()),
                ("--dim", dim.is_some()),
                ("--population", population.is_some()),
                ("--iterations", iterations.is_some()),
            ];
            if benchmark {
                app::benchmarks(&app::BenchmarkOptions {
                    function,
                    dim: dim.unwrap_or(30),
                    runs: runs.unwrap_or(10),
                    population: population.unwrap_or(30),
                    iterations: iterations.unwrap_or(500),
                    seed,
                })
            } else if let Some((flag, _)) = benchmark_only.iter().find(|(_, given)| *given) {
                Err(anyhow::anyhow!("{flag} is a benchmark option: --benchmark is required with it"))
            } else {
                let sink = live.sink(rrd);
                preset.parse().and_then(|preset| {
                    let batch = batch.options()?;
                    let plant = app::PlantChoice::default();
                    let robot = robot.source();
                    app::optimizers(&app::OptimizersOptions { preset, runs, out, seed, sink, plant, batch, robot })
                        .map(drop)
                })
            }
        }
        Some(Command::Compare { terrain, weights, metrics, plant, robot, record }) => {
            let sink = record.sink().or_else(|| Some(app::Sink::File(app::compare::DEFAULT_RECORDING.into())));
            plant.choice().and_then(|plant| {
                let robot = robot.source();
                app::compare(&app::CompareOptions { terrains: terrain, sink, metrics, plant, robot, weights }).map(drop)
            })
        }
        Some(Command::Reproduce { preset, out, seed, weights, live, plant, robot, batch }) => {
            let live = live.sink(None);
            plant.choice().and_then(|plant| {
                preset.parse().and_then(|preset| {
                    let batch = batch.options()?;
                    let robot = robot.source();
                    let o = app::ReproduceOptions { preset, out, seed, live, plant, batch, robot, weights };
                    app::reproduce(&o).map(drop)
                })
            })
        }
        Some(Command::Merge { dir, out }) => app::merge(&app::MergeOptions { dir, out }),
        Some(Command::Slurm { command }) => match command {
            SlurmCommand::Optimizers { preset, runs, seed, robot, slurm } => preset.parse().and_then(|preset| {
                let job = app::SlurmJob::Optimizers { preset, runs, seed, robot: robot.source() };
                app::slurm(&slurm.options(job, "recordings/optimizers")).map(drop)
            }),
            SlurmCommand::Reproduce { preset, seed, weights, plant, robot, slurm } => {
                plant.choice().and_then(|plant| {
                    preset.parse().and_then(|preset| {
                        let job = app::SlurmJob::Reproduce { preset, seed, plant, robot: robot.source(), weights };
                        app::slurm(&slurm.options(job, "recordings/reproduce")).map(drop)
                    })
                })
            }
            SlurmCommand::Evaluate { evaluate, slurm } => {
                let out = slurm.out.clone().unwrap_or_else(|| "recordings/evaluate".into());
                evaluate.options(out, None, app::BatchOptions::default()).and_then(|o| {
                    let job = app::SlurmJob::Evaluate(Box::new(o));
                    app::slurm(&slurm.options(job, "recordings/evaluate")).map(drop)
                })
            }
        },
        Some(Command::Evaluate { evaluate, out, live, batch }) => batch
            .options()
            .and_then(|batch| evaluate.options(out, live.sink(None), batch))
            .and_then(|o| app::evaluate(&o).map(drop)),
        Some(Command::Bench { robot, json }) => {
            let source = robot.source();
            if source.is_biped() && source.package_dirs.is_empty() {
                app::bench(json)
            } else {
                app::bench::bench_robot(&source, json)
            }
        }
        Some(Command::DocsCli) => {
            print!("{}", clap_markdown::help_markdown::<Cli>());
            Ok(())
        }
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) if e.is::<app::Interrupted>() => {
            eprintln!("{e}");
            ExitCode::from(app::INTERRUPTED_EXIT)
        }
        Err(e) => {
            eprintln!("error: {}", app::error_line(&e));
            ExitCode::FAILURE
        }
    }
}

#[cfg(test)]
mod tests {
    use clap::{CommandFactory, Parser};

    /// clap's own consistency checks (unique names, valid conflicts and requirements), which
    /// otherwise only run, as a panic, when a debug build parses that subcommand.
    #[test]
    fn the_command_line_passes_claps_debug_checks() {
        super::Cli::command().debug_assert();
    }

    /// Every example that ends a help text (`after_help`, of every command and subcommand)
    /// parses as a gaitlab command line, so a renamed or removed flag cannot leave one stale.
    #[test]
    fn every_help_example_parses() {
        fn examples(c: &clap::Command, out: &mut Vec<String>) {
            out.extend(c.get_after_help().map(|h| h.to_string()));
            for s in c.get_subcommands() {
                examples(s, out);
            }
        }
        let mut texts = Vec::new();
        examples(&super::Cli::command(), &mut texts);
        let mut parsed = 0;
        for line in texts.iter().flat_map(|t| t.lines()) {
            // A command up to its comment, pipe or redirection; `cargo run --release -- ARGS`
            // is `gaitlab ARGS`.
            let words: Vec<&str> = line.split_whitespace().take_while(|w| !["#", "|", ">"].contains(w)).collect();
            let args: Vec<&str> = match (words.first(), words.iter().position(|w| *w == "--")) {
                (Some(&"gaitlab"), _) => words.clone(),
                (Some(&"cargo"), Some(dashes)) => {
                    std::iter::once("gaitlab").chain(words[dashes + 1..].iter().copied()).collect()
                }
                _ => continue,
            };
            if let Err(e) = super::Cli::try_parse_from(&args) {
                panic!("the help example `{}` does not parse: {e}", line.trim());
            }
            parsed += 1;
        }
        // Two or three examples per command and subcommand (14 of them) parse.
        assert!(parsed >= 28, "only {parsed} examples parsed");
    }
}
