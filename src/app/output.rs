//! Output files: checked for writability before any work starts, written whole.

use std::path::Path;

use anyhow::{Context, Result};
use serde::Serialize;

use crate::sim::EpisodeMetrics;

/// Fails (naming the path) unless `path` can be created or written. Runs before any simulation,
/// so a typo in an output path costs nothing. An existing file is left as it is.
pub fn check_writable(path: &Path) -> Result<()> {
    crate::writable::check_writable(path).with_context(|| format!("cannot write output file `{}`", path.display()))
}

/// `n` and `noun`, in the plural unless `n` is 1 (`1 unit`, `3 units`): the nouns printed are
/// regular.
pub fn count(n: impl Into<u64>, noun: &str) -> String {
    let n = n.into();
    format!("{n} {noun}{}", if n == 1 { "" } else { "s" })
}

/// Fails unless the named output files are different files: `(option, path)` pairs, e.g.
/// `--metrics` and `--out` both naming one file would leave only the last one written.
/// Paths are compared made absolute, lexically (the files need not exist yet).
pub fn check_distinct(outputs: &[(&str, &Path)]) -> Result<()> {
    let absolute = |p: &Path| std::path::absolute(p).unwrap_or_else(|_| p.to_owned());
    for (i, (a, pa)) in outputs.iter().enumerate() {
        if let Some((b, _)) = outputs[..i].iter().find(|(_, pb)| absolute(pb) == absolute(pa)) {
            anyhow::bail!("{b} and {a} name the same file `{}`: give each output its own", pa.display());
        }
    }
    Ok(())
}

/// The folder of the commands' default outputs, relative to the working directory.
pub const DEFAULT_ROOT: &str = "recordings";

/// Fails (naming the folder) unless `dir` exists or can be created and is writable. Only
/// `dir` itself is created, as `mkdir` does (a missing parent is more likely a typo than a wish),
/// and [`DEFAULT_ROOT`] when it is the parent.
///
/// The probe file's name is this process's own (pid and clock), because shards on several
/// machines check one shared folder at the same moment: with one fixed name, one shard removed
/// the probe another had just created, and that one failed.
pub fn check_writable_dir(dir: &Path) -> Result<()> {
    // The defaults (`recordings/optimizers`, …) must work from any folder: their parent is made.
    if let Some(parent) = dir.parent().filter(|p| *p == Path::new(DEFAULT_ROOT) && !p.exists()) {
        std::fs::create_dir(parent).with_context(|| format!("cannot create output folder `{}`", parent.display()))?;
    }
    match std::fs::create_dir(dir) {
        // Also when another shard made it a moment ago.
        Err(err) if err.kind() == std::io::ErrorKind::AlreadyExists && dir.is_dir() => {}
        Err(err) if err.kind() == std::io::ErrorKind::NotFound => {
            anyhow::bail!("cannot create output folder `{}`: its parent folder does not exist", dir.display())
        }
        other => other.with_context(|| format!("cannot create output folder `{}`", dir.display()))?,
    }
    let nanos = std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).map_or(0, |d| d.subsec_nanos());
    check_writable(&dir.join(format!(".gaitlab-write-test.{}.{nanos}", std::process::id())))
}

/// Writes `value` as pretty JSON with a trailing newline.
pub fn write_json(path: &Path, value: &impl Serialize) -> Result<()> {
    let text = serde_json::to_string_pretty(value)? + "\n";
    std::fs::write(path, text).with_context(|| format!("cannot write `{}`", path.display()))
}

/// A markdown table of the headline metrics, one column per episode.
pub fn metrics_markdown(episodes: &[&EpisodeMetrics]) -> String {
    type Row = (&'static str, fn(&EpisodeMetrics) -> String);
    let rows: [Row; 18] = [
        ("terrain", |m| m.terrain.clone()),
        ("plant, stabiliser", |m| format!("{}, {}", m.plant.name(), if m.balance { "on" } else { "off" })),
        ("fell", |m| match &m.fall_reason {
            Some(r) => format!("yes: {r}"),
            None => "no".into(),
        }),
        ("route completed", |m| if m.route_completed { "yes".into() } else { "no".into() }),
        ("simulated time (s)", |m| format!("{:.2}{}", m.sim_time_s, if m.interrupted { " (interrupted)" } else { "" })),
        ("footsteps completed", |m| format!("{}/{}", m.footsteps_completed, m.footsteps_planned)),
        ("RMS leg joint error (rad)", |m| format!("{:.4}", m.rms_leg_error_rad)),
        ("RMS joint error, all (rad)", |m| format!("{:.4}", m.rms_joint_error_overall_rad)),
        ("mean abs τ legs (N·m)", |m| format!("{:.3}", m.mean_abs_leg_torque_nm)),
        ("peak abs τ (N·m)", |m| format!("{:.2}", m.peak_torque_nm)),
        ("ZMP inside support polygon", |m| format!("{:.1} %", 100.0 * m.zmp_inside_fraction)),
        ("min ZMP margin (mm)", |m| format!("{:.1}", 1000.0 * m.min_zmp_margin_m)),
        ("mean ZMP margin (mm)", |m| format!("{:.1}", 1000.0 * m.mean_zmp_margin_m)),
        ("RMS measured − planned ZMP (mm)", |m| format!("{:.1}", 1000.0 * m.zmp_planned_gap_rms_m)),
        ("peak joint speed (rad/s)", |m| format!("{:.2}", m.peak_joint_speed_rad_s)),
        ("joint limit overshoot (rad)", |m| format!("{:.4}", m.joint_limit_overshoot_max_rad)),
        ("mean lateral deviation (mm)", |m| format!("{:.1}", 1000.0 * m.mean_lateral_deviation_m)),
        ("mean footstep error (mm)", |m| format!("{:.1}", 1000.0 * m.mean_footstep_error_m)),
    ];
    let mut s = String::from("| metric |");
    for m in episodes {
        s += &format!(" {} |", m.controller);
    }
    s += "\n|---|";
    s += &"---|".repeat(episodes.len());
    s += "\n";
    for (name, f) in rows {
        s += &format!("| {name} |");
        for m in episodes {
            s += &format!(" {} |", f(m));
        }
        s += "\n";
    }
    s
}

#[cfg(test)]
mod tests {
    #[test]
    fn counts_are_singular_only_for_one() {
        assert_eq!(super::count(1u64, "unit"), "1 unit");
        assert_eq!(super::count(0u64, "run"), "0 runs");
        assert_eq!(super::count(4u64, "task"), "4 tasks");
    }
}
