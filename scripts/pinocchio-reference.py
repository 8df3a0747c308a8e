#!/usr/bin/env python3
"""Pinocchio reference numbers for the example-robot-data humanoid zoo.

gaitlab's Rust tests load five real URDFs from the PyPI wheel
``example-robot-data`` 6.0.0 and compare the resulting model against the
numbers this script writes: total mass, centre of mass and foot-frame poses at
the neutral configuration, the actuated joints with their axes and limits, and
whether every mesh referenced by the URDF resolves.

Usage::

    python3 scripts/pinocchio-reference.py ROBOTS_DIR > tests/data/pinocchio-zoo.json

``python3`` must be an interpreter with Pinocchio installed (pin==4.1.0 from
PyPI, e.g. a venv made with ``python3 -m venv /work/venvs/pin &&
/work/venvs/pin/bin/pip install pin==4.1.0``). ROBOTS_DIR is the ``robots``
folder of the unpacked wheel, e.g.::

    ~/.cache/gaitlab/example-robot-data-6.0.0/cmeel.prefix/share/example-robot-data/robots

(fetch it with ``pip download --no-deps example-robot-data==6.0.0`` and
``python3 -m zipfile -e WHEEL ~/.cache/gaitlab/example-robot-data-6.0.0/``).

Conventions of the output (see also the ``conventions`` key it contains):

* every model is built with ``pin.buildModelFromUrdf(path,
  pin.JointModelFreeFlyer())`` (mimic tags ignored, Pinocchio's default);
* "neutral" is ``pin.neutral(model)``: free-flyer at the world origin with
  identity orientation, every revolute joint at 0 (even where 0 lies outside
  the URDF limits);
* positions are in metres in the world frame, rotations are 3x3 row-major
  matrices mapping frame coordinates to world coordinates;
* floats are written with Python's ``repr`` (shortest round-trip form);
  non-finite values are written as ``null``.

Load timings (not deterministic, hence not in the JSON) go to stderr.
"""

import argparse
import hashlib
import json
import math
import os
import re
import sys
import time
import xml.etree.ElementTree as ET

try:
    import numpy as np
    import pinocchio as pin
except ImportError as err:  # pragma: no cover - environment problem
    sys.exit(
        f"error: {err}; run this with a Python that has pin==4.1.0 installed "
        "(e.g. /work/venvs/pin/bin/python)"
    )

EXAMPLE_ROBOT_DATA_VERSION = "6.0.0"

# Per robot: URDF path relative to ROBOTS_DIR, then for each side the frames
# of interest. ``last_leg_link`` is the child link of the last non-fixed joint
# of the leg chain; ``foot_link`` a link rigidly attached to it that carries
# the foot geometry (when it differs); ``sole`` a massless/contact frame under
# the foot, when the URDF has one.
ROBOTS = {
    "g1": {
        "urdf": "g1_description/urdf/g1_29dof_rev_1_0.urdf",
        "left": {"last_leg_link": "left_ankle_roll_link"},
        "right": {"last_leg_link": "right_ankle_roll_link"},
    },
    "talos": {
        "urdf": "talos_data/robots/talos_reduced.urdf",
        "left": {"last_leg_link": "leg_left_6_link", "sole": "left_sole_link"},
        "right": {"last_leg_link": "leg_right_6_link", "sole": "right_sole_link"},
    },
    "icub": {
        "urdf": "icub_description/robots/icub_reduced.urdf",
        "left": {"last_leg_link": "l_ankle_2", "foot_link": "l_foot", "sole": "l_sole"},
        "right": {"last_leg_link": "r_ankle_2", "foot_link": "r_foot", "sole": "r_sole"},
    },
    "romeo": {
        "urdf": "romeo_description/urdf/romeo_small.urdf",
        "left": {"last_leg_link": "l_ankle", "sole": "l_sole"},
        "right": {"last_leg_link": "r_ankle", "sole": "r_sole"},
    },
    "bolt": {
        "urdf": "bolt_description/robots/bolt.urdf",
        "left": {"last_leg_link": "FL_LOWER_LEG", "foot_link": "FL_FOOT"},
        "right": {"last_leg_link": "FR_LOWER_LEG", "foot_link": "FR_FOOT"},
    },
}

CONVENTIONS = (
    "Model: pin.buildModelFromUrdf(urdf, pin.JointModelFreeFlyer()), mimic ignored. "
    "Neutral pose: pin.neutral(model) (free-flyer at origin, identity orientation, "
    "all revolute joints at 0). Positions in metres, world frame; rotations are 3x3 "
    "row-major world-from-frame matrices. joints: actuated 1-DOF joints in Pinocchio "
    "order; axis_urdf as written in the URDF, axis_local is the unit rotation axis "
    "Pinocchio uses in the joint frame, axis_world/position_world at neutral; "
    "lower/upper/effort/velocity from the Pinocchio model. frames[*].collision: "
    "collision geometry attached to that frame, aabb_world is the world-frame "
    "axis-aligned box at neutral (exact for mesh/box/sphere). mesh paths are "
    "relative to ROBOTS_DIR. For COLLADA meshes Pinocchio/coal ignore <up_axis>; "
    "aabb_world_y_up_to_z_up is the same box with the Y_UP->Z_UP rotation "
    "(x, y, z) -> (x, -z, y) applied to the vertices first (not Pinocchio's)."
)


