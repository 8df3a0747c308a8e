"""Writes the numbers of README.md and docs/evaluation.md from the outputs of `gaitlab compare`,
`evaluate --preset quick`, `reproduce --preset quick` and `reproduce --preset default` (whose
`evaluate/` folder is `gaitlab evaluate --preset default`'s: the same plan, byte for byte).

usage: docs_numbers.py COMPARE_METRICS EVALUATE_QUICK REPRODUCE_QUICK REPRODUCE_DEFAULT
       [EVALUATE_DEFAULT] — the first a `compare --metrics` JSON, the others output folders.
Environment: README (default README.md) and EVALUATION_DOC (default docs/evaluation.md); with
both empty, prints the blocks instead. Each block replaces the text between
`<!-- docs-numbers:NAME:begin -->` and `<!-- docs-numbers:NAME:end -->` and ends with a line
saying which code and which day made its numbers.

Numbers come from the JSON (`compare-metrics.json`, `evaluation.json`, `report.json`); the
verdicts of the paper's claims, which `reproduce` writes only into its `report.md`, are read
from there, and checked against the same verdicts recomputed from the JSON where the JSON
decides them (Figs. 7–15).
"""
import datetime
import json
import math
import os
import re
import statistics
import sys
from pathlib import Path

TERRAINS = ["flat", "stairs-up", "stairs-down"]
NAMES = {
    "pid": "PID preset",
    "anffopid": "ANFFOPID",
    "mciwo-nn": "MCIWO-NN",
    "isma": "ISMA",
    "sma": "SMA",
    "pso": "PSO",
    "ga": "GA",
    "mciwo": "MCIWO",
    "cmaes": "CMA-ES",
}
PAPER_OPTIMISERS = ["isma", "sma", "pso", "ga", "mciwo"]
SCENARIO_NOUNS = {
    "nominal": "nominal walks",
    "push": "pushes",
    "payload": "payloads",
    "model-error": "model errors",
    "friction": "friction",
    "sensing": "noisy sensing",
    "terrain": "unseen terrains",
}
# metric key: (table label, noun, scale, decimals, unit)
METRICS = {
    "rms_leg_error_rad": ("tracks better (RMS leg error)", "RMS leg error", 1.0, 4, "rad"),
    "mean_abs_leg_torque_nm": ("needs less torque (mean \\|τ\\| legs)", "mean |τ| legs", 1.0, 2, "N·m"),
    "zmp_inside_fraction": ("keeps the ZMP inside more", "ZMP-inside share", 100.0, 1, "% of loaded steps"),
    "mean_lateral_deviation_m": ("walks straighter", "lateral deviation", 1000.0, 1, "mm"),
    "falls": ("falls less", "falls", 1.0, 0, ""),
}
# What ANFFOPID (holds) or MCIWO-NN (reversed) does better, for the summaries.
DOES = {
    "rms_leg_error_rad": "tracks better",
    "mean_abs_leg_torque_nm": "needs less torque",
    "zmp_inside_fraction": "keeps the ZMP inside more",
    "mean_lateral_deviation_m": "walks straighter",
    "falls": "falls less",
}
SCRIPT = "scripts/docs-numbers.sh"
Z95 = 1.959963984540054  # the standard normal's 97.5 % quantile (the Wilson intervals of `evaluate`)


def load(path):
    return json.loads(Path(path).read_text())


def minus(s):
    return s.replace("-", "−")


def signed(x, decimals):
    return minus(f"{x:+.{decimals}f}")


def plain(x, decimals):
    return minus(f"{x:.{decimals}f}")


def thousands(n):
    return f"{n:,}".replace(",", " ")


def p_text(p):
    return f"{p:.0e}" if p < 0.001 else f"{p:.3f}"


def span(values, decimals, sign=True):
    """From the smallest to the largest magnitude: `+a–b` (all positive), `−a to −b` (all
    negative), else `a to b` from the lowest; one value when they round alike."""
    fmt = (lambda x: signed(x, decimals)) if sign else (lambda x: plain(x, decimals))
    if all(v < 0 for v in values):
        lo, hi = min(values, key=abs), max(values, key=abs)
    else:
        lo, hi = min(values), max(values)
    if fmt(lo) == fmt(hi):
        return fmt(lo)
    if lo >= 0:
        return f"{fmt(lo)}–{plain(hi, decimals)}"
    return f"{fmt(lo)} to {fmt(hi)}"


