//! `gaitlab bench`: speed of the dynamics, the controllers and the simulation, on one core.
//!
//! Each figure is the median over 7 batches of the per-call time, so one busy moment of the
//! machine does not move it. Targets (issue tracker): ABA ≤ 5 µs, CRBA ≤ Pinocchio's 1.09 µs,
//! ANFFOPID ≤ 1.5 µs per step, a standing episode ≥ 100 000 steps per second, the ANFFOPID
//! flat walk ≥ 200 000.
//!
//! The walks run on one plan, so after the first episode its [`crate::gait::PlannedIk`] table
//! is built (the standing episodes build it): the walk rates are those of a training run's or
//! an evaluation's episodes, which all share their plans' tables.

use std::hint::black_box;
use std::time::Instant;

use anyhow::Result;
use nalgebra::DVector;
use serde::Serialize;

use rayon::prelude::*;

use super::inputs::{build_controller, controller_params, load_model, load_terrain, load_terrain_for, PlantChoice};
use super::robot::RobotSource;
use super::simulate::{episode, open_recording, plan_for};
use super::train::Walks;
use crate::algorithm::{aba, crba, rnea};
use crate::control::params::ControllerKind;
use crate::control::ControlInput;
use crate::model::{Data, Model};
use crate::optim::{self, Bounds, Budget, OptimizerKind};
use crate::record::Sink;
use crate::sim::{Episode, EpisodeConfig, PlantKind};

/// The benchmark results (`gaitlab bench --json`).
#[derive(Debug, Serialize)]
pub struct BenchReport {
    /// µs per RNEA call on the biped.
    pub rnea_us: f64,
    /// µs per CRBA call.
    pub crba_us: f64,
    /// µs per ABA call.
    pub aba_us: f64,
    /// µs per controller step (all 18 joints), PID; the trained controllers with their shipped
    /// weights.
    pub pid_step_us: f64,
    /// µs per controller step, ANFFOPID (1024-sample fractional memory, the default
    /// sum-of-exponentials evaluation).
    pub anffopid_step_us: f64,
    /// µs per controller step, MCIWO-NN.
    pub mciwo_nn_step_us: f64,
    /// Simulation steps per second of a standing episode (PID, flat floor, no recording) on
    /// the real plant with the stabiliser (the default).
    pub steps_per_second: f64,
    /// The same on the ideal plant without the stabiliser.
    pub steps_per_second_ideal: f64,
    /// What the real plant costs (servo envelopes, stops, sensing, latency; stabiliser off):
    /// 1 − (ideal step time / real step time), in the thread's CPU time.
    pub realism_cost: f64,
    /// What the stabiliser adds on the real plant: 1 − (step time off / step time on).
    pub stabilizer_cost: f64,
    /// Simulated seconds per wall-clock second of that episode.
    pub real_time_factor: f64,
    /// Simulation steps per second of the whole flat walk (no recording), PID preset.
    pub walk_steps_per_second_pid: f64,
    /// The same with ANFFOPID (shipped weights).
    pub walk_steps_per_second_anffopid: f64,
    /// The same with MCIWO-NN (shipped weights).
    pub walk_steps_per_second_mciwo_nn: f64,
    /// Extra CPU time of the simulation thread when a 60 s episode (the walk, then standing)
    /// is recorded to a file, as a fraction of the unrecorded episode's: what recording costs
    /// the simulation itself. Median over [`RECORDING_PAIRS`] interleaved pairs of runs.
    pub recording_overhead: f64,
    /// Extra wall time of the recorded episode (setup, footer and the SDK's encoder and
    /// file-writer threads competing for the 2 cores included), as a fraction: the median over
    /// [`RECORDING_PAIRS`] interleaved pairs of runs.
    pub recording_wall_overhead: f64,
    /// First and third quartiles of that wall-time overhead over the pairs: its scatter on this
    /// machine.
    pub recording_wall_overhead_quartiles: [f64; 2],
    /// Size (bytes) of that 10 s recording.
    pub recording_bytes_10s: u64,
    /// Speed-up of a batch of ANFFOPID cost evaluations on 2 threads over 1, divided by 2.
    pub parallel_efficiency_2_threads: f64,
    /// ISMA's own work per iteration (population 30, 470 parameters) as a fraction of the
    /// iteration's evaluation time (30 flat-walk costs).
    pub optimizer_overhead: f64,
}

