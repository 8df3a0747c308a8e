"""Formats docs/results.md's results tables from the JSON that scripts/results-tables.sh collects.

usage: results_tables.py RESULTS_DIR [DOC]; with DOC, replaces the text between its
`<!-- results-tables:begin -->` and `<!-- results-tables:end -->` markers, else prints.
"""
import json
import sys
from pathlib import Path

TERRAINS = ["flat", "stairs-up", "stairs-down"]
NAMES = {"anffopid": "ANFFOPID", "mciwo-nn": "MCIWO-NN", "isma": "ISMA", "mciwo": "MCIWO"}
BEGIN, END = "<!-- results-tables:begin -->", "<!-- results-tables:end -->"


def load(path):
    return json.loads(Path(path).read_text())


def rms_range(episodes):
    values = [m["rms_leg_error_rad"] for m in episodes]
    return f"RMS {min(values):.4f}–{max(values):.4f} rad"


def main(results, readme):
    results = Path(results)
    shipped = {c: load(f"assets/weights/{c}.json")["provenance"] for c in ("anffopid", "mciwo-nn")}
    episodes = load(results / "shipped.json")
    out = [
        "Shipped weights (`assets/weights/`, made by `scripts/train-weights.sh`), one unperturbed walk:",
        "",
        "| terrain | controller | falls | footsteps | RMS leg error (rad) | mean abs τ legs (N·m) | ZMP inside polygon | lateral dev. (mm) |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for terrain in TERRAINS:
        for m in (m for m in episodes if m["terrain"] == terrain):
            c = m["controller"]
            out.append(
                f"| {terrain.replace('-', ' ')} | {NAMES[c]} ({NAMES[shipped[c]['optimiser']]}) | {int(m['fell'])} "
                f"| {m['footsteps_completed']}/{m['footsteps_planned']} | {m['rms_leg_error_rad']:.4f} "
                f"| {m['mean_abs_leg_torque_nm']:.3f} | {100 * m['zmp_inside_fraction']:.0f} % "
                f"| {1000 * m['mean_lateral_deviation_m']:.1f} |"
            )
    cells = {}
    for c, p in shipped.items():
        cells[(c, p["optimiser"])] = (p["cost"], rms_range([m for m in episodes if m["controller"] == c]), p)
    for c, o in (("anffopid", "mciwo"), ("mciwo-nn", "isma")):
        p = load(results / f"{c}-by-{o}.json")["provenance"]
        walks = [load(results / f"{c}-by-{o}-{t}.json") for t in TERRAINS]
        cells[(c, o)] = (p["cost"], rms_range(walks), p)
    versions = sorted({p.get("code_version", "unknown") for _, _, p in cells.values()})
    out += [
        "",
        f"Training cost J: ANFFOPID/ISMA {cells[('anffopid', 'isma')][0]:.3f}, "
        f"MCIWO-NN/MCIWO {cells[('mciwo-nn', 'mciwo')][0]:.3f}. Crossing the pairs (same budget, seed 1, "
        "three terrains; `gaitlab train --controller C --optimizer O --population 30 --iterations 50 --seed 1`) "
        "separates controller from optimiser (J at the end of training, from each weights file's provenance; "
        f"RMS over the three walks now; trained with {', '.join(versions)}):",
        "",
        "| J (lower is better) | trained by ISMA | trained by MCIWO |",
        "|---|---|---|",
    ]
    for c in ("anffopid", "mciwo-nn"):
        row = [f"{cells[(c, o)][0]:.3f} ({cells[(c, o)][1]})" for o in ("isma", "mciwo")]
        out.append(f"| {NAMES[c]} | {row[0]} | {row[1]} |")
    write_between(readme, BEGIN, END, "\n".join(out) + "\n")


def write_between(readme, begin, end, text):
    """Replaces the text between the markers `begin` and `end` of `readme`; prints it if
    `readme` is empty."""
    if not readme:
        print(text, end="")
        return
    path = Path(readme)
    doc = path.read_text()
    start, stop = doc.index(begin) + len(begin), doc.index(end)
    path.write_text(doc[:start] + "\n" + text + doc[stop:])
    print(f"tables written into {readme}")


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2] if len(sys.argv) > 2 else "")
