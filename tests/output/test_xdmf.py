#!/usr/bin/env python3
"""results.xdmf read back (docs/output.md, "ParaView"): every run's folder opens in ParaView's
XDMF readers.

    python3 tests/output/test_xdmf.py BEARINGSIM SCENES_DIR [OUT_DIR]

Runs a short version of every shipped scene (each data/scenes/*.toml and the embedded default
scene: the same keys, only fewer particles, steps and frames) into OUT_DIR (a scratch folder
when not given; tests/output/test_paraview.py then opens every folder there in ParaView) and
parses each results.xdmf as XML (XDMF 3), the way ParaView's Xdmf3 readers resolve it:
- a temporal collection with one spatial collection per frame of results.h5, its Time the
  frame's time in /particles/balls/position/time;
- in every frame the parts balls, cage, shaft, outer_ring and inner_ring (and housing with
  elastic rings), each a Polyvertex point cloud whose NumberOfElements is its point count;
- every HDF5 DataItem names an existing dataset of results.h5 with exactly the declared
  dimensions, or a hyperslab of one in libXdmf3's form `results.h5:/path|start:stride:count:
  dataspace` whose dataspace is the dataset's shape, whose selection lies inside it and
  selects as many values as the item declares; geometry is N×2 (XY), every attribute N values;
- nothing ParaView 5.11's Xdmf3 readers cannot read: no ItemType="HyperSlab" or "Function"
  item and no X_Y geometry (they crash on both: docs/output.md, "ParaView");
- the micro-contacts (effects.micro_contacts) are a part in every frame with contacts, its
  points and normal_force frame k's rows of /observables/micro_contacts;
- what the slabs select is right: the balls' glyph radius is the catalogue's 6.3 mm, the cage
  elements sit on the pitch circle (R_i + R_o)/2 = 30.3 mm, the ball centres within 0.1 mm of
  it (plus a race spall's depth, which a ball drops into), the balls' geometry is frame k of
  /particles/balls/position, the micro-contacts' position is (x, y) of frame k's rows, and the
  elastic stress attribute reads the dataset's frame k.
Prints one line per check and "N passed, M failed"; exit code 0 when all passed.
"""

import json
import shutil
import subprocess
import sys
import tempfile
import time
import tomllib
import xml.etree.ElementTree as ET
from pathlib import Path

import h5py
import numpy as np

def settings(**keys):
    return [a for key, value in keys.items() for a in ("--set", f"{key.replace('__', '.')}={value}")]


# Short versions of the shipped scenes: fewer particles, a shorter run with the ramps inside it,
# a few frames; every other key as shipped. The snapshot lists (past these ends) are emptied and
# the healthy twins of the diagnosis scenes left out (the diagnosis is not what is read here).
SMALL = settings(rings__particles=4000)
RIGID_SHORT = SMALL + settings(time__dt="2e-8", time__duration=0.0004, shaft__ramp_start=0.0001,
                               shaft__ramp=0.0001, output__interval=0.0001)
DIAGNOSED = RIGID_SHORT + settings(diagnosis__baseline='"none"')
ELASTIC_SHORT = settings(rings__particles=1500, rings__threads=1, time__duration=0.00004,
                         time__dt="2e-8", output__interval=0.00002, load__ramp=0.00002)
NO_SNAPSHOTS = settings(output__snapshots="[]")
RUNS = {
    "embedded_default": RIGID_SHORT + NO_SNAPSHOTS,  # the embedded default scene (no file)
    "default": RIGID_SHORT + NO_SNAPSHOTS,
    "6208_rigid_static": SMALL + settings(time__duration=0.0005),
    "6208_rigid_dynamic": RIGID_SHORT + NO_SNAPSHOTS,
    "6208_physical_dynamic": RIGID_SHORT + NO_SNAPSHOTS,
    "6208_lubricated": SMALL + settings(time__duration=0.0005, time__dt="1e-7"),
    "6208_inverter": SMALL + settings(time__duration=0.0005, time__dt="1e-7",
                                      output__interval=0.0001),
    "6208_unbalance": DIAGNOSED,
    "6208_defect_inner": DIAGNOSED + settings(output__inner_ring_frames="true"),
    "6208_defect_outer": DIAGNOSED,
    "6208_defect_ball": DIAGNOSED,
    "6208_elastic_static": ELASTIC_SHORT + settings(effects__stress="true"),
    "6208_elastic_dynamic": ELASTIC_SHORT + NO_SNAPSHOTS + settings(shaft__ramp_start=0.00001,
                                                                    shaft__ramp=0.00002),
}
BALL_RADIUS, PITCH_RADIUS = 0.0063, 0.5 * (0.024 + 0.0366)  # data/bearings/6208.toml

