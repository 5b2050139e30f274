#!/usr/bin/env python3
"""results.xdmf read back (docs/output.md, "ParaView"): every run's folder opens in ParaView's
XDMF readers.

    python3 tests/output/test_xdmf.py BEARINGSIM SCENES_DIR

Runs short versions of shipped scenes (rigid static, rigid dynamic, lubricated, elastic rings
with the stress field) and parses each results.xdmf as XML (XDMF 3):
- a temporal collection with one spatial collection per frame of results.h5, its Time the
  frame's time in /particles/balls/position/time;
- in every frame the parts balls, cage, shaft, outer_ring and inner_ring (and housing with
  elastic rings), each a Polyvertex point cloud whose NumberOfElements is its point count;
- every HDF5 DataItem names an existing dataset of results.h5 with exactly the declared
  dimensions; every HyperSlab's start/stride/count lies inside it and selects as many values
  as the slab declares; geometry is N×2, every attribute N values;
- the micro-contacts (effects.micro_contacts) are a part in every frame with contacts, its
  points and normal_force frame k's rows of /observables/micro_contacts;
- what the slabs select is right: the balls' glyph radius is the catalogue's 6.3 mm, the cage
  elements sit on the pitch circle (R_i + R_o)/2 = 30.3 mm, the ball centres within a
  micrometre-scale deflection of it, and the elastic stress attribute reads the dataset's
  frame k.
Prints one line per check and "N passed, M failed"; exit code 0 when all passed.
"""

import json
import subprocess
import sys
import tempfile
import xml.etree.ElementTree as ET
from pathlib import Path

import h5py
import numpy as np

SMALL = ["--set", "rings.particles=4000"]
RUNS = {
    "6208_rigid_static": SMALL + ["--set", "time.duration=0.0005"],
    "6208_rigid_dynamic": SMALL + ["--set", "time.dt=2e-8", "--set", "time.duration=0.0003",
                                   "--set", "shaft.ramp_start=0.0001", "--set", "shaft.ramp=0.0001"],
    "6208_lubricated": SMALL + ["--set", "time.duration=0.0005", "--set", "time.dt=1e-7"],
    "6208_elastic_static": ["--set", "rings.particles=1500", "--set", "rings.threads=1", "--set",
                            "time.duration=0.00004", "--set", "time.dt=2e-8", "--set",
                            "output.interval=0.00002", "--set", "load.ramp=0.00002", "--set",
                            "effects.stress=true"],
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


def read_item(item, h5, problems):
    """The values a DataItem selects (HDF, XML or HyperSlab), checking it against the file."""
    kind = item.get("ItemType", "Uniform")
    if kind == "HyperSlab":
        selection, source = list(item)
        sel = np.array(selection.text.split(), int).reshape(dims(selection))
        data = read_item(source, h5, problems)
        if data is None:
            return None
        start, stride, count = sel
        if len(start) != data.ndim or np.any(start + stride * (count - 1) >= data.shape):
            problems.append(f"hyperslab {sel.tolist()} outside {data.shape}")
            return None
        slices = tuple(slice(a, a + s * c, s) for a, s, c in zip(start, stride, count))
        picked = data[slices]
        if picked.size != int(np.prod(dims(item))):
            problems.append(f"hyperslab selects {picked.size}, declares {dims(item)}")
            return None
        return picked.reshape(dims(item))
    if item.get("Format") == "XML":
        return np.array(item.text.split(), float).reshape(dims(item))
    file_name, path = item.text.strip().split(":", 1)
    if file_name != "results.h5":
        problems.append(f"{item.text.strip()}: not results.h5")
        return None
    if path not in h5 or not isinstance(h5[path], h5py.Dataset):
        problems.append(f"{path}: no such dataset")
        return None
    if h5[path].shape != dims(item):
        problems.append(f"{path}: shape {h5[path].shape}, declared {dims(item)}")
        return None
    return h5[path][()]


def check_run(name, folder):
    summary = json.loads((folder / "summary.json").read_text())
    check(summary["output"].get("xdmf") == "results.xdmf", f"{name}: the summary names results.xdmf")
    root = ET.parse(folder / "results.xdmf").getroot()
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
                connectivity = read_item(topology.find("DataItem"), h5, problems)
                if connectivity is not None and not np.array_equal(connectivity, np.arange(n)):
                    problems.append(f"{part_name}: connectivity is not 0..{n - 1}")
                geometry_node = grid.find("Geometry")
                if geometry_node.get("GeometryType") == "X_Y":  # one item per coordinate
                    x, y = (read_item(item, h5, problems) for item in geometry_node)
                    geometry = None if x is None or y is None else np.column_stack([x, y])
                else:
                    geometry = read_item(geometry_node.find("DataItem"), h5, problems)
                if geometry is None or geometry.shape != (n, 2):
                    problems.append(f"{part_name}: geometry {None if geometry is None else geometry.shape}")
                    continue
                attributes = {}
                for attribute in grid.findall("Attribute"):
                    a = read_item(attribute.find("DataItem"), h5, problems)
                    if a is None or a.size != n:
                        problems.append(f"{part_name}.{attribute.get('Name')}: not {n} values")
                        continue
                    attributes[attribute.get("Name")] = a.reshape(n)
                values_checked += 1
                if part_name == "balls":
                    if not np.allclose(attributes.get("radius", []), BALL_RADIUS, rtol=1e-12):
                        problems.append(f"frame {k}: ball radius {attributes.get('radius')}")
                    r = np.hypot(geometry[:, 0], geometry[:, 1])
                    if np.max(np.abs(r - PITCH_RADIUS)) > 1e-4:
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


def main():
    cli, scenes = sys.argv[1], Path(sys.argv[2])
    with tempfile.TemporaryDirectory() as tmp:
        for name, settings in RUNS.items():
            out = Path(tmp) / name
            subprocess.run([cli, "run", str(scenes / f"{name}.toml"), "--quiet", "--out", str(out),
                            *settings], check=True)
            check_run(name, out)
    print(f"{passed} passed, {failed} failed")
    return 0 if failed == 0 and passed > 0 else 1


if __name__ == "__main__":
    sys.exit(main())