# ----------------------------------------------------------------------------
# helpers


def num(x):
    """A JSON-safe float (None for inf/nan)."""
    x = float(x)
    return x if math.isfinite(x) else None


def vec(v):
    return [num(x) for x in np.asarray(v).reshape(-1)]


def mat(m):
    return [vec(row) for row in np.asarray(m)]


def parse_floats(text):
    return [float(t) for t in text.split()]


def package_dir_for(robots_dir):
    """The folder that makes ``package://example-robot-data/robots/...`` resolve."""
    share = os.path.dirname(os.path.abspath(robots_dir))
    if os.path.basename(share) != "example-robot-data":
        print(
            f"warning: {robots_dir} is not .../example-robot-data/robots; "
            "package:// URIs may not resolve",
            file=sys.stderr,
        )
    return os.path.dirname(share)


def resolve_mesh(uri, urdf_path, package_dirs):
    """Resolve a URDF mesh filename the way ROS does; None when not found."""
    if uri.startswith("package://"):
        rest = uri[len("package://"):]
        if rest.startswith("/"):  # package:///abs/path
            return rest if os.path.isfile(rest) else None
        for d in package_dirs:
            p = os.path.join(d, rest)
            if os.path.isfile(p):
                return p
        return None
    if uri.startswith("file://"):
        p = uri[len("file://"):]
    elif os.path.isabs(uri):
        p = uri
    else:
        p = os.path.join(os.path.dirname(urdf_path), uri)
    return p if os.path.isfile(p) else None


def urdf_facts(urdf_path, package_dirs):
    """What the URDF itself says: root link, mimic tags, mesh references."""
    root = ET.parse(urdf_path).getroot()  # comments are dropped by the parser
    links = [l.get("name") for l in root.findall("link")]
    joints = root.findall("joint")
    children = {j.find("child").get("link") for j in joints}
    roots = [l for l in links if l not in children]

    mimic = []
    for j in joints:
        m = j.find("mimic")
        if m is not None:
            mimic.append(
                {
                    "joint": j.get("name"),
                    "type": j.get("type"),
                    "mimicked_joint": m.get("joint"),
                    "multiplier": float(m.get("multiplier", "1")),
                    "offset": float(m.get("offset", "0")),
                }
            )

    axes = {}
    for j in joints:
        a = j.find("axis")
        axes[j.get("name")] = parse_floats(a.get("xyz")) if a is not None else [1.0, 0.0, 0.0]

    meshes = {"visual": [], "collision": []}
    elements = {"visual": 0, "collision": 0}
    for link in root.findall("link"):
        for kind in ("visual", "collision"):
            for el in link.findall(kind):
                elements[kind] += 1
                mesh = el.find("geometry/mesh")
                if mesh is not None:
                    meshes[kind].append(mesh.get("filename"))

    geometry = {}
    for kind in ("visual", "collision"):
        unresolved = sorted(
            {u for u in meshes[kind] if resolve_mesh(u, urdf_path, package_dirs) is None}
        )
        geometry[kind] = {
            "urdf_elements": elements[kind],
            "mesh_elements": len(meshes[kind]),
            "unique_meshes": len(set(meshes[kind])),
            "unresolved_meshes": unresolved,
        }

    return {
        "robot_name": root.get("name"),
        "root_link": roots[0] if len(roots) == 1 else roots,
        "fixed_world_link": "world" in links,
        "mimic": mimic,
        "axes": axes,
        "geometry": geometry,
    }


def shape_description(obj, robots_dir):
    """Kind and parameters of one coal collision shape."""
    g = obj.geometry
    cls = type(g).__name__
    if cls == "Sphere":
        return {"type": "sphere", "radius": num(g.radius)}
    if cls == "Box":
        return {"type": "box", "size": vec(2.0 * np.asarray(g.halfSide))}
    if cls == "Cylinder":
        return {"type": "cylinder", "radius": num(g.radius), "length": num(2.0 * g.halfLength)}
    if cls.startswith("BVHModel") or cls.startswith("Convex"):
        path = os.path.relpath(obj.meshPath, os.path.abspath(robots_dir))
        return {"type": "mesh", "mesh": path, "scale": vec(obj.meshScale),
                "vertices": int(g.num_vertices)}
    return {"type": cls}