passed, failed = 0, 0


def check(ok, what):
    global passed, failed
    print(("ok   " if ok else "FAIL ") + what)
    if ok:
        passed += 1
    else:
        failed += 1
    return ok


def dims(item):
    return tuple(int(d) for d in item.get("Dimensions").split())


def read_item(item, h5, problems, frame=None):
    """The values a DataItem selects (XML, or HDF: a whole dataset or a hyperslab of it in
    libXdmf3's `file:/path|start:stride:count:dataspace` form), checked against the file; a
    slab of a time series (`.../value`, frame first) must select frame `frame`."""
    kind = item.get("ItemType", "Uniform")
    if kind != "Uniform":
        problems.append(f"a DataItem of ItemType {kind} (ParaView's Xdmf3 readers crash on it)")
        return None
    if item.get("Format") == "XML":
        return np.array(item.text.split(), float).reshape(dims(item))
    if item.get("Format") != "HDF" or item.get("Precision") != "8" or item.get(
            "NumberType") not in ("Float", "Int"):
        problems.append(f"{item.text.strip()}: format {item.attrib}")
        return None
    reference, *selection = item.text.strip().split("|")
    file_name, path = reference.split(":", 1)
    if file_name != "results.h5":
        problems.append(f"{item.text.strip()}: not results.h5")
        return None
    if path not in h5 or not isinstance(h5[path], h5py.Dataset):
        problems.append(f"{path}: no such dataset")
        return None
    dataset = h5[path]
    want_kind = "f" if item.get("NumberType") == "Float" else "i"
    if dataset.dtype.kind != want_kind or dataset.dtype.itemsize != 8:
        problems.append(f"{path}: {dataset.dtype}, declared {item.get('NumberType')}")
        return None
    if not selection:
        if dataset.shape != dims(item):
            problems.append(f"{path}: shape {dataset.shape}, declared {dims(item)}")
            return None
        return dataset[()]
    parts = [np.array(x.split(), int) for x in selection[0].split(":")]
    if len(selection) != 1 or len(parts) != 4 or len({len(x) for x in parts}) != 1:
        problems.append(f"{item.text.strip()}: not start:stride:count:dataspace")
        return None
    start, stride, count, dataspace = parts
    if tuple(dataspace) != dataset.shape:
        problems.append(f"{path}: shape {dataset.shape}, the slab's dataspace {dataspace.tolist()}")
        return None
    if np.any(count < 1) or np.any(start + stride * (count - 1) >= dataspace):
        problems.append(f"{path}: slab {selection[0]} outside {dataset.shape}")
        return None
    if int(np.prod(count)) != int(np.prod(dims(item))):
        problems.append(f"{path}: slab selects {int(np.prod(count))}, declares {dims(item)}")
        return None
    if path.endswith("/value") and frame is not None and (start[0] != frame or count[0] != 1):
        problems.append(f"{path}: slab {selection[0]} is not frame {frame}")
        return None
    slices = tuple(slice(a, a + s * c, s) for a, s, c in zip(start, stride, count))
    return dataset[slices].reshape(dims(item))