/// Median per-call time (µs) of `f` over 7 batches of `n` calls.
fn time_us(n: usize, mut f: impl FnMut()) -> f64 {
    let mut samples: Vec<f64> = (0..7)
        .map(|_| {
            let t0 = Instant::now();
            for _ in 0..n {
                f();
            }
            t0.elapsed().as_secs_f64() * 1e6 / n as f64
        })
        .collect();
    samples.sort_by(f64::total_cmp);
    samples[3]
}

/// A reproducible non-trivial state: the neutral pose with small joint angles and rates.
fn test_state(model: &Model) -> (DVector<f64>, DVector<f64>, DVector<f64>) {
    let mut q = model.neutral_configuration();
    let nb = model.base_nq();
    for (i, qi) in q.as_mut_slice()[nb..].iter_mut().enumerate() {
        *qi = 0.1 * ((i as f64) * 0.7).sin();
    }
    let v = DVector::from_fn(model.nv(), |i, _| 0.2 * ((i as f64) * 1.3).cos());
    let tau = DVector::from_fn(model.nv(), |i, _| if i < 6 { 0.0 } else { 0.5 * ((i as f64) * 0.9).sin() });
    (q, v, tau)
}

/// Runs all benchmarks.
pub fn run() -> Result<BenchReport> {
    let pb = super::progress::bar(4, "bench", "parts");
    let model = load_model(None)?;
    let mut data = Data::new(&model);
    let (q, v, tau) = test_state(&model);
    let a = DVector::from_fn(model.nv(), |i, _| 0.1 * (i as f64).sin());
    let rnea_us = time_us(20_000, || {
        black_box(rnea(&model, &mut data, &q, &v, &a));
    });
    let crba_us = time_us(20_000, || {
        black_box(crba(&model, &mut data, &q));
    });
    let aba_us = time_us(20_000, || {
        black_box(aba(&model, &mut data, &q, &v, &tau, &[]));
    });

    let nb = (model.base_nq(), model.base_nv());
    let q_des: Vec<f64> = q.as_slice()[nb.0..].iter().map(|x| x + 0.05).collect();
    let zeros = vec![0.0; model.njoints()];
    let controller_us = |kind: ControllerKind| -> Result<f64> {
        // The shipped weights: their orders λ = 0.51, μ = 1.05 both need exponentials (the
        // preset's integer μ = 1 would need none).
        let mut c = build_controller(&model, kind, &controller_params(kind, None, &RobotSource::biped(), &model)?)?;
        let mut out = vec![0.0; model.njoints()];
        let mut t = 0.0;
        Ok(time_us(20_000, || {
            t += 1e-3;
            let input = ControlInput {
                d_scale: &[],
                t,
                dt: 1e-3,
                q: &q.as_slice()[nb.0..],
                v: &v.as_slice()[nb.1..],
                q_des: &q_des,
                v_des: &zeros,
            };
            c.torques(&input, &mut out);
            black_box(&out);
        }))
    };
    let pid_step_us = controller_us(ControllerKind::Pid)?;
    let anffopid_step_us = controller_us(ControllerKind::Anffopid)?;
    let mciwo_nn_step_us = controller_us(ControllerKind::MciwoNn)?;
    pb.inc(1);

    // Standing: the plan's first second holds the initial pose.
    let terrain = load_terrain_for(std::path::Path::new("flat"), &model)?;
    let gait = plan_for(&terrain, &model)?;
    let config = EpisodeConfig { duration: Some(1.0), ..Default::default() };
    let ideal = PlantChoice { plant: PlantKind::Ideal, balance: false }.config(Some(1.0));
    let unstabilised = PlantChoice { plant: PlantKind::Real, balance: false }.config(Some(1.0));
    let kind = ControllerKind::Pid;
    // Interleaved, best of 9 each: the real plant with and without its stabiliser and the ideal
    // plant, in wall time and in the thread's CPU time (the ratios from CPU time, which other
    // processes on a shared machine disturb less).
    let (mut best, mut best_ideal, mut best_off) = ([f64::INFINITY; 2], [f64::INFINITY; 2], [f64::INFINITY; 2]);
    for _ in 0..9 {
        for (cfg, best) in [(&config, &mut best), (&ideal, &mut best_ideal), (&unstabilised, &mut best_off)] {
            let mut c = build_controller(&model, kind, &kind.preset())?;
            let ep = Episode::new(&model, &terrain, &gait, cfg)?;
            let t0 = (Instant::now(), thread_cpu_s());
            let m = ep.run(c.as_mut(), None, &mut (), None)?;
            let steps = m.sim_steps as f64;
            best[0] = best[0].min(t0.0.elapsed().as_secs_f64() / steps);
            best[1] = best[1].min((thread_cpu_s() - t0.1) / steps);
        }
    }
    let walk = PlantChoice::default().config(None);
    let walk_rate =
        |kind: ControllerKind| -> Result<f64> { Ok(1.0 / seconds_per_step(&model, &terrain, &gait, kind, &walk, 3)?) };
    let walk_steps_per_second_pid = walk_rate(ControllerKind::Pid)?;
    let walk_steps_per_second_anffopid = walk_rate(ControllerKind::Anffopid)?;
    let walk_steps_per_second_mciwo_nn = walk_rate(ControllerKind::MciwoNn)?;
    pb.inc(1);
    let (recording_overhead, recording_wall_overhead, recording_wall_overhead_quartiles, recording_bytes_10s) =
        recording_cost(&model, &terrain, &gait)?;
    pb.inc(1);
    let (parallel_efficiency_2_threads, optimizer_overhead) = training_cost()?;
    pb.finish_and_clear();
    Ok(BenchReport {
        rnea_us,
        crba_us,
        aba_us,
        pid_step_us,
        anffopid_step_us,
        mciwo_nn_step_us,
        steps_per_second: 1.0 / best[0],
        steps_per_second_ideal: 1.0 / best_ideal[0],
        realism_cost: 1.0 - best_ideal[1] / best_off[1],
        stabilizer_cost: 1.0 - best_off[1] / best[1],
        real_time_factor: config.dt / best[0],
        walk_steps_per_second_pid,
        walk_steps_per_second_anffopid,
        walk_steps_per_second_mciwo_nn,
        recording_overhead,
        recording_wall_overhead,
        recording_wall_overhead_quartiles,
        recording_bytes_10s,
        parallel_efficiency_2_threads,
        optimizer_overhead,
    })
}