def wilson(successes, trials):
    n = trials
    p = successes / n
    denominator = 1 + Z95 * Z95 / n
    centre = (p + Z95 * Z95 / (2 * n)) / denominator
    half = Z95 / denominator * math.sqrt(p * (1 - p) / n + Z95 * Z95 / (4 * n * n))
    lower = 0.0 if successes == 0 else max(centre - half, 0.0)
    upper = 1.0 if successes == trials else min(centre + half, 1.0)
    return p, lower, upper


def pct(interval):
    e, lo, hi = interval
    return f"{100 * e:.0f} % [{100 * lo:.0f}, {100 * hi:.0f}]"


def rank_sum_p(x, y):
    """Two-sided Wilcoxon rank-sum p, as `gaitlab`'s `rank_sum_test` (normal, tie and
    continuity corrections)."""
    n1, n2 = len(x), len(y)
    n = n1 + n2
    pooled = sorted([(v, True) for v in x] + [(v, False) for v in y], key=lambda p: p[0])
    w, ties, start = 0.0, 0.0, 0
    while start < n:
        end = start
        while end < n and pooled[end][0] == pooled[start][0]:
            end += 1
        w += (start + end + 1) / 2 * sum(1 for p in pooled[start:end] if p[1])
        t = end - start
        ties += t**3 - t
        start = end
    variance = n1 * n2 / 12 * ((n + 1) - ties / (n * (n - 1)))
    if variance <= 0:
        return 1.0
    deviation = w - n1 * (n + 1) / 2
    corrected = 0.0 if deviation == 0 else deviation - 0.5 * math.copysign(1, deviation)
    return min(math.erfc(abs(corrected / math.sqrt(variance)) / math.sqrt(2)), 1.0)


# ---- the output folders -------------------------------------------------------------------


class Evaluation:
    """An `evaluate` output folder (`evaluation.json`)."""

    def __init__(self, folder, preset):
        self.folder = Path(folder)
        self.e = load(self.folder / "evaluation.json")
        if self.e["preset"] != preset:
            sys.exit(f"{folder}: preset `{self.e['preset']}`, expected `{preset}`")
        if self.e["interrupted"] or self.e["incomplete_cells"]:
            sys.exit(f"{folder}: the evaluation is incomplete ({len(self.e['incomplete_cells'])} cells): finish it first")
        self.report = (self.folder / "report.md").read_text()

    def scenarios(self):
        return [(s[0]["name"], s[1], s[0]) for s in self.e["scenarios"]]

    def episodes_of(self, scenario):
        return next(n for name, n, _ in self.scenarios() if name == scenario)

    def runs(self, controller):
        return sum(1 for c in self.e["controllers"] if c["controller"] == controller)

    def kinds(self):
        out = []
        for c in self.e["controllers"]:
            if c["controller"] not in out:
                out.append(c["controller"])
        return out

    def cell(self, controller, terrain, scenario):
        return next(
            (c for c in self.e["cells"] if (c["controller"], c["terrain"], c["scenario"]) == (controller, terrain, scenario)),
            None,
        )

    def median(self, cell, metric):
        return dict((k, v) for k, v in cell["medians"])[metric]

    def falls(self, controller, scenario):
        cells = [c for c in self.e["cells"] if c["controller"] == controller and c["scenario"] == scenario]
        return sum(c["falls"] for c in cells), sum(c["episodes"] for c in cells)

    def across(self, terrain, metric, scenario="nominal"):
        return next(
            (
                c
                for c in self.e["across_runs"]
                if (c["a"], c["b"], c["terrain"], c["scenario"], c["metric"])
                == ("anffopid", "mciwo-nn", terrain, scenario, metric)
            ),
            None,
        )

    def run_claims(self, terrain, metric, scenario="nominal"):
        return [
            c
            for c in self.e["claims"]
            if (c["a"], c["b"], c["terrain"], c["scenario"], c["metric"])
            == ("anffopid", "mciwo-nn", terrain, scenario, metric)
        ]

    def pooled(self, scenario):
        return next(
            (p for p in self.e["pooled_falls"] if (p["a"], p["b"], p["scenario"]) == ("anffopid", "mciwo-nn", scenario)),
            None,
        )


def stamp(*folders):
    """`<git hash> on <date>` of the code and day that computed the units of `folders` (from the
    units' provenance); warns when they differ."""
    versions, started = set(), []
    for folder in folders:
        for f in sorted(Path(folder).glob("units/*.json")):
            p = load(f)["provenance"]
            versions.add(p["code_version"])
            started.append(p["started_unix_s"])
    if not versions:
        sys.exit(f"no unit files in {', '.join(map(str, folders))}: not an output folder of gaitlab")
    if len(versions) > 1:
        print(f"warning: {', '.join(map(str, folders))} were computed by {', '.join(sorted(versions))}", file=sys.stderr)
    hashes = []
    for v in sorted(versions):
        m = re.search(r"git ([0-9a-f]+)(-dirty)?", v)
        hashes.append(f"{m.group(1)[:7]}{m.group(2) or ''}" if m else v)
    day = datetime.datetime.fromtimestamp(max(started), datetime.timezone.utc).strftime("%Y-%m-%d")
    return f"{' and '.join(hashes)} on {day}"