def check_run(name, folder):
    summary = json.loads((folder / "summary.json").read_text())
    check(summary["output"].get("xdmf") == "results.xdmf", f"{name}: the summary names results.xdmf")
    root = ET.parse(folder / "results.xdmf").getroot()
    # A ball over a race spall drops into it by up to the spall's depth.
    defects = tomllib.loads((folder / "scene.toml").read_text()).get("defects", [])
    spall_depth = max([d["depth_m"] for d in defects if d["kind"].endswith("race_spall")], default=0)
    check(root.tag == "Xdmf" and root.get("Version") == "3.0", f"{name}: an XDMF 3 document")
    temporal = root.find("Domain/Grid")
    frames = temporal.findall("Grid")
    expected_parts = {"balls", "cage", "shaft", "outer_ring", "inner_ring"}
    if "housing_particles" in summary["elements"]:
        expected_parts.add("housing")
    problems, values_checked, micro_frames = [], 0, 0
    with h5py.File(folder / "results.h5", "r", locking=False) as h5:
        times = h5["/particles/balls/position/time"][()]
        check(temporal.get("CollectionType") == "Temporal" and len(frames) == len(times)
              == summary["output"]["frames"] and len(frames) > 0,
              f"{name}: {len(frames)} frames, as results.h5 holds")
        for k, frame in enumerate(frames):
            t = float(frame.find("Time").get("Value"))
            if t != times[k]:
                problems.append(f"frame {k}: time {t} vs {times[k]}")
            parts = {g.get("Name"): g for g in frame.findall("Grid")}
            contact_rows = None
            if "/observables/micro_contacts/frame_rows" in h5:
                offset, count = h5["/observables/micro_contacts/frame_rows/value"][k]
                contact_rows = slice(int(offset), int(offset + count))
            want = expected_parts | ({"micro_contacts"} if contact_rows and count > 0 else set())
            if set(parts) != want:
                problems.append(f"frame {k}: parts {sorted(parts)}")
            for part_name, grid in parts.items():
                topology = grid.find("Topology")
                n = int(topology.get("NumberOfElements"))
                if topology.get("TopologyType") != "Polyvertex":
                    problems.append(f"{part_name}: topology {topology.get('TopologyType')}")
                connectivity = read_item(topology.find("DataItem"), h5, problems, k)
                if connectivity is not None and not np.array_equal(connectivity, np.arange(n)):
                    problems.append(f"{part_name}: connectivity is not 0..{n - 1}")
                geometry_node = grid.find("Geometry")
                if geometry_node.get("GeometryType") != "XY" or len(geometry_node) != 1:
                    problems.append(f"{part_name}: geometry {geometry_node.get('GeometryType')} "
                                    f"of {len(geometry_node)} items (ParaView reads XY of one)")
                    continue
                geometry = read_item(geometry_node.find("DataItem"), h5, problems, k)
                if geometry is None or geometry.shape != (n, 2):
                    problems.append(f"{part_name}: geometry {None if geometry is None else geometry.shape}")
                    continue
                attributes = {}
                for attribute in grid.findall("Attribute"):
                    a = read_item(attribute.find("DataItem"), h5, problems, k)
                    if a is None or a.size != n:
                        problems.append(f"{part_name}.{attribute.get('Name')}: not {n} values")
                        continue
                    attributes[attribute.get("Name")] = a.reshape(n)
                values_checked += 1
                if part_name == "balls":
                    if not np.allclose(attributes.get("radius", []), BALL_RADIUS, rtol=1e-12):
                        problems.append(f"frame {k}: ball radius {attributes.get('radius')}")
                    r = np.hypot(geometry[:, 0], geometry[:, 1])
                    if np.max(np.abs(r - PITCH_RADIUS)) > 1e-4 + spall_depth:
                        problems.append(f"frame {k}: ball centres at {r.min()}..{r.max()} m")
                    if not np.array_equal(geometry, h5["/particles/balls/position/value"][k]):
                        problems.append(f"frame {k}: ball geometry is not frame {k}'s")
                if part_name == "cage":
                    r = np.hypot(geometry[:, 0], geometry[:, 1])
                    if np.max(np.abs(r - PITCH_RADIUS)) > 1e-12:
                        problems.append(f"frame {k}: cage elements at {r.min()}..{r.max()} m")
                if part_name == "micro_contacts":
                    mc = "/observables/micro_contacts/"
                    xy = np.column_stack([h5[mc + "x"][contact_rows], h5[mc + "y"][contact_rows]])
                    if not np.array_equal(h5[mc + "position"][contact_rows], xy):
                        problems.append(f"frame {k}: micro_contacts/position is not (x, y)")
                    if not (np.array_equal(geometry, xy) and np.array_equal(
                            attributes.get("normal_force"), h5[mc + "normal_force"][contact_rows])):
                        problems.append(f"frame {k}: micro_contacts are not frame {k}'s rows")
                    micro_frames += 1
                if "stress_yy" in attributes:
                    want = h5[f"/particles/{part_name}/stress/value"][k, :, 1]
                    if not np.array_equal(attributes["stress_yy"], want):
                        problems.append(f"frame {k}: {part_name}.stress_yy is not frame {k}'s")
        stress = [p for p in ("outer_ring", "inner_ring", "housing")
                  if f"/particles/{p}/von_mises" in h5]
    check(not problems, f"{name}: every DataItem exists with its dimensions and selects the "
          f"right values ({values_checked} part-frames)" + (f": {problems[:5]}" if problems else ""))
    if "micro_contacts" in summary.get("effects", []):
        check(micro_frames > 0, f"{name}: the micro-contacts are a part ({micro_frames} frames)")
    if summary["elements"].get("housing_particles"):
        attrs = {a.get("Name") for a in frames[0].findall("Grid[@Name='housing']/Attribute")}
        check(stress and {"von_mises", "stress_xx", "stress_yy", "stress_xy"} <= attrs,
              f"{name}: the stress field is in the XDMF ({sorted(attrs)})")