/// Best wall time per simulation step over `tries` episodes of `kind` (its shipped weights,
/// or the preset for PID) on the calling thread.
fn seconds_per_step(
    model: &Model,
    terrain: &crate::terrain::Terrain,
    gait: &crate::gait::GaitPlan,
    kind: ControllerKind,
    config: &EpisodeConfig,
    tries: usize,
) -> Result<f64> {
    let params = controller_params(kind, None, &RobotSource::biped(), model)?;
    let mut best = f64::INFINITY;
    for _ in 0..tries {
        let mut c = build_controller(model, kind, &params)?;
        let t0 = Instant::now();
        let m = Episode::new(model, terrain, gait, config)?.run(c.as_mut(), None, &mut (), None)?;
        best = best.min(t0.elapsed().as_secs_f64() / m.sim_steps as f64);
    }
    Ok(best)
}

/// Pairs of runs (unrecorded, recorded) behind the recording figures.
///
/// The figure is the median of the pairs' ratios, not the ratio of each side's best run: on
/// a 2-vCPU VM the recorded run needs both cores free at once, so its best run is rarer than
/// the plain one's and the ratio of minima scattered from 3 % to 13 % between invocations; the
/// median of 15 interleaved pairs (about 13 s) moves by a few tenths of that.
pub const RECORDING_PAIRS: usize = 15;