def runs_text(n):
    return f"{n} training run{'' if n == 1 else 's'}"


def regenerated(when):
    return f"Regenerated by `{SCRIPT}` at {when}."


# ---- the verdicts ----------------------------------------------------------------------------


def verdict(c, first=True):
    """`evaluate`'s verdict across training runs, in the tables' words."""
    if c is None:
        return "no paired episodes"
    a, b, n = c["a_better"], c["b_better"], c["runs"]
    runs = " runs" if first else ""
    if a == n and b == 0:
        return f"holds in {n} of {n}{runs}"
    if b == n and a == 0:
        return f"reversed in {n} of {n}{runs}"
    if a == 0 and b == 0:
        return "not shown in any run" if first else "not shown"
    if b == 0:
        return f"holds in {a} of {n}{runs}"
    if a == 0:
        return f"reversed in {b} of {n}{runs}"
    return f"holds in {a} of {n}{runs}, reversed in {b}"


def overall(ev, metric):
    """`holds`, `reversed`, `not shown` or `mixed` over the paper's terrains."""
    cs = [ev.across(t, metric) for t in TERRAINS]
    if any(c is None for c in cs):
        return "mixed"
    if all(c["a_better"] == c["runs"] for c in cs):
        return "holds"
    if all(c["b_better"] == c["runs"] for c in cs):
        return "reversed"
    if all(c["a_better"] == 0 and c["b_better"] == 0 for c in cs):
        return "not shown"
    return "mixed"


def differences(ev, metric, terrains=TERRAINS):
    scale, decimals = METRICS[metric][2], METRICS[metric][3]
    values = [scale * c["median_difference"] for t in terrains for c in ev.run_claims(t, metric)]
    return span(values, decimals) if values else ""


def report_claims(report):
    """The claims of `reproduce`'s report.md: (figures, statement, supported, evidence)."""
    claims = []
    for m in re.finditer(r"^- \*\*(.+?)\*\* — (.+?) \*\*(supported|NOT supported)[^*]*\*\* (.*)$", report, re.M):
        claims.append((m.group(1), m.group(2), m.group(3) == "supported", m.group(4)))
    if len(claims) != 6:
        sys.exit(f"found {len(claims)} claims in report.md, expected 6: has its format changed?")
    return claims


def check(name, computed, reported):
    if computed != reported:
        sys.exit(f"{name}: recomputed from the JSON it {'holds' if computed else 'fails'}, report.md says otherwise")


# ---- the blocks ------------------------------------------------------------------------------


def tour_compare(metrics, when):
    up = {m["controller"]: m for m in metrics if m["terrain"] == "stairs-up"}
    a, b = up["anffopid"], up["mciwo-nn"]
    lines = [
        "```text",
        "| terrain | stairs-up | stairs-up |",
        "…",
        f"| RMS leg joint error (rad) | {a['rms_leg_error_rad']:.4f} | {b['rms_leg_error_rad']:.4f} |",
        f"| mean abs τ legs (N·m) | {a['mean_abs_leg_torque_nm']:.3f} | {b['mean_abs_leg_torque_nm']:.3f} |",
        f"| ZMP inside support polygon | {100 * a['zmp_inside_fraction']:.1f} % | {100 * b['zmp_inside_fraction']:.1f} % |",
        "…",
        "recording: recordings/compare-stairs-up.rrd (open it with `rerun recordings/compare-stairs-up.rrd`)",
        "…",
        "Open all three together: rerun recordings/compare-*.rrd",
        "```",
        "",
    ]
    by = lambda t, c: next(m for m in metrics if m["terrain"] == t and m["controller"] == c)
    found = []
    for key, does in (("rms_leg_error_rad", "tracks closer"), ("mean_abs_leg_torque_nm", "needs less torque")):
        lower = {min(("anffopid", "mciwo-nn"), key=lambda c: by(t, c)[key]) for t in TERRAINS}
        if len(lower) == 1:
            found.append(f"{NAMES[lower.pop()]} {does}")
        else:
            found.append(f"which controller {does} depends on the terrain")
    lines += [
        "One table per terrain (`flat`, `stairs-up`, `stairs-down`), ANFFOPID beside MCIWO-NN, the same",
        f"numbers in `recordings/compare-metrics.json`: on every terrain {', '.join(found)}.",
        f"{regenerated(when)}",
    ]
    return "\n".join(lines)