def dae_asset(path):
    """``up_axis`` and ``unit`` (metres per unit) declared by a COLLADA file."""
    with open(path, encoding="utf-8", errors="replace") as f:
        head = f.read(20000)
    up = re.search(r"<up_axis>\s*([XYZ]_UP)\s*</up_axis>", head)
    unit = re.search(r"<unit\b[^>]*\bmeter=\"([^\"]+)\"", head)
    return (up.group(1) if up else None), (float(unit.group(1)) if unit else None)


# COLLADA Y_UP -> the URDF's Z-up: file +y becomes +z, file +z becomes -y.
Y_UP_TO_Z_UP = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, 1.0, 0.0]])


def world_aabb(obj, oMi, pre=None):
    """World-frame AABB of a geometry object placed under joint pose oMi.

    ``pre`` optionally rotates mesh vertices in the mesh's own frame first.
    """
    M = oMi * obj.placement
    R, p = M.rotation, M.translation
    g = obj.geometry
    cls = type(g).__name__
    if cls == "Sphere":
        r = float(g.radius)
        return p - r, p + r, True
    if cls.startswith("BVHModel"):
        pts = np.asarray(g.vertices()).reshape(-1, 3)
        if pre is not None:
            pts = pts @ pre.T
        exact = True
    else:
        if cls == "Box":
            h = np.asarray(g.halfSide)
            lo, hi = -h, h
            exact = True
        else:
            g.computeLocalAABB()
            lo, hi = np.asarray(g.aabb_local.min_), np.asarray(g.aabb_local.max_)
            exact = False
        pts = np.array([[x, y, z] for x in (lo[0], hi[0]) for y in (lo[1], hi[1])
                        for z in (lo[2], hi[2])])
    w = pts @ R.T + p
    return w.min(axis=0), w.max(axis=0), exact


# ----------------------------------------------------------------------------
# per robot


def load(urdf_path, package_dirs):
    """Build model + collision + visual geometry, timing each step."""
    t0 = time.perf_counter()
    model = pin.buildModelFromUrdf(urdf_path, pin.JointModelFreeFlyer())
    t1 = time.perf_counter()
    collision = pin.buildGeomFromUrdf(model, urdf_path, pin.COLLISION, package_dirs=package_dirs)
    t2 = time.perf_counter()
    visual = pin.buildGeomFromUrdf(model, urdf_path, pin.VISUAL, package_dirs=package_dirs)
    t3 = time.perf_counter()
    return model, collision, visual, (t1 - t0, t2 - t1, t3 - t2)


