#!/usr/bin/env bash
# Regenerates the shipped weights in assets/weights/ exactly as they were made: each controller
# trained by its paper's optimiser (ANFFOPID by ISMA, MCIWO-NN by MCIWO) on the cost J over the
# three terrains (real plant, stabiliser on: the defaults), with the same budget (30 x 50
# evaluations, the paper preset's) and the same five optimiser seeds 1-5 for both. Seed 1 is
# the shipped default (anffopid.json, mciwo-nn.json); seeds 2-5 are <controller>-seed<N>.json,
# so that `evaluate` can report each claim across training runs. Both controllers of one seed
# train side by side (one thread each), so the wall time is about that of the slower one.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release
train() { # controller optimiser seed
    local out="assets/weights/$1.json"
    [ "$3" = 1 ] || out="assets/weights/$1-seed$3.json"
    RAYON_NUM_THREADS=1 ./target/release/gaitlab train --controller "$1" --optimizer "$2" \
        --population 30 --iterations 50 --seed "$3" --out "$out"
}
for seed in 1 2 3 4 5; do
    train anffopid isma "$seed" & a=$!
    train mciwo-nn mciwo "$seed" & m=$!
    wait "$a"
    wait "$m"
done