# --- defects and the turning inner ring (docs/output.md, "Defects" and "ParaView") ---------

FLAG_RECESSED, FLAG_PIT_EDGE, FLAG_CRACK_FACE, FLAG_BALL_FLAT = 1, 2, 4, 8
ELASTIC_DEFECTS = """
[[defects]]
kind = "outer_race_spall"
angle_deg = 0.0
width_m = 1.5e-3
depth_m = 5.0e-5

[[defects]]
kind = "crack"
race = "inner"
angle_deg = 30.0
length_m = 1.0e-3
below_surface_m = 1.0e-3
orientation_deg = 90.0
"""


def frame_part(folder, k, part):
    """Part `part` of frame k as the XDMF names it: (geometry, attributes)."""
    root = ET.parse(folder / "results.xdmf").getroot()
    grid = root.find("Domain/Grid").findall("Grid")[k].find(f"Grid[@Name='{part}']")
    problems = []
    with h5py.File(folder / "results.h5", "r", locking=False) as h5:
        geometry = read_item(grid.find("Geometry/DataItem"), h5, problems, k)
        attributes = {a.get("Name"): read_item(a.find("DataItem"), h5, problems, k)
                      for a in grid.findall("Attribute")}
    return geometry, attributes, problems


def touching_pairs(xy, r, max_gap):
    """Pairs (i < j) whose gap is below max_gap (brute force by cells of 2·r_max)."""
    cell = 2 * r.max() + max_gap
    keys = np.floor(xy / cell).astype(int)
    buckets = {}
    for i, key in enumerate(map(tuple, keys)):
        buckets.setdefault(key, []).append(i)
    pairs = []
    for (cx, cy), items in buckets.items():
        near = [j for dx in (-1, 0, 1) for dy in (-1, 0, 1) for j in buckets.get((cx + dx, cy + dy), [])]
        near = np.array(near)
        for i in items:
            js = near[near > i]
            gap = np.hypot(*(xy[js] - xy[i]).T) - r[js] - r[i]
            pairs += [(i, j) for j in js[gap < max_gap]]
    return pairs


def crosses(cut, a, b):
    side = lambda p, q, s: (q[0] - p[0]) * (s[1] - p[1]) - (q[1] - p[1]) * (s[0] - p[0])
    c0, c1 = cut
    return side(c0, c1, a) * side(c0, c1, b) < 0 and side(a, b, c0) * side(a, b, c1) < 0