def robustness_rows(ev, scenario):
    """`evaluate`'s report rows of the robustness table for `scenario` (as its report.md has them)."""
    rows = []
    mine = [c for c in ev.e["across_runs"] if (c["a"], c["b"], c["scenario"]) == ("anffopid", "mciwo-nn", scenario)]
    holds = sum(1 for c in mine if c["a_better"] == c["runs"])
    reversed_ = sum(1 for c in mine if c["b_better"] == c["runs"])
    tally = f"{holds} / {reversed_} / {len(mine) - holds - reversed_}" if mine else "—"
    p = ev.pooled(scenario)
    who = "no difference" if p["better"] is None else f"{p['better']} falls less"
    paired = f"{p['a_only']} / {p['b_only']} of {p['pairs']} pairs, p = {p['p_holm']:.3f} ({who})"
    for kind in ev.kinds():
        falls, n = ev.falls(kind, scenario)
        subject = kind == "anffopid"
        rows.append(
            f"| {scenario} | {kind} | {falls} / {n} | {pct(wilson(falls, max(n, 1)))} | "
            f"{paired if subject else ''} | {tally if subject else ''} |"
        )
    return rows


def tour_evaluate(ev, when):
    rows = [r for r in robustness_rows(ev, "sensing") if "| pid |" not in r]
    for r in rows:
        if r not in ev.report:
            sys.exit(f"the row `{r}` computed from evaluation.json is not in {ev.folder}/report.md: fix docs_numbers.py")
    cells = len(ev.e["cells"])
    episodes = len(ev.e["episodes"])
    units = len(list(ev.folder.glob("units/*.json")))
    kinds, contestants = len(ev.kinds()), len(ev.e["controllers"])
    lines = [
        "```text",
        f"== evaluate, preset quick: {kinds} controllers as {contestants} contestants (a trained one once per training "
        f"run) on {cells} cells, {episodes} episodes (seeds {ev.e['first_seed']}..), in {units} units of ≤ 10 episodes ==",
        f"{units} units to compute, about … s on … threads at most (walks timed to their end: a fall ends one early)",
        "…",
        *rows,
        "…",
        "evaluation written to recordings/evaluate",
        "```",
        "",
    ]
    fell = [(k, *ev.falls(k, "sensing")) for k in ("anffopid", "mciwo-nn")]
    falling = [(k, f, n) for k, f, n in fell if f > 0]
    if not falling:
        sentence = f"Here neither trained controller falls under noisy sensing (0 of {fell[0][2]} each)."
    elif len(falling) == 1:
        k, f, n = falling[0]
        sentence = f"Already here {NAMES[k]} falls under noisy sensing ({f} of {n})."
    else:
        sentence = "Already here both fall under noisy sensing (" + ", ".join(
            f"{NAMES[k]} {f} of {n}" for k, f, n in falling
        ) + ")."
    lines += [sentence, regenerated(when)]
    return "\n".join(lines)


def tour_reproduce(folder, ev, when):
    r = load(Path(folder) / "report.json")
    claims = report_claims((Path(folder) / "report.md").read_text())
    runs = sum(len(s["best_costs"]) for s in r["summaries"])
    walks = len({m["terrain"] for m in load(Path(folder) / "metrics.json")["episodes"]})
    blocks = len(list(Path(folder).glob("units/ep-*.json")))
    lines = [
        "```text",
        f"== reproduce, preset quick: {runs} optimiser runs (Figs. 7–8), {walks} terrain walks (Figs. 11–16) and {blocks} "
        "blocks of held-out episodes deciding the controller claims (Figs. 9–16, `evaluate --preset quick`), one unit each ==",
        "…",
        "== the paper's claims ==",
    ]
    for figures, statement, holds, _ in claims:
        lines.append(f"[{'holds' if holds else 'FAILS'}] {figures:<17} {statement}")
    lines += [
        "…",
        "Read recordings/reproduce/report.md; open the recordings with: rerun recordings/reproduce/*.rrd",
        "```",
        "",
        regenerated(when),
    ]
    return "\n".join(lines)


