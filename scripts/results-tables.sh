#!/usr/bin/env bash
# Regenerates the README's results tables (section "Results") and writes them into README.md
# between the `results-tables` markers:
#   1. the shipped weights (assets/weights/), one unperturbed walk per terrain (`gaitlab compare`);
#   2. the cross-training table: each controller trained by each of the two paper optimisers.
#      The diagonal is the shipped weights; the off-diagonal cells (ANFFOPID by MCIWO, MCIWO-NN
#      by ISMA) are trained here with the shipped weights' budget, seed and terrains, unless
#      their weights are already in $RESULTS_DIR (delete them to retrain). Training both takes
#      tens of minutes of CPU (see the README).
# Environment: RESULTS_DIR (default recordings/results), POPULATION and ITERATIONS (default 30
# and 50, the shipped weights' budget), README (default README.md; empty: print only).
set -euo pipefail
cd "$(dirname "$0")/.."
dir="${RESULTS_DIR:-recordings/results}"
population="${POPULATION:-30}"
iterations="${ITERATIONS:-50}"
readme="${README-README.md}"
mkdir -p "$dir"
cargo build --release --quiet
bin=./target/release/gaitlab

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