def check_rigid_defects(cli, scenes, tmp):
    """An inner-race spall with output.inner_ring_frames: the recessed particles are those that
    differ from the healthy twin's packing, by the depth; the turning ring is shaft + R·local."""
    scene = scenes / "6208_defect_inner.toml"
    folder, healthy = tmp / "6208_defect_inner", tmp / "defect_inner_healthy"  # the first: RUNS'
    text = scene.read_text().split("[[defects]]")[0]
    (tmp / "healthy.toml").write_text(text)
    subprocess.run([cli, "run", str(tmp / "healthy.toml"), "--quiet", "--out", str(healthy),
                    *DIAGNOSED], check=True)
    summary = json.loads((folder / "summary.json").read_text())
    with h5py.File(folder / "results.h5", "r") as h5, h5py.File(healthy / "results.h5", "r") as h0:
        local, flags = h5["/particles/inner_ring/position"][()], h5["/particles/inner_ring/defect"][()]
        moved = np.any(local != h0["/particles/inner_ring/position"][()], axis=1)
        shaft_xy = h5["/particles/shaft/position/value"][:, 0, :]
        shaft_angle = h5["/particles/shaft/angle/value"][:, 0]
        outer_flags = h5["/particles/outer_ring/defect"][()]
        check("/particles/inner_ring/defect" not in h0 and "defects" not in json.loads(
            (healthy / "summary.json").read_text()), "defect_inner: a scene without defects writes none")
    depth = tomllib.loads(scene.read_text())["defects"][0]["depth_m"]
    rho = np.hypot(*local.T)
    with h5py.File(healthy / "results.h5", "r") as h0:
        rho0 = np.hypot(*h0["/particles/inner_ring/position"][()].T)
    check(np.array_equal(flags == FLAG_RECESSED, moved) and moved.sum() > 0
          and summary["defects"]["recessed_particles"] == moved.sum() and not outer_flags.any(),
          f"defect_inner: the {moved.sum()} particles flagged recessed are those the spall moved "
          f"(summary {summary['defects']['recessed_particles']})")
    check(np.allclose(rho0[moved] - rho[moved], depth, rtol=0, atol=1e-12),
          "defect_inner: each moved 50 um inwards (the spall's depth)")
    worst, k_last = 0.0, len(shaft_angle) - 1
    for k in range(len(shaft_angle)):
        geometry, attributes, problems = frame_part(folder, k, "inner_ring")
        c, s = np.cos(shaft_angle[k]), np.sin(shaft_angle[k])
        world = shaft_xy[k] + local @ np.array([[c, s], [-s, c]])
        worst = max(worst, np.max(np.abs(geometry - world)))
        if problems or not np.array_equal(attributes["defect"], flags):
            worst = np.inf
    check(worst < 1e-15 and shaft_angle[k_last] > 0.05,
          f"defect_inner: the inner ring of every frame is shaft + R(angle)·local (max error "
          f"{worst:.2g} m; turned {shaft_angle[k_last]:.3g} rad by the last frame), with its defect flags")
    ball = tmp / "6208_defect_ball"  # RUNS' run
    spalled = [d["ball"] for d in tomllib.loads((scenes / "6208_defect_ball.toml").read_text())["defects"]]
    _, attributes, problems = frame_part(ball, 0, "balls")
    want = np.zeros(9, int)
    want[spalled] = FLAG_BALL_FLAT
    check(not problems and np.array_equal(attributes["defect"], want)
          and json.loads((ball / "summary.json").read_text())["defects"]["balls_with_flat"] == spalled,
          f"defect_ball: ball {spalled} flagged with a flat in the XDMF and the summary")


