#!/usr/bin/env bash
# Regenerates the results tables of docs/results.md and writes them into that file
# between the `results-tables` markers:
#   1. the shipped weights (assets/weights/), one unperturbed walk per terrain (`gaitlab compare`);
#   2. the cross-training table: each controller trained by each of the two paper optimisers.
#      The diagonal is the shipped weights; the off-diagonal cells (ANFFOPID by MCIWO, MCIWO-NN
#      by ISMA) are trained here with the shipped weights' budget, seed and terrains, unless
#      their weights are already in $RESULTS_DIR (delete them to retrain). Training both takes
#      tens of minutes of CPU (see docs/results.md).
# Environment: RESULTS_DIR (default recordings/results), POPULATION and ITERATIONS (default 30
# and 50, the shipped weights' budget), DOC (default docs/results.md; empty: print only), GAITLAB
# (a gaitlab binary to use instead of building the release one).
set -euo pipefail
cd "$(dirname "$0")/.."
dir="${RESULTS_DIR:-recordings/results}"
population="${POPULATION:-30}"
iterations="${ITERATIONS:-50}"
readme="${DOC-docs/results.md}"
mkdir -p "$dir"
if [ -n "${GAITLAB:-}" ]; then
    bin="$GAITLAB"
else
    cargo build --release --quiet
    bin=./target/release/gaitlab
fi

$bin compare --metrics "$dir/shipped.json" --out "$dir/shipped.rrd" >/dev/null
for pair in "anffopid mciwo" "mciwo-nn isma"; do
    read -r controller optimizer <<<"$pair"
    weights="$dir/$controller-by-$optimizer.json"
    if [ ! -f "$weights" ]; then
        $bin train --controller "$controller" --optimizer "$optimizer" --population "$population" \
            --iterations "$iterations" --seed 1 --out "$weights"
    fi
    for terrain in flat stairs-up stairs-down; do
        $bin simulate --controller "$controller" --weights "$weights" --terrain "$terrain" \
            --metrics "$dir/$controller-by-$optimizer-$terrain.json" >/dev/null
    done
done
python3 scripts/results_tables.py "$dir" "$readme"
