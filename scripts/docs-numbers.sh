#!/usr/bin/env bash
# Regenerates the numbers of README.md (the tour's excerpts, the claims table) and of
# docs/evaluation.md (summary, claims per terrain, robustness, push recovery), written between
# their `<!-- docs-numbers:NAME:begin -->` / `end` markers, each block ending with the git hash
# and day of the code that computed it (from the output folders' unit files). Runs, into
# $RESULTS_DIR:
#   1. `gaitlab compare --metrics compare-metrics.json` (the tour's `cargo run --release`);
#   2. `gaitlab evaluate --preset quick` (the tour's step 3, about a minute);
#   3. `gaitlab reproduce --preset quick` (the tour's step 4, about a minute);
#   4. `gaitlab reproduce --preset default` (the claims table; about 6 min of 2 cores): its
#      `evaluate/` folder is what `gaitlab evaluate --preset default` writes (the same plan, seeds
#      and weights; byte for byte), so it serves docs/evaluation.md too.
# A folder given in the environment is reused instead of run: COMPARE_METRICS (a compare JSON),
# EVALUATE_QUICK, REPRODUCE_QUICK, REPRODUCE_DEFAULT, EVALUATE_DEFAULT (default
# $REPRODUCE_DEFAULT/evaluate). Other environment: RESULTS_DIR (default
# recordings/docs-numbers; its subfolders are replaced), GAITLAB (a gaitlab binary instead of
# building the release one), README and EVALUATION_DOC (default README.md, docs/evaluation.md;
# both empty: print the blocks only).
set -euo pipefail
cd "$(dirname "$0")/.."
dir="${RESULTS_DIR:-recordings/docs-numbers}"
mkdir -p "$dir"
if [ -n "${GAITLAB:-}" ]; then
    bin="$GAITLAB"
else
    cargo build --release --quiet
    bin=./target/release/gaitlab
fi

# run NAME COMMAND...: runs `gaitlab COMMAND... --out $dir/NAME` afresh, its output in $dir/NAME.txt.
run() {
    local name="$1"
    shift
    rm -rf "${dir:?}/$name"
    echo "gaitlab $* → $dir/$name" >&2
    local start=$SECONDS
    "$bin" "$@" --out "$dir/$name" >"$dir/$name.txt"
    echo "  $((SECONDS - start)) s" >&2
}

compare="${COMPARE_METRICS:-}"
if [ -z "$compare" ]; then
    compare="$dir/compare-metrics.json"
    echo "gaitlab compare → $compare" >&2
    "$bin" compare --metrics "$compare" --out "$dir/compare.rrd" >"$dir/compare.txt"
fi
evaluate_quick="${EVALUATE_QUICK:-}"
[ -n "$evaluate_quick" ] || { run evaluate-quick evaluate --preset quick; evaluate_quick="$dir/evaluate-quick"; }
reproduce_quick="${REPRODUCE_QUICK:-}"
[ -n "$reproduce_quick" ] || { run reproduce-quick reproduce --preset quick; reproduce_quick="$dir/reproduce-quick"; }
reproduce_default="${REPRODUCE_DEFAULT:-}"
[ -n "$reproduce_default" ] || { run reproduce-default reproduce --preset default; reproduce_default="$dir/reproduce-default"; }
evaluate_default="${EVALUATE_DEFAULT:-$reproduce_default/evaluate}"

README="${README-README.md}" EVALUATION_DOC="${EVALUATION_DOC-docs/evaluation.md}" \
    python3 scripts/docs_numbers.py "$compare" "$evaluate_quick" "$reproduce_quick" "$reproduce_default" "$evaluate_default"