def optimiser_claim(r, values, what, unit, decimals):
    """Fig. 7 (best cost) or Fig. 8 (torque): (holds, text)."""
    paper = [s for s in r["summaries"] if s["optimizer"] in PAPER_OPTIMISERS]
    med = {s["optimizer"]: statistics.median(values(s)) for s in paper}
    isma = next(s for s in paper if s["optimizer"] == "isma")
    p = {s["optimizer"]: rank_sum_p(values(isma), values(s)) for s in paper if s["optimizer"] != "isma"}
    best = min(paper, key=lambda s: med[s["optimizer"]])["optimizer"]
    beats = [NAMES[o] for o in p if med["isma"] < med[o] and p[o] < 0.05]
    if best == "isma":
        runner = min((o for o in p), key=lambda o: med[o])
        text = (
            f"**holds**: ISMA's median {what} is the lowest ({med['isma']:.{decimals}f}{unit} vs {NAMES[runner]} "
            f"{med[runner]:.{decimals}f}{unit}, p = {p_text(p[runner])})"
        )
    else:
        text = (
            f"**not supported**: {NAMES[best]} is lower (median {what} {med[best]:.{decimals}f}{unit} vs ISMA "
            f"{med['isma']:.{decimals}f}{unit}, p = {p_text(p[best])})"
        )
    if not beats:
        text += "; ISMA beats none of the others significantly"
    elif len(beats) == len(p):
        text += "; ISMA beats every other significantly"
    else:
        text += f"; ISMA beats only {' and '.join(beats)}" if len(beats) == 1 else f"; ISMA beats {', '.join(beats[:-1])} and {beats[-1]}"
    return best == "isma", text


def controller_claim(ev, metric):
    status = overall(ev, metric)
    unit = METRICS[metric][4]
    cs = [ev.across(t, metric) for t in TERRAINS]
    n = cs[0]["runs"] if cs[0] else 0
    if status == "holds":
        return True, f"**holds**: in {n} of {n} runs on every terrain ({differences(ev, metric)} {unit})"
    if status == "reversed":
        noun = METRICS[metric][1]
        lower = "higher" if metric == "zmp_inside_fraction" else "lower"
        return False, (
            f"**reversed**: MCIWO-NN's {noun} is {lower} in {n} of {n} training runs on every terrain "
            f"({differences(ev, metric)} {unit})"
        )
    if status == "not shown":
        return False, "**not shown** in any run"
    parts = [f"{t.replace('-', ' ')}: {verdict(c)}" for t, c in zip(TERRAINS, cs)]
    return False, f"**not supported**: {'; '.join(parts)}"


def zmp_claim(ev, evidence, holds):
    m = re.search(r"inside ≥ \d+ % in every cell: (yes|no); flat more centred than both stairs in every controller and "
                  r"training run: (yes|no) \((\d+) of (\d+) tests\)", evidence)
    if not m:
        sys.exit("report.md's Fig. 16 evidence has changed its format: fix docs_numbers.py")
    inside_ok, centred, shown, tests = m.group(1) == "yes", m.group(2) == "yes", int(m.group(3)), int(m.group(4))
    inside = [
        100 * ev.median(ev.cell(k, t, "nominal"), "zmp_inside_fraction")["estimate"]
        for k in ("anffopid", "mciwo-nn")
        for t in TERRAINS
    ]
    check("Fig. 16 (inside)", all(
        ev.median(ev.cell(k, t, "nominal"), "zmp_inside_fraction")["lower"] >= 0.99
        for k in ("anffopid", "mciwo-nn") for t in TERRAINS), inside_ok)
    margins = []
    for k in ("anffopid", "mciwo-nn"):
        for run in range(ev.runs(k)):
            for t in TERRAINS:
                xs = [
                    r["metrics"]["mean_zmp_margin_m"]
                    for r in ev.e["episodes"]
                    if (r["controller"], r["run"], r["terrain"], r["scenario"]) == (k, run, t, "nominal")
                    and not r["interrupted"] and not r["metrics"]["fell"]
                ]
                if xs:
                    margins.append(1000 * statistics.median(xs))
    check("Fig. 16", inside_ok and centred, holds)
    inside_span = span(inside, 0, sign=False)
    margin_span = span(margins, 0, sign=False)
    if inside_ok and centred:
        return f"**holds**: inside on {inside_span} % of loaded steps, and flat ground more centred in all {tests} tests (median margins {margin_span} mm)"
    where = f"inside on {inside_span} % of loaded steps" + ("" if inside_ok else ", below 99 % in some cell")
    centre = (
        f"flat ground more centred in all {tests} tests"
        if centred
        else "flat ground is not more centred" + (f" (shown in {shown} of {tests} tests;" if shown else " (")
    )
    close = "(" if centred else ""
    return f"**not supported**: {where}, {'and' if centred else 'but'} {centre} {close}median margins {margin_span} mm on every terrain)"


