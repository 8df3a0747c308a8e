#!/usr/bin/env bash
# Walks every zoo robot the walking commands take over the three built-in terrains with the PID
# preset on the real plant with the stabiliser, seeds 0-4, and prints one markdown row per robot
# and terrain: falls, routes completed, footsteps completed, ZMP inside the support polygon, and
# when they fell.
# Usage: scripts/zoo-walks.sh [robot ...]   (default: g1 icub)
# A robot is a zoo name, or the arguments that name one, quoted as one word, e.g.
#   scripts/zoo-walks.sh g1 "--urdf path/to/robot.urdf --visual-collision"
# (the row is labelled with the URDF's file stem).
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release --quiet
bin=target/release/gaitlab
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
robots=("$@")
[ ${#robots[@]} -gt 0 ] || robots=(g1 icub)
echo "| robot | terrain | falls (of 5) | routes completed (of 5) | footsteps completed | ZMP inside (mean) | fell at (s) |"
echo "|---|---|---|---|---|---|---|"
for spec in "${robots[@]}"; do
  if [[ $spec == --* ]]; then
    read -r -a args <<<"$spec"
    robot=$(for ((i = 0; i < ${#args[@]}; i++)); do [ "${args[i]}" = --urdf ] && basename "${args[i + 1]}" .urdf; done; true)
    robot=${robot%%.*}
  else
    args=(--robot "$spec")
    robot=$spec
  fi
  for terrain in flat stairs-up stairs-down; do
    files=()
    for seed in 0 1 2 3 4; do
      m="$tmp/$robot-$terrain-$seed.json"
      if "$bin" simulate "${args[@]}" --terrain "$terrain" --controller pid --seed "$seed" \
          --metrics "$m" >/dev/null 2>"$tmp/err"; then
        files+=("$m")
      else
        echo "| $robot | $terrain | not planned: $(grep -v "^warning: " "$tmp/err" | head -c 240 | tr '\n|' '  ') | | | | |"
        continue 2
      fi
    done
    python3 - "${files[@]}" <<'PY'
import json, sys
ms = [json.load(open(f)) for f in sys.argv[1:]]
name = sys.argv[1].rsplit('/', 1)[1].rsplit('-', 1)[0]
robot, terrain = name.split('-', 1)
falls = sum(m['fell'] for m in ms)
routes = sum(m['route_completed'] for m in ms)
steps = ', '.join(f"{m['footsteps_completed']}/{m['footsteps_planned']}" for m in ms)
zmp = sum(m['zmp_inside_fraction'] for m in ms) / len(ms)
at = ', '.join(f"{m['sim_time_s']:.2f}" for m in ms if m['fell']) or '—'
print(f"| {robot} | {terrain} | {falls} | {routes} | {steps} | {100 * zmp:.1f} % | {at} |")
PY
  done
done
