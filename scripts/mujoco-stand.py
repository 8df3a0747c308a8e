#!/usr/bin/env python3
"""MuJoCo's standing rate on a URDF, for the speed comparison of `gaitlab bench --urdf X`.

What MuJoCo is asked to do is what `gaitlab simulate --urdf X --controller hold` does: the
robot on a flat floor with a free base, every joint held at its zero pose by a position servo
(kp = effort / 0.1 rad, critically damped), 1 ms steps, the collision geometry of the URDF
(meshes as MuJoCo's convex hulls), visuals discarded, every link colliding with the floor and
none with each other (gaitlab's contact set). MuJoCo's defaults otherwise (implicitfast
integrator, Newton solver, pyramidal friction cones). The rate is simulation steps per second
of `mj_step` on one thread, the median of five runs.

    python -m venv /tmp/mj && /tmp/mj/bin/pip install mujoco==3.14.0
    /tmp/mj/bin/python scripts/mujoco-stand.py assets/biped.urdf
    /tmp/mj/bin/python scripts/mujoco-stand.py ~/.cache/gaitlab/example-robot-data-6.0.0/cmeel.prefix/share/example-robot-data/robots/g1_description/urdf/g1_29dof_rev_1_0.urdf

`package://NAME/...` is resolved as gaitlab does it without --package-dir: the first folder
NAME above the URDF. MuJoCo's importer reads STL and OBJ meshes but not Collada, so a .dae
collision mesh (iCub's) is written out as a binary STL first, as gaitlab reads it: the scene's
node transforms and `<unit meter>` applied (pycollada), then `<up_axis>` turned into z-up
(Y_UP: (x, y, z) → (x, −z, y)); this needs `pip install pycollada==0.9.3` beside mujoco.
MuJoCo refuses a singular inertia (iCub's ankle links are point masses, eigenvalues < 1e-10, which gaitlab and
Pinocchio take): such a link gets the inertia of a 1 cm ball of its mass instead.
"""

import argparse
import hashlib
import json
import os
import re
import statistics
import sys
import time
import xml.etree.ElementTree as ET

import mujoco
import numpy as np


def resolve(urdf_path: str, filename: str) -> str:
    """An absolute mesh path for a URDF `filename`."""
    base = os.path.dirname(os.path.abspath(urdf_path))
    m = re.match(r"package://([^/]+)/(.*)", filename)
    if m:
        pkg, rest = m.groups()
        d = base
        while d != os.path.dirname(d):
            if os.path.basename(d) == pkg:
                return os.path.join(d, rest)
            if os.path.isdir(os.path.join(d, pkg)):
                return os.path.join(d, pkg, rest)
            d = os.path.dirname(d)
        sys.exit(f"package `{pkg}` of `{filename}` not found above {base}")
    if filename.startswith("file://"):
        return filename[len("file://"):]
    return filename if os.path.isabs(filename) else os.path.join(base, filename)


def collada_to_stl(path: str) -> str:
    """A binary STL of the Collada file `path` in gaitlab's frame (see the module docs)."""
    import collada  # only URDFs with Collada meshes need it

    dae = collada.Collada(path, ignore=[collada.common.DaeUnsupportedError, collada.common.DaeBrokenRefError])
    tris = []
    for geom in dae.scene.objects("geometry"):
        for prim in geom.primitives():
            if not isinstance(prim, collada.triangleset.BoundTriangleSet):
                prim = prim.triangleset()
            if len(prim.vertex_index):
                tris.append(prim.vertex[prim.vertex_index])
    if not tris:
        raise ValueError(f"Collada mesh `{path}` has no triangles")
    v = np.concatenate(tris).astype(np.float64) * float(dae.assetInfo.unitmeter or 1.0)
    up = dae.assetInfo.upaxis
    if up == "Y_UP":
        v = np.stack([v[..., 0], -v[..., 2], v[..., 1]], axis=-1)
    elif up == "X_UP":
        v = np.stack([-v[..., 1], -v[..., 2], v[..., 0]], axis=-1)
    out = os.path.join("/tmp/gaitlab-mujoco-meshes", hashlib.sha256(path.encode()).hexdigest()[:16] + ".stl")
    os.makedirs(os.path.dirname(out), exist_ok=True)
    record = np.zeros(len(v), dtype=[("n", "<f4", 3), ("v", "<f4", (3, 3)), ("attr", "<u2")])
    record["v"] = v
    with open(out, "wb") as f:
        f.write(b"gaitlab: " + os.path.basename(path).encode()[:70].ljust(71))
        f.write(np.uint32(len(v)).tobytes())
        f.write(record.tobytes())
    return out