def check_elastic_defects(cli, scenes, tmp):
    """An elastic outer-race spall and an inner-ring crack: the pit's edge is what touched the
    particles the healthy packing has and this one lacks; the crack's faces are the ends of the
    touching pairs its segment crosses (docs/model.md §10.3), counted as the summary's cut_bonds."""
    base = (scenes / "6208_elastic_static.toml").read_text()
    (tmp / "elastic_defects.toml").write_text(base + ELASTIC_DEFECTS)
    settings = ELASTIC_SHORT  # without the stress field
    folder, healthy = tmp / "elastic_defects", tmp / "elastic_healthy"
    subprocess.run([cli, "run", str(tmp / "elastic_defects.toml"), "--quiet", "--out", str(folder),
                    *settings], check=True)
    subprocess.run([cli, "run", str(scenes / "6208_elastic_static.toml"), "--quiet", "--out",
                    str(healthy), *settings], check=True)
    d = json.loads((folder / "summary.json").read_text())["defects"]
    parts = ("outer_ring", "housing", "inner_ring")
    with h5py.File(folder / "results.h5", "r") as h5, h5py.File(healthy / "results.h5", "r") as h0:
        xy = {p: h5[f"/particles/{p}/position"][()] for p in parts}
        r = {p: h5[f"/particles/{p}/radius"][()] for p in parts}
        flags = {p: h5[f"/particles/{p}/defect"][()] for p in parts}
        outer0, r0 = h0["/particles/outer_ring/position"][()], h0["/particles/outer_ring/radius"][()]
    mean_radius = np.concatenate(list(r.values())).mean()
    kept = {tuple(p) for p in xy["outer_ring"]}
    gone = np.array([p not in kept for p in map(tuple, outer0)])
    gap = (np.hypot(*(xy["outer_ring"][:, None, :] - outer0[gone][None, :, :]).transpose(2, 0, 1))
           - r["outer_ring"][:, None] - r0[gone][None, :])
    edge = np.any(gap < 1e-2 * mean_radius, axis=1)
    check(gone.sum() == d["removed_particles"] > 0
          and np.array_equal((flags["outer_ring"] & FLAG_PIT_EDGE) > 0, edge)
          and d["pit_edge_particles"] == edge.sum(),
          f"elastic: {gone.sum()} particles removed by the spall, the {edge.sum()} that touched them "
          f"flagged as the pit's edge")
    # The crack: inner race R_i = 24 mm, psi = 30 deg from the load direction (-y), 1 mm below
    # the race, radial (90 deg from the tangent), 1 mm long.
    psi = -0.5 * np.pi + np.radians(30.0)
    centre = (0.024 - 1e-3) * np.array([np.cos(psi), np.sin(psi)])
    along = psi + 0.5 * np.pi + np.radians(90.0)
    half = 0.5e-3 * np.array([np.cos(along), np.sin(along)])
    cut = (centre - half, centre + half)
    ring = xy["inner_ring"]
    pairs = [(i, j) for i, j in touching_pairs(ring, r["inner_ring"], 1e-2 * mean_radius)
             if crosses(cut, ring[i], ring[j])]
    faces = np.zeros(len(ring), bool)
    for i, j in pairs:
        faces[i] = faces[j] = True
    check(len(pairs) == d["cut_bonds"] > 0
          and np.array_equal((flags["inner_ring"] & FLAG_CRACK_FACE) > 0, faces)
          and not (flags["outer_ring"] & FLAG_CRACK_FACE).any(),
          f"elastic: the crack cut {len(pairs)} bonds (summary {d['cut_bonds']}); their "
          f"{faces.sum()} ends flagged as its faces")
    _, attributes, problems = frame_part(folder, 0, "outer_ring")
    check(not problems and np.array_equal(attributes.get("defect"), flags["outer_ring"]),
          "elastic: results.xdmf carries the outer ring's defect flags")


def main():
    cli, scenes = sys.argv[1], Path(sys.argv[2])
    shipped = {p.stem for p in scenes.glob("*.toml")}
    check(shipped | {"embedded_default"} == set(RUNS), f"every shipped scene is read back: "
          f"{len(RUNS)} runs, the embedded default scene and data/scenes' {sorted(shipped)}")
    with tempfile.TemporaryDirectory() as scratch:
        tmp = Path(sys.argv[3]) if len(sys.argv) > 3 else Path(scratch)
        shutil.rmtree(tmp, ignore_errors=True)
        tmp.mkdir(parents=True)
        for name, keys in RUNS.items():
            out = tmp / name
            # The embedded scene is run as the README's first command runs it: no scene file.
            scene = [] if name == "embedded_default" else [str(scenes / f"{name}.toml")]
            started = time.monotonic()
            subprocess.run([cli, "run", *scene, "--quiet", "--out", str(out), *keys], check=True)
            print(f"     {name}: {time.monotonic() - started:.1f} s")
            check_run(name, out)
        check_rigid_defects(cli, scenes, tmp)
        check_elastic_defects(cli, scenes, tmp)
    print(f"{passed} passed, {failed} failed")
    return 0 if failed == 0 and passed > 0 else 1


if __name__ == "__main__":
    sys.exit(main())