/// The recording's overheads of a 60 s PID episode, as fractions of the unrecorded episode's
/// time: (simulation-thread CPU median, wall median, wall quartiles); and the size of the
/// recording's first 10 s (the size of a 10 s walk).
fn recording_cost(
    model: &Model,
    terrain: &crate::terrain::Terrain,
    gait: &crate::gait::GaitPlan,
) -> Result<(f64, f64, [f64; 2], u64)> {
    let kind = ControllerKind::Pid;
    let config = EpisodeConfig { duration: Some(60.0), ..Default::default() };
    let path = std::env::temp_dir().join(format!("gaitlab-bench-{}.rrd", std::process::id()));
    let mut rec = open_recording(&Sink::File(path.clone()), "bench", model, terrain, &[kind])?;
    let short = EpisodeConfig { duration: Some(10.0), ..config };
    let (ep, ep_short) = (Episode::new(model, terrain, gait, &config)?, Episode::new(model, terrain, gait, &short)?);
    episode(&ep_short, kind, &kind.preset(), None, Some(&mut rec), false, None)?;
    rec.finish()?;
    let bytes = std::fs::metadata(&path).map(|m| m.len()).unwrap_or(0);
    let (mut cpu, mut wall) = (Vec::with_capacity(RECORDING_PAIRS), Vec::with_capacity(RECORDING_PAIRS));
    for _ in 0..RECORDING_PAIRS {
        // A new file each time: truncating the previous 9 MB file costs the file system 5–10 ms,
        // which is not the recording's doing (and a fresh output path does not pay it).
        std::fs::remove_file(&path).ok();
        let t0 = (thread_cpu_s(), Instant::now());
        episode(&ep, kind, &kind.preset(), None, None, false, None)?;
        let plain = [thread_cpu_s() - t0.0, t0.1.elapsed().as_secs_f64()];
        let t0 = (thread_cpu_s(), Instant::now());
        let mut rec = open_recording(&Sink::File(path.clone()), "bench", model, terrain, &[kind])?;
        episode(&ep, kind, &kind.preset(), None, Some(&mut rec), false, None)?;
        rec.finish()?;
        cpu.push((thread_cpu_s() - t0.0) / plain[0] - 1.0);
        wall.push(t0.1.elapsed().as_secs_f64() / plain[1] - 1.0);
    }
    std::fs::remove_file(&path).ok();
    let q = |v: &[f64], p: f64| quantile(v, p);
    Ok((q(&cpu, 0.5), q(&wall, 0.5), [q(&wall, 0.25), q(&wall, 0.75)], bytes))
}

/// The `p` quantile of `values` (linear between order statistics; 0.5 is the median).
fn quantile(values: &[f64], p: f64) -> f64 {
    let mut v = values.to_vec();
    v.sort_by(f64::total_cmp);
    let x = p * (v.len() - 1) as f64;
    let (i, frac) = (x.floor() as usize, x - x.floor());
    match v.get(i + 1) {
        Some(next) => v[i] + frac * (next - v[i]),
        None => v[i],
    }
}

/// CPU time (s) consumed by the calling thread so far.
fn thread_cpu_s() -> f64 {
    let mut ts = libc::timespec { tv_sec: 0, tv_nsec: 0 };
    // SAFETY: `ts` is a valid, writable timespec; CLOCK_THREAD_CPUTIME_ID is always supported
    // on Linux, and a failure leaves `ts` zero, which only spoils this benchmark figure.
    unsafe { libc::clock_gettime(libc::CLOCK_THREAD_CPUTIME_ID, &mut ts) };
    ts.tv_sec as f64 + ts.tv_nsec as f64 * 1e-9
}

/// Parallel efficiency of a batch of 8 ANFFOPID costs (2 s of the flat walk) on 2 threads, and
/// ISMA's overhead per iteration relative to evaluating its population.
fn training_cost() -> Result<(f64, f64)> {
    let walks = Walks::load(&[std::path::PathBuf::from("flat")])?;
    let cost = walks.cost(ControllerKind::Anffopid, Some(2.0), PlantChoice::default());
    let kind = ControllerKind::Anffopid;
    let batch: Vec<Vec<f64>> = (0..8).map(|_| kind.preset()).collect();
    let time_batch = |threads: usize| -> Result<f64> {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build()?;
        let t0 = Instant::now();
        pool.install(|| batch.par_iter().map(|x| cost.cost(x)).collect::<Vec<_>>());
        Ok(t0.elapsed().as_secs_f64())
    };
    // Best of 3 interleaved: one noisy second on this VM read 60 % or 130 %.
    let (mut t1, mut t2) = (f64::INFINITY, f64::INFINITY);
    for _ in 0..3 {
        t1 = t1.min(time_batch(1)?);
        t2 = t2.min(time_batch(2)?);
    }
    let per_eval = t1 / batch.len() as f64;
    let b = kind.search_space().search_box();
    let bounds = Bounds::new(b.lower, b.upper)?;
    let budget = Budget { population: 30, iterations: 50 };
    let t0 = Instant::now();
    optim::run(OptimizerKind::Isma, &|x: &[f64]| x[0], &bounds, budget, 1, None)?;
    let per_iteration = t0.elapsed().as_secs_f64() / budget.iterations as f64;
    Ok((t1 / (2.0 * t2), per_iteration / (per_eval * budget.population as f64)))
}