def describe(key, spec, robots_dir, repeat):
    urdf_path = os.path.join(robots_dir, spec["urdf"])
    package_dirs = [package_dir_for(robots_dir)]
    facts = urdf_facts(urdf_path, package_dirs)

    timings = []
    for _ in range(max(1, repeat)):
        model, collision, visual, t = load(urdf_path, package_dirs)
        timings.append(t)
    best = [min(t[i] for t in timings) for i in range(3)]
    print(
        f"{key:6s} load model {best[0] * 1e3:8.1f} ms  collision {best[1] * 1e3:8.1f} ms  "
        f"visual {best[2] * 1e3:8.1f} ms  (best of {len(timings)})",
        file=sys.stderr,
    )

    data = model.createData()
    q0 = pin.neutral(model)
    pin.forwardKinematics(model, data, q0)
    pin.updateFramePlacements(model, data)
    pin.computeJointJacobians(model, data, q0)
    com = pin.centerOfMass(model, data, q0)

    joints = []
    for jid in range(1, model.njoints):
        jm = model.joints[jid]
        name = model.names[jid]
        if jm.nq != 1 or jm.nv != 1:
            continue  # the free-flyer
        iq, iv = jm.idx_q, jm.idx_v
        J = pin.getJointJacobian(model, data, jid, pin.LOCAL)
        axis_local = J[3:6, iv]
        joints.append(
            {
                "name": name,
                "type": jm.shortname(),
                "parent": model.names[model.parents[jid]],
                "idx_q": iq,
                "idx_v": iv,
                "axis_urdf": facts["axes"].get(name),
                "axis_local": vec(axis_local),
                "axis_world": vec(data.oMi[jid].rotation @ axis_local),
                "position_world": vec(data.oMi[jid].translation),
                "lower": num(model.lowerPositionLimit[iq]),
                "upper": num(model.upperPositionLimit[iq]),
                "effort": num(model.effortLimit[iv]),
                "velocity": num(model.velocityLimit[iv]),
            }
        )

    def frame_entry(fname, role, side):
        if not model.existFrame(fname):
            raise SystemExit(f"error: {key}: frame {fname!r} not in the model")
        fid = model.getFrameId(fname)
        f = model.frames[fid]
        oMf = data.oMf[fid]
        coll = []
        for obj in collision.geometryObjects:
            if obj.parentFrame != fid:
                continue
            d = shape_description(obj, robots_dir)
            lo, hi, exact = world_aabb(obj, data.oMi[obj.parentJoint])
            d["aabb_world"] = {"min": vec(lo), "max": vec(hi), "exact": exact}
            if d["type"] == "mesh" and obj.meshPath.lower().endswith(".dae"):
                up, unit = dae_asset(obj.meshPath)
                d["dae_up_axis"], d["dae_unit_meter"] = up, unit
                if up == "Y_UP":
                    # Pinocchio/coal use the raw vertices (up_axis ignored);
                    # also give the box with the Y_UP -> Z_UP turn applied.
                    lo, hi, _ = world_aabb(obj, data.oMi[obj.parentJoint], Y_UP_TO_Z_UP)
                    d["aabb_world_y_up_to_z_up"] = {"min": vec(lo), "max": vec(hi)}
            coll.append(d)
        return {
            "role": role,
            "side": side,
            "parent_joint": model.names[f.parentJoint],
            "position": vec(oMf.translation),
            "rotation": mat(oMf.rotation),
            "collision": coll,
        }

    root_link = facts["root_link"]
    frames = {root_link: frame_entry(root_link, "root", None)}
    feet = {}
    for side in ("left", "right"):
        feet[side] = dict(spec[side])
        for role, fname in spec[side].items():
            frames[fname] = frame_entry(fname, role, side)

    geometry = facts["geometry"]
    geometry["collision"]["pinocchio_objects"] = len(collision.geometryObjects)
    geometry["visual"]["pinocchio_objects"] = len(visual.geometryObjects)

    return {
        "urdf": spec["urdf"],
        "urdf_sha256": hashlib.sha256(open(urdf_path, "rb").read()).hexdigest(),
        "robot_name": facts["robot_name"],
        "root_link": root_link,
        "fixed_world_link": facts["fixed_world_link"],
        "nq": model.nq,
        "nv": model.nv,
        "njoints": model.njoints,
        "total_mass": num(pin.computeTotalMass(model)),
        "com_zero": vec(com),
        "joints": joints,
        "mimic": facts["mimic"],
        "feet": feet,
        "frames": frames,
        "geometry": geometry,
    }


# ----------------------------------------------------------------------------
# output


def dumps(obj, indent=0):
    """JSON with short lists of numbers (vectors, matrix rows) on one line."""
    pad, inner = "  " * indent, "  " * (indent + 1)
    if isinstance(obj, dict):
        if not obj:
            return "{}"
        items = [f"{inner}{json.dumps(k)}: {dumps(v, indent + 1)}" for k, v in obj.items()]
        return "{\n" + ",\n".join(items) + "\n" + pad + "}"
    if isinstance(obj, list):
        if not obj:
            return "[]"
        if all(x is None or isinstance(x, (int, float, str, bool)) for x in obj):
            return "[" + ", ".join(json.dumps(x) for x in obj) + "]"
        if all(isinstance(x, list) for x in obj) and len(obj) <= 4:
            return "[" + ", ".join(dumps(x, indent + 1) for x in obj) + "]"
        return "[\n" + ",\n".join(inner + dumps(x, indent + 1) for x in obj) + "\n" + pad + "]"
    return json.dumps(obj)  # floats: repr, i.e. shortest round-trip


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("robots_dir", metavar="ROBOTS_DIR",
                    help=".../share/example-robot-data/robots of example-robot-data 6.0.0")
    ap.add_argument("--repeat", type=int, default=1,
                    help="load each robot N times and report the best time on stderr")
    ap.add_argument("--only", action="append", choices=sorted(ROBOTS),
                    help="restrict to these robots (repeatable)")
    args = ap.parse_args()

    robots_dir = os.path.abspath(os.path.expanduser(args.robots_dir))
    if not os.path.isdir(robots_dir):
        sys.exit(f"error: {robots_dir} is not a directory")

    out = {
        "generator": {
            "script": "scripts/pinocchio-reference.py",
            "pinocchio": pin.__version__,
            "numpy": np.__version__,
            "example_robot_data": EXAMPLE_ROBOT_DATA_VERSION,
        },
        "conventions": CONVENTIONS,
        "robots": {},
    }
    for key, spec in ROBOTS.items():
        if args.only and key not in args.only:
            continue
        out["robots"][key] = describe(key, spec, robots_dir, args.repeat)
        for kind, g in out["robots"][key]["geometry"].items():
            if g["unresolved_meshes"]:
                print(f"warning: {key}: unresolved {kind} meshes: {g['unresolved_meshes']}",
                      file=sys.stderr)
    sys.stdout.write(dumps(out) + "\n")


if __name__ == "__main__":
    main()