def mjcf_of(urdf_path: str) -> tuple[str, dict]:
    """The URDF converted to MJCF with a free base, a floor and position servos."""
    tree = ET.parse(urdf_path)
    robot = tree.getroot()
    efforts = {}
    for j in robot.iter("joint"):
        if j.get("type") in ("revolute", "continuous"):
            lim = j.find("limit")
            efforts[j.get("name")] = float(lim.get("effort")) if lim is not None and lim.get("effort") else 1.0
    for link in robot.iter("link"):
        for vis in link.findall("visual"):
            link.remove(vis)
        inertial = link.find("inertial")
        inertia = inertial.find("inertia") if inertial is not None else None
        if inertia is not None:
            keys = ("ixx", "ixy", "ixz", "iyy", "iyz", "izz")
            xx, xy, xz, yy, yz, zz = (float(inertia.get(k, "0")) for k in keys)
            if np.linalg.eigvalsh(np.array([[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]])).min() < 1e-10:
                ball = 0.4 * float(inertial.find("mass").get("value")) * 0.01**2
                for k in keys:
                    inertia.set(k, f"{ball if k in ('ixx', 'iyy', 'izz') else 0.0}")
    for mesh in robot.iter("mesh"):
        path = resolve(urdf_path, mesh.get("filename"))
        if path.lower().endswith(".dae"):
            path = collada_to_stl(path)
        mesh.set("filename", path)
    # A massless world link (as G1's URDFs have none, Talos's none) would fix the base: drop it.
    for j in list(robot.findall("joint")):
        parent = j.find("parent").get("link")
        if parent == "world":
            robot.remove(j)
    for link in list(robot.findall("link")):
        if link.get("name") == "world":
            robot.remove(link)
    # A free base: MuJoCo's importer welds the root link to the world (and drops its inertia),
    # but maps a `floating` joint to a free joint.
    children = {j.find("child").get("link") for j in robot.findall("joint")}
    root_link = next(l.get("name") for l in robot.findall("link") if l.get("name") not in children)
    ET.SubElement(robot, "link", {"name": "mujoco_world"})
    free = ET.SubElement(robot, "joint", {"name": "base", "type": "floating"})
    ET.SubElement(free, "parent", {"link": "mujoco_world"})
    ET.SubElement(free, "child", {"link": root_link})
    ext = ET.SubElement(robot, "mujoco")
    ET.SubElement(ext, "compiler", {"discardvisual": "true", "strippath": "false", "fusestatic": "true",
                                    "balanceinertia": "true"})
    xml = ET.tostring(robot, encoding="unicode")
    model = mujoco.MjModel.from_xml_string(xml)
    tmp = "/tmp/gaitlab-mujoco-stand.xml"
    mujoco.mj_saveLastXML(tmp, model)
    mj = ET.parse(tmp).getroot()
    world = mj.find("worldbody")
    # The contacts gaitlab computes: every link against the ground, no self-collision (a robot
    # geom's contype 1 meets only the floor's conaffinity 1).
    for geom in world.iter("geom"):
        geom.set("contype", "1")
        geom.set("conaffinity", "0")
    world.insert(0, ET.Element("geom", {"name": "floor", "type": "plane", "size": "0 0 1", "contype": "0",
                                        "conaffinity": "1"}))
    opt = mj.find("option")
    if opt is None:
        opt = ET.SubElement(mj, "option")
    opt.set("timestep", "0.001")
    opt.set("integrator", "implicitfast")
    act = ET.SubElement(mj, "actuator")
    for name, effort in efforts.items():
        kp = effort / 0.1
        ET.SubElement(act, "position", {"joint": name, "kp": f"{kp}", "dampratio": "1",
                                        "forcerange": f"{-effort} {effort}", "forcelimited": "true"})
    return ET.tostring(mj, encoding="unicode"), efforts


def lowest_point(m, d) -> float:
    """The lowest corner of every geom's bounding box (the floor excluded), world z."""
    low = np.inf
    for g in range(m.ngeom):
        if m.geom_type[g] == mujoco.mjtGeom.mjGEOM_PLANE:
            continue
        c, h = m.geom_aabb[g][:3], m.geom_aabb[g][3:]
        r = d.geom_xmat[g].reshape(3, 3)
        for sx in (-1, 1):
            for sy in (-1, 1):
                for sz in (-1, 1):
                    p = d.geom_xpos[g] + r @ (c + h * np.array([sx, sy, sz]))
                    low = min(low, p[2])
    return low


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("urdf")
    ap.add_argument("--seconds", type=float, default=1.0, help="simulated seconds a run (default 1)")
    ap.add_argument("--runs", type=int, default=5)
    a = ap.parse_args()
    try:
        xml, efforts = mjcf_of(a.urdf)
    except ValueError as e:
        print(json.dumps({"urdf": a.urdf, "measured": False, "why": str(e)}))
        return
    m = mujoco.MjModel.from_xml_string(xml)
    d = mujoco.MjData(m)
    mujoco.mj_forward(m, d)
    z0 = -lowest_point(m, d)
    steps = int(round(a.seconds / m.opt.timestep))
    rates, heights = [], []
    for _ in range(a.runs):
        mujoco.mj_resetData(m, d)
        d.qpos[2] = z0
        mujoco.mj_forward(m, d)
        t0 = time.perf_counter()
        for _ in range(steps):
            mujoco.mj_step(m, d)
        rates.append(steps / (time.perf_counter() - t0))
        heights.append(float(d.qpos[2]))
    print(json.dumps({
        "urdf": a.urdf,
        "measured": True,
        "mujoco": mujoco.__version__,
        "joints_servoed": len(efforts),
        "nv": int(m.nv),
        "steps_per_run": steps,
        "steps_per_second_median": statistics.median(rates),
        "steps_per_second_runs": rates,
        "base_height_start_m": z0,
        "base_height_end_m": heights[-1],
    }))


if __name__ == "__main__":
    main()