/// `gaitlab bench [--json]`.
pub fn bench(json: bool) -> Result<()> {
    let r = run()?;
    if json {
        println!("{}", serde_json::to_string_pretty(&r)?);
        return Ok(());
    }
    println!("RNEA            {:8.2} µs", r.rnea_us);
    println!("CRBA            {:8.2} µs", r.crba_us);
    println!("ABA             {:8.2} µs   (target ≤ 5)", r.aba_us);
    println!("PID step        {:8.2} µs", r.pid_step_us);
    println!("ANFFOPID step   {:8.2} µs   (target ≤ 1.5)", r.anffopid_step_us);
    println!("MCIWO-NN step   {:8.2} µs", r.mciwo_nn_step_us);
    println!(
        "standing sim    {:8.0} steps/s (target ≥ 100000), real-time factor {:.0}",
        r.steps_per_second, r.real_time_factor
    );
    println!(
        "  ideal plant   {:8.0} steps/s; the real plant costs {:.1} % of the ideal one's speed (target ≤ 15 %), the stabiliser {:.1} % more",
        r.steps_per_second_ideal,
        100.0 * r.realism_cost,
        100.0 * r.stabilizer_cost
    );
    println!(
        "flat walk       {:8.0} steps/s PID, {:.0} ANFFOPID (target ≥ 200000), {:.0} MCIWO-NN",
        r.walk_steps_per_second_pid, r.walk_steps_per_second_anffopid, r.walk_steps_per_second_mciwo_nn
    );
    println!(
        "recording       {:8.1} % of a 60 s episode's wall time (target ≤ 5 %; median of {RECORDING_PAIRS} pairs, quartiles {:.1}–{:.1} %); {:.1} % of its simulation-thread time; a 10 s walk's file: {:.1} MB",
        100.0 * r.recording_wall_overhead,
        100.0 * r.recording_wall_overhead_quartiles[0],
        100.0 * r.recording_wall_overhead_quartiles[1],
        100.0 * r.recording_overhead,
        r.recording_bytes_10s as f64 / 1e6
    );
    println!(
        "training batch  {:8.1} % parallel efficiency on 2 threads (target ≥ 95 %)",
        100.0 * r.parallel_efficiency_2_threads
    );
    println!("ISMA overhead   {:8.3} % of an iteration's evaluations (target < 1 %)", 100.0 * r.optimizer_overhead);
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::quantile;

    #[test]
    fn quantiles_interpolate_between_order_statistics() {
        let v = [4.0, 1.0, 3.0, 2.0, 5.0];
        assert_eq!(quantile(&v, 0.5), 3.0);
        assert_eq!(quantile(&v, 0.25), 2.0);
        assert_eq!(quantile(&[1.0, 2.0], 0.5), 1.5);
        assert_eq!(quantile(&[1.0, 3.0, 2.0, 4.0], 0.75), 3.25);
        assert_eq!(quantile(&[7.0], 0.9), 7.0);
    }
}

/// `gaitlab bench --urdf X` / `--robot NAME` (`gaitlab bench --json` with them): a robot's
/// loading time, ABA time, standing rate and walking rate on the real plant.
#[derive(Debug, Serialize)]
pub struct RobotBenchReport {
    /// The robot's name.
    pub robot: String,
    /// Actuated joints.
    pub joints: usize,
    /// Seconds to load the URDF with its meshes and hulls (median of 3).
    pub load_s: f64,
    /// µs per ABA call.
    pub aba_us: f64,
    /// Simulation steps per second of standing with every joint held
    /// ([`crate::sim::stand`]), real plant, no recording; median of 5 runs of 1 s.
    pub standing_steps_per_second: f64,
    /// Whether it stood in those runs.
    pub stood: bool,
    /// Its walk on the flat floor with the PID preset, real plant, stabiliser on; `None` for a
    /// robot the walking commands refuse.
    pub walk: Option<RobotWalkBench>,
}

