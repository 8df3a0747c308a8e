#!/usr/bin/env bash
# Regenerates the plant and stabiliser table of docs/results.md (between the `plant-tables` markers): the
# PID preset and the shipped weights on the real plant with the stabiliser on and off, and on
# the ideal plant without it, over the initial-pose seeds 0–9 of each terrain (training uses the
# unperturbed start only, so none of these episodes is a training episode): 270 episodes.
# Environment: RESULTS_DIR (default recordings/plant), BIN (default: the release build),
# DOC (default docs/results.md; empty: print only).
set -euo pipefail
cd "$(dirname "$0")/.."
dir="${RESULTS_DIR:-recordings/plant}"
readme="${DOC-docs/results.md}"
if [ -z "${BIN:-}" ]; then
    cargo build --release --quiet
    BIN=./target/release/gaitlab
fi
mkdir -p "$dir"
for setting in "real on" "real off" "ideal off"; do
    read -r plant balance <<<"$setting"
    for controller in pid anffopid mciwo-nn; do
        for terrain in flat stairs-up stairs-down; do
            for seed in 0 1 2 3 4 5 6 7 8 9; do
                echo "$plant $balance $controller $terrain $seed"
            done
        done
    done
done | xargs -P "$(nproc)" -n 5 sh -c '"$0" simulate --plant "$1" --balance "$2" --controller "$3" --terrain "$4" \
    --seed "$5" --metrics "'"$dir"'/$1-$2-$3-$4-$5.json" >/dev/null' "$BIN"
python3 scripts/plant_tables.py "$dir" "$readme"