def cmaes_row(r):
    s = {x["optimizer"]: x for x in r["summaries"]}
    if "isma" not in s or "cmaes" not in s:
        return "not run"
    out = []
    for values, what, unit, decimals in (
        (lambda x: x["best_costs"], "median J", "", 3),
        (lambda x: x["torque_per_run"], "median torque", " N·m", 3),
    ):
        i, c = statistics.median(values(s["isma"])), statistics.median(values(s["cmaes"]))
        p = rank_sum_p(values(s["isma"]), values(s["cmaes"]))
        if f"p = {p:.3f}" not in (r["versus_cmaes"] or ""):
            sys.exit(f"ISMA vs CMA-ES: p = {p:.3f} is not in report.json's versus_cmaes: fix docs_numbers.py")
        numbers = f"{what} {c:.{decimals}f}{unit} vs ISMA {i:.{decimals}f}{unit}, p = {p_text(p)}"
        if p < 0.05:
            out.append((f"CMA-ES is lower" if c < i else "ISMA is lower", numbers))
        else:
            out.append(("no difference", numbers))
    (cost, cost_numbers), (torque, torque_numbers) = out
    torque_text = "no difference" if torque == "no difference" else f"{torque} ({torque_numbers})"
    return f"**{cost}**: {cost_numbers}; torque: {torque_text}"


def robustness_row(ev):
    better, same = [], []
    for name, _, _ in ev.scenarios():
        if name == "nominal":
            continue
        p = ev.pooled(name)
        noun = SCENARIO_NOUNS.get(name, name)
        if p is None or p["better"] is None:
            same.append(noun)
            continue
        fa, na = ev.falls("anffopid", name)
        fb, nb = ev.falls("mciwo-nn", name)
        better.append(
            f"{NAMES[p['better']]} falls less under {noun} (ANFFOPID {100 * fa / na:.0f} %, MCIWO-NN {100 * fb / nb:.0f} %)"
        )
    parts = list(better)
    if same:
        listed = same[0] if len(same) == 1 else f"{', '.join(same[:-1])} and {same[-1]}"
        parts.append(f"{listed}: no difference in falls")
    text = "; ".join(parts)
    return text[0].upper() + text[1:]


def claims_table(rd, ev, when):
    r = load(Path(rd) / "report.json")
    if r["interrupted"]:
        sys.exit(f"{rd}: the optimiser comparison was interrupted: finish it first")
    claims = report_claims((Path(rd) / "report.md").read_text())
    holds7, fig7 = optimiser_claim(r, lambda s: s["best_costs"], "J", "", 3)
    holds8, fig8 = optimiser_claim(r, lambda s: s["torque_per_run"], "torque", " N·m", 3)
    check("Fig. 7", holds7, claims[0][2])
    check("Fig. 8", holds8, claims[1][2])
    rows = []
    for i, metric in ((2, "rms_leg_error_rad"), (3, "mean_abs_leg_torque_nm"), (4, "mean_lateral_deviation_m")):
        holds, text = controller_claim(ev, metric)
        check(claims[i][0], holds, claims[i][2])
        rows.append(text)
    fig16 = zmp_claim(ev, claims[5][3], claims[5][2])
    ev_link = "[evaluation](docs/evaluation.md#results-of-gaitlab-evaluate---preset-default)"
    lines = [
        "| the paper's claim | here | details |",
        "|---|---|---|",
        f"| ISMA reaches the lowest cost (Fig. 7) | {fig7} | [results](docs/results.md#optimiser-comparison) |",
        f"| ISMA's controllers need the least torque (Fig. 8) | {fig8} | [results](docs/results.md#the-papers-claims) |",
        f"| ANFFOPID tracks better than MCIWO-NN (Fig. 9) | {rows[0]} | {ev_link} |",
        f"| ANFFOPID needs less torque (Fig. 10) | {rows[1]} | {ev_link} |",
        f"| ANFFOPID's footsteps follow the line better (Figs. 12, 14, 15) | {rows[2]} | {ev_link} |",
        f"| the ZMP stays inside, more centred on flat ground (Fig. 16) | {fig16} | [results](docs/results.md#the-servo-real-plant-and-the-stabiliser) |",
        f"| (not in the paper) ISMA against CMA-ES | {cmaes_row(r)} | [results](docs/results.md#optimiser-comparison) |",
        f"| (not in the paper) robustness | {robustness_row(ev)} | {ev_link} |",
        "",
        regenerated(when),
    ]
    return "\n".join(lines)


