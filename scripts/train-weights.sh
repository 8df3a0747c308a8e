#!/usr/bin/env bash
# Regenerates the shipped weights in assets/weights/ exactly as they were made: each controller
# trained by its paper's optimiser (ANFFOPID by ISMA, MCIWO-NN by MCIWO) on the cost J over the
# three terrains, with the same budget (30 x 50 evaluations, the paper preset's) and the same seed.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release
./target/release/gaitlab train --controller anffopid --optimizer isma --population 30 --iterations 50 --seed 1 --out assets/weights/anffopid.json
./target/release/gaitlab train --controller mciwo-nn --optimizer mciwo --population 30 --iterations 50 --seed 1 --out assets/weights/mciwo-nn.json
