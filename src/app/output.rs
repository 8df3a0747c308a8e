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

/// Fails (naming the folder) unless `dir` exists or can be created and is writable.
pub fn check_writable_dir(dir: &Path) -> Result<()> {
    std::fs::create_dir_all(dir).with_context(|| format!("cannot create output folder `{}`", dir.display()))?;
    check_writable(&dir.join(".gaitlab-write-test"))
}

/// Writes `value` as pretty JSON with a trailing newline.
pub fn write_json(path: &Path, value: &impl Serialize) -> Result<()> {
    let text = serde_json::to_string_pretty(value)? + "\n";
    std::fs::write(path, text).with_context(|| format!("cannot write `{}`", path.display()))
}

/// A markdown table of the headline metrics, one column per episode.
pub fn metrics_markdown(episodes: &[&EpisodeMetrics]) -> String {
    type Row = (&'static str, fn(&EpisodeMetrics) -> String);
    let rows: [Row; 13] = [
        ("terrain", |m| m.terrain.clone()),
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