def findings(ev):
    """The evaluation's answer, in words: (answer, sentence)."""
    shown, reversed_, not_shown, mixed = [], [], [], []
    for metric in DOES:
        status = overall(ev, metric)
        {"holds": shown, "reversed": reversed_, "not shown": not_shown, "mixed": mixed}[status].append(metric)
    parts = [f"ANFFOPID {DOES[m]}" for m in shown] + [f"MCIWO-NN {DOES[m]}" for m in reversed_]
    sentence = ""
    if parts:
        sentence += f"in every training run and on every terrain {', and '.join(parts)}"
    if mixed:
        sentence += ("; " if sentence else "") + "it depends on the training run or the terrain whether ANFFOPID " + " or ".join(
            DOES[m] for m in mixed
        )
    if not_shown:
        nouns = [METRICS[m][1] for m in not_shown]
        listed = nouns[0] if len(nouns) == 1 else f"{', '.join(nouns[:-1])} or {nouns[-1]}"
        sentence += ("; " if sentence else "") + f"no run shows either controller better in {listed} (nominal episodes)"
    answer = "Yes" if len(shown) == len(DOES) else "No" if not shown else "Partly"
    return answer, sentence + ". " + robustness_row(ev) + "."


def evaluation_summary(ev, when):
    runs = max(ev.runs(k) for k in ev.kinds())
    answer, sentence = findings(ev)
    return "\n".join([
        f"On the default preset ({thousands(len(ev.e['episodes']))} episodes, {runs_text(runs)} of each trained "
        f"controller), {sentence[0].lower() + sentence[1:]} The tables are in "
        "[Results](#results-of-gaitlab-evaluate---preset-default).",
        regenerated(when),
    ])


def evaluation_results(ev, when):
    runs = max(ev.runs(k) for k in ev.kinds())
    answer, sentence = findings(ev)
    n = ev.episodes_of("nominal")
    first = ev.e["first_seed"]
    lines = [
        f"Real plant, stabiliser on, {runs_text(runs)} of each trained controller, "
        f"{thousands(len(ev.e['episodes']))} episodes. **Does the paper's claim hold on held-out episodes? {answer}:** "
        f"{sentence[0].lower() + sentence[1:]}",
        "",
        f"Each claim was tested per training run (run k of ANFFOPID against run k of MCIWO-NN) on {n} paired nominal "
        f"episodes per terrain (seeds {first}–{first + n - 1}), Holm over all {thousands(len(ev.e['claims']))} claims of "
        "the evaluation; ranges are of the per-run medians of ANFFOPID − MCIWO-NN, r the rank-biserial (+ favours "
        "ANFFOPID):",
        "",
        "| paper's claim (ANFFOPID vs MCIWO-NN) | flat | stairs up | stairs down |",
        "|---|---|---|---|",
    ]
    for metric, (label, _, scale, decimals, unit) in METRICS.items():
        cells = []
        for i, t in enumerate(TERRAINS):
            first_col = i == 0
            c = ev.across(t, metric)
            if metric == "falls":
                fa, na = ev.cell("anffopid", t, "nominal")["falls"], ev.cell("anffopid", t, "nominal")["episodes"]
                fb, nb = ev.cell("mciwo-nn", t, "nominal")["falls"], ev.cell("mciwo-nn", t, "nominal")["episodes"]
                if fa == 0 and fb == 0:
                    cells.append("no falls either" + (f" (0/{na} each)" if first_col else ""))
                else:
                    cells.append(f"{verdict(c, first_col)} (ANFFOPID {fa}/{na}, MCIWO-NN {fb}/{nb})")
                continue
            text = verdict(c, first_col)
            if c and c["runs"] > 0 and (c["a_better"] == c["runs"] or c["b_better"] == c["runs"]):
                diff = differences(ev, metric, [t])
                if first_col:
                    effects = span([x["effect"] for x in ev.run_claims(t, metric)], 2)
                    text = (f"**{text}**" if c["a_better"] == c["runs"] else text) + f" (median {diff} {unit}, r = {effects})"
                else:
                    text += f" ({diff} {unit})"
            cells.append(text)
        lines.append(f"| {label} | {' | '.join(cells)} |")
    lines += ["", regenerated(when)]
    return "\n".join(lines)


