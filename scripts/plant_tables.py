"""Formats docs/results.md's plant and stabiliser table from the JSON of scripts/plant-tables.sh.

usage: plant_tables.py RESULTS_DIR [DOC]; with DOC, replaces the text between its
`<!-- plant-tables:begin -->` and `<!-- plant-tables:end -->` markers, else prints.
"""
import json
import sys
from pathlib import Path

from results_tables import write_between

TERRAINS = ["flat", "stairs-up", "stairs-down"]
CONTROLLERS = [("pid", "PID (preset)"), ("anffopid", "ANFFOPID"), ("mciwo-nn", "MCIWO-NN")]
SETTINGS = [("real", "on"), ("real", "off"), ("ideal", "off")]
BEGIN, END = "<!-- plant-tables:begin -->", "<!-- plant-tables:end -->"


def cell(ms):
    n = len(ms)
    falls = sum(m["fell"] for m in ms)
    routes = sum(m["route_completed"] for m in ms)
    inside = [m["zmp_inside_fraction"] for m in ms]
    met = sum(
        (not m["fell"]) and m["route_completed"] and m["zmp_inside_fraction"] >= 0.95 for m in ms
    )
    margin = 1000 * sum(m["mean_zmp_margin_m"] for m in ms) / n
    gap = 1000 * sum(m["zmp_planned_gap_rms_m"] for m in ms) / n
    return (
        f"{falls} | {routes} | {100 * min(inside):.1f}–{100 * max(inside):.1f} % | {met} | {margin:.1f} | {gap:.1f}"
    )


def main(results, readme):
    results = Path(results)
    out = [
        "Each row: 10 episodes (seeds 0–9). Columns: falls, routes completed, ZMP inside the support",
        "polygon (min–max over the seeds, share of loaded steps), episodes meeting all three targets",
        "(no fall, route completed, ZMP inside ≥ 95 %), mean ZMP margin (mm), RMS measured − planned",
        "ZMP (mm).",
        "",
        "| plant, stabiliser | terrain | controller | falls | routes | ZMP inside | targets met | margin | ZMP gap |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    extra = {}
    for plant, balance in SETTINGS:
        for terrain in TERRAINS:
            for c, name in CONTROLLERS:
                ms = [json.loads((results / f"{plant}-{balance}-{c}-{terrain}-{s}.json").read_text()) for s in range(10)]
                out.append(f"| {plant}, {balance} | {terrain.replace('-', ' ')} | {name} | {cell(ms)} |")
                extra.setdefault((plant, balance), []).extend(ms)
    worst = max(m["joint_limit_overshoot_max_rad"] for m in extra[("real", "on")] + extra[("real", "off")])
    viol = sum(m["torque_envelope_violations"] for m in extra[("real", "on")] + extra[("real", "off")])
    ideal_over = max(m["joint_limit_overshoot_max_rad"] for m in extra[("ideal", "off")])
    speed = max(m["peak_joint_speed_rad_s"] for m in extra[("ideal", "off")])
    out += [
        "",
        f"Real plant, all 180 episodes: at most {worst:.4f} rad past a joint limit, {viol} steps outside a "
        f"servo's torque–speed envelope. Ideal plant: up to {ideal_over:.4f} rad past a limit (no stops), "
        f"peak joint speed {speed:.2f} rad/s.",
    ]
    write_between(readme, BEGIN, END, "\n".join(out) + "\n")


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2] if len(sys.argv) > 2 else "")