/// The walking rate of [`RobotBenchReport::walk`].
#[derive(Debug, Serialize)]
pub struct RobotWalkBench {
    /// Simulation steps per second of the walk, until its end or its fall, on one core (median
    /// of 3 runs, no recording).
    pub steps_per_second: f64,
    /// Simulated seconds of each run (all alike: the walk is deterministic).
    pub sim_time_s: f64,
    /// Whether it fell (the rate is then that of the steps before the fall).
    pub fell: bool,
}

/// Benchmarks one robot (see [`RobotBenchReport`]).
pub fn bench_robot(source: &super::RobotSource, json: bool) -> Result<()> {
    use crate::sim::stand::{stand, StandConfig};
    let median = |mut v: Vec<f64>| {
        v.sort_by(f64::total_cmp);
        v[v.len() / 2]
    };
    let mut loads = Vec::new();
    let mut model = None;
    for _ in 0..3 {
        let t0 = Instant::now();
        model = Some(source.load()?);
        loads.push(t0.elapsed().as_secs_f64());
    }
    let model = model.expect("three loads");
    let mut data = Data::new(&model);
    let (q, v, tau) = test_state(&model);
    let aba_us = time_us(5_000, || {
        black_box(aba(&model, &mut data, &q, &v, &tau, &[]));
    });
    let terrain = load_terrain(std::path::Path::new("flat"))?;
    let config = StandConfig::for_model(&model, 1.0);
    let mut rates = Vec::new();
    let mut stood = true;
    let servos = source.servos(&model)?;
    for _ in 0..5 {
        let servos = servos.clone();
        let t0 = Instant::now();
        let m = stand(&model, &terrain, servos, &config, &mut |_| {}, None)?;
        rates.push(m.steps as f64 / t0.elapsed().as_secs_f64());
        stood &= m.stood;
    }
    let walk = match source.check_walks(&model) {
        Ok(()) => Some(walk_rate(source, &model)?),
        Err(_) => None,
    };
    let r = RobotBenchReport {
        robot: model.name.clone(),
        joints: model.njoints(),
        load_s: median(loads),
        aba_us,
        standing_steps_per_second: median(rates),
        stood,
        walk,
    };
    if json {
        println!("{}", serde_json::to_string_pretty(&r)?);
        return Ok(());
    }
    println!("robot           {} ({} joints)", r.robot, r.joints);
    println!("load            {:8.3} s    (URDF, meshes, hulls; target < 2)", r.load_s);
    println!("ABA             {:8.2} µs", r.aba_us);
    println!(
        "standing sim    {:8.0} steps/s (every joint held, real plant; {})",
        r.standing_steps_per_second,
        if r.stood { "stood" } else { "did NOT stand" }
    );
    match &r.walk {
        Some(w) => println!(
            "walking sim     {:8.0} steps/s (PID preset, flat, real plant, stabiliser; one core; {})",
            w.steps_per_second,
            if w.fell {
                format!("fell at {:.2} s: the rate of the steps before", w.sim_time_s)
            } else {
                "walked".into()
            }
        ),
        None => println!("walking sim     — (the walking commands refuse this robot: `gaitlab model` says why)"),
    }
    Ok(())
}

/// [`RobotWalkBench`] of `model`: three PID walks of the flat floor, timed on this thread.
fn walk_rate(source: &RobotSource, model: &Model) -> Result<RobotWalkBench> {
    let terrain = load_terrain_for(std::path::Path::new("flat"), model)?;
    let plan = plan_for(&terrain, model)?;
    let choice = PlantChoice::default();
    let config = choice.config(None);
    let servos = source.plant_servos(model, choice)?;
    let kind = ControllerKind::Pid;
    let (mut rates, mut last) = (Vec::new(), None);
    for _ in 0..3 {
        let mut c = build_controller(model, kind, &kind.preset())?;
        let episode = Episode::new(model, &terrain, &plan, &config)?.with_servos(servos.clone());
        let t0 = Instant::now();
        let m = episode.run(c.as_mut(), None, &mut (), None)?;
        rates.push(m.sim_steps as f64 / t0.elapsed().as_secs_f64());
        last = Some(m);
    }
    rates.sort_by(f64::total_cmp);
    let m = last.expect("three walks");
    Ok(RobotWalkBench { steps_per_second: rates[1], sim_time_s: m.sim_time_s, fell: m.fell })
}