def evaluation_robustness(ev, when):
    runs = max(ev.runs(k) for k in ev.kinds())
    lines = [
        f"Robustness, falls pooled over terrains and the {runs_text(runs)} and paired on the same episodes (exact "
        "McNemar, Holm over scenarios and controller pairs); a rate with its Wilson 95 % interval:",
        "",
        "| scenario | ANFFOPID falls | MCIWO-NN falls | PID preset falls | only ANFFOPID / only MCIWO-NN fell | verdict |",
        "|---|---|---|---|---|---|",
    ]
    for name, _, scenario in ev.scenarios():
        label = name.replace("-", " ")
        if scenario["family"].get("family") == "terrain":
            label += f" ({len(scenario['family']['terrains'])} unseen)"
        cols = []
        for k in ("anffopid", "mciwo-nn", "pid"):
            if k not in ev.kinds():
                cols.append("—")
                continue
            f, n = ev.falls(k, name)
            extra = "" if f == 0 else f" ({pct(wilson(f, n))})" if k != "pid" else f" ({100 * f / n:.0f} %)"
            cols.append(f"{f} / {n}{extra}")
        p = ev.pooled(name)
        if p is None:
            cols += ["—", "—"]
        else:
            cols.append(f"{p['a_only']} / {p['b_only']}")
            if p["better"] is None:
                cols.append("no difference" + (f" (p_Holm = {p_text(p['p_holm'])})" if p["a_only"] + p["b_only"] else ""))
            else:
                cols.append(f"**{NAMES[p['better']]} falls less** (p_Holm = {p_text(p['p_holm'])})")
        lines.append(f"| {label} | {' | '.join(cols)} |")
    lines += ["", regenerated(when)]
    return "\n".join(lines)


def evaluation_push(ev, when):
    kinds = [k for k in ("pid", "anffopid", "mciwo-nn") if k in ev.kinds()]
    curves = ev.e["push_recovery"]
    lines = [
        "Pushes: the largest impulse (N·s) survived in ≥ 90 % of the `push` episodes at it and at every smaller one "
        "(training runs pooled; — = not even the smallest; `report.md` has every point):",
        "",
        f"| terrain | direction | {' | '.join(NAMES[k] for k in kinds)} |",
        "|---|---|" + "---|" * len(kinds),
    ]
    seen = []
    for c in curves:
        if (c["terrain"], c["direction"]) not in seen:
            seen.append((c["terrain"], c["direction"]))
    for t, d in seen:
        vals = []
        for k in kinds:
            c = next((x for x in curves if (x["controller"], x["terrain"], x["direction"]) == (k, t, d)), None)
            vals.append("—" if c is None or c["largest_survived_ns"] is None else f"{c['largest_survived_ns']:g}")
        lines.append(f"| {t.replace('-', ' ')} | {d} | {' | '.join(vals)} |")
    lines += ["", regenerated(when)]
    return "\n".join(lines)


# ---- writing ---------------------------------------------------------------------------------


def write_blocks(doc, blocks):
    """Replaces each block's text between its markers in `doc`; prints the blocks if `doc` is
    empty."""
    if not doc:
        for name, text in blocks.items():
            print(f"<!-- docs-numbers:{name} -->\n{text}\n")
        return
    path = Path(doc)
    text = path.read_text()
    for name, block in blocks.items():
        begin, end = f"<!-- docs-numbers:{name}:begin -->", f"<!-- docs-numbers:{name}:end -->"
        if text.count(begin) != 1 or text.count(end) != 1:
            sys.exit(f"{doc}: needs exactly one `{begin}` and one `{end}`")
        start, stop = text.index(begin) + len(begin), text.index(end)
        text = text[:start] + "\n" + block + "\n" + text[stop:]
    path.write_text(text)
    print(f"{len(blocks)} blocks written into {doc}: {', '.join(blocks)}")


def main(compare, evaluate_quick, reproduce_quick, reproduce_default, evaluate_default=None):
    evaluate_default = evaluate_default or str(Path(reproduce_default) / "evaluate")
    eq = Evaluation(evaluate_quick, "quick")
    ed = Evaluation(evaluate_default, "default")
    Evaluation(Path(reproduce_quick) / "evaluate", "quick")
    quick_when = stamp(evaluate_quick)
    readme = {
        "tour-compare": tour_compare(load(compare), quick_when),
        "tour-evaluate": tour_evaluate(eq, quick_when),
        "tour-reproduce": tour_reproduce(reproduce_quick, eq, stamp(reproduce_quick, Path(reproduce_quick) / "evaluate")),
        "claims": claims_table(reproduce_default, ed, stamp(reproduce_default, evaluate_default)),
    }
    default_when = stamp(evaluate_default if list(Path(evaluate_default).glob("units/*.json")) else reproduce_default)
    evaluation = {
        "evaluation-summary": evaluation_summary(ed, default_when),
        "evaluation-claims": evaluation_results(ed, default_when),
        "evaluation-robustness": evaluation_robustness(ed, default_when),
        "evaluation-push": evaluation_push(ed, default_when),
    }
    write_blocks(os.environ.get("README", "README.md"), readme)
    write_blocks(os.environ.get("EVALUATION_DOC", "docs/evaluation.md"), evaluation)


if __name__ == "__main__":
    if len(sys.argv) not in (5, 6):
        sys.exit(__doc__)
    main(*sys.argv[1:])
