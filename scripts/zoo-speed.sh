#!/usr/bin/env bash
# Standing and walking rates of the zoo robots against MuJoCo's standing rate on the same URDFs
# (docs/robots.md, "Speed against MuJoCo"): ROUNDS rounds (default 5), each `gaitlab bench
# --robot R` for the G1, Talos, iCub and Romeo, then scripts/mujoco-stand.py on their URDFs; one line a
# measurement: round, robot, standing steps/s, walking steps/s, fell, walked seconds (gaitlab)
# or round, "mujoco", URDF, standing steps/s. Take the medians.
#
#   python3 -m venv /tmp/mj && /tmp/mj/bin/pip install mujoco==3.14.0 pycollada==0.9.3
#   cargo build --release && MUJOCO_PYTHON=/tmp/mj/bin/python scripts/zoo-speed.sh
set -euo pipefail
cd "$(dirname "$0")/.."
py=${MUJOCO_PYTHON:?set MUJOCO_PYTHON to a python with mujoco 3.14.0 and pycollada}
# The zoo's robots folder, from where the G1's first mesh resolved (fetched on first use).
robots=$(./target/release/gaitlab model --robot g1 --json | python3 -c "import json,sys
print(json.load(sys.stdin)['files'][0][1].split('/g1_description/')[0])")
for r in $(seq 1 "${ROUNDS:-5}"); do
  for robot in g1 talos icub romeo; do
    ./target/release/gaitlab bench --robot $robot --json | python3 -c "import json,sys
d=json.load(sys.stdin); w=d['walk']
print($r, '$robot', round(d['standing_steps_per_second']), round(w['steps_per_second']), w['fell'], w['sim_time_s'])"
  done
  for u in g1_description/urdf/g1_29dof_rev_1_0.urdf talos_data/robots/talos_reduced.urdf icub_description/robots/icub_reduced.urdf \
      romeo_description/urdf/romeo_small.urdf; do
    echo "$r mujoco $(basename $u) $("$py" scripts/mujoco-stand.py "$robots/$u" | python3 -c "import json,sys; print(round(json.load(sys.stdin)['steps_per_second_median']))")"
  done
done
