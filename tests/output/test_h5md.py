#!/usr/bin/env python3
"""results.h5 checked against the H5MD 1.1 specification (docs/output.md, "H5MD").

    python3 tests/output/test_h5md.py BEARINGSIM SCENES_DIR [RUNS_DIR]

Runs short versions of shipped scenes (rigid dry, lubricated, elastic rings, the inverter
drive) with the CLI, and checks as well every run folder in RUNS_DIR (tests/output/test_xdmf.py
writes a short run of every shipped scene and its defect runs there); reads each results.h5
with h5py:
- the /h5md group: `version` an integer array [1, 1]; `author` with a string `name`;
  `creator` with string `name` = "bearingsim" and `version` = what `bearingsim --version`
  prints;
- every particle group holds a `box` group: integer scalar `dimension` = 2 and a string array
  `boundary` of that length, each "none" or "periodic" (here all "none": nothing is periodic);
- every time-dependent element (a group holding `value`) has `step` (integer, increasing),
  `time` (float, increasing, unit "s") and `value`, with one first dimension;
- every dataset of a physical quantity has a `unit` in H5MD's unit grammar (factors
  "symbol[power]" separated by spaces), or, for a table of different quantities,
  `column_units` with one such unit per column; only the documented dimensionless datasets
  (counts, indices, flags, the film parameter) have none; the known quantities have their SI
  unit (positions "m", loads "N", resistance "Ohm", ...);
- open circuits are flagged: /observables/open_circuit is 1 exactly where the resistance is
  infinite, sample for sample.
Prints one line per check and "N passed, M failed"; exit code 0 when all passed.
"""

import os
import re
import subprocess
import sys
import tempfile
from pathlib import Path

import h5py
import numpy as np

SHORT = ["--set", "time.duration=0.001"]
SCENES = ["6208_rigid_static", "6208_lubricated", "6208_elastic_static", "6208_inverter"]
# As the elastic CLI test makes it small: a few seconds, with the stress field.
ELASTIC_SMALL = ["--set", "rings.particles=1500", "--set", "rings.threads=1", "--set",
                 "time.duration=0.00004", "--set", "time.dt=2e-8", "--set",
                 "output.interval=0.00002", "--set", "load.ramp=0.00002", "--set",
                 "effects.stress=true"]

# The inverter drive shortened (as its CLI test makes it small, 0.8 ms): drive windows at
# 0.4, 0.6 and 0.8 ms with the shaft up to speed.
INVERTER_SHORT = ["--set", "rings.particles=3000", "--set", "time.dt=2e-8", "--set",
                  "time.duration=0.0008", "--set", "drive.from=0.0004", "--set",
                  "shaft.ramp_start=0.0001", "--set", "shaft.ramp=0.0003"]
SETTINGS = {"6208_elastic_static": ELASTIC_SMALL, "6208_inverter": INVERTER_SHORT}

# Datasets without a physical unit (docs/output.md, "H5MD"): counts, indices, flags, a ratio.
DIMENSIONLESS = [
    r"/observables/conducting_balls/value",
    r"/observables/open_circuit/value",
    r"/observables/lambda/value",
    r"/observables/regime/value",
    r"/observables/micro_contacts/(ball|race|particle|vertex_index)",
    r"/observables/micro_contacts/frame_rows/value",
    r"/particles/\w+/vertex_index",
    r"/particles/\w+/defect",
    r"/observables/drive/(bvr_closed_form|bvr_measured|discharges|from_rest)",
    r"/observables/discharges/(ball|race)",
]
# Units the physics fixes, independently of how the writer spells the rest.
EXPECTED_UNITS = {
    r"/particles/\w+/position(/value)?": "m",
    r"/particles/\w+/radius": "m",
    r"/particles/\w+/current_position/value": "m",
    r"/particles/\w+/displacement/value": "m",
    r"/particles/balls/angle/value": "rad",
    r"/particles/balls/spin/value": "rad s-1",
    r"/observables/ball_load(_inner)?/value": "N",
    r"/observables/(ball_)?resistance/value": "Ohm",
    r"/observables/energy/value": "J",
    r"/observables/capacitance/value": "F",
    r"/observables/micro_contacts/normal_force": "N",
    r"/observables/micro_contacts/(x|y|position)": "m",
    r"/particles/\w+/(stress|von_mises)/value": "Pa",
    r"/observables/drive/(window_time|time)": "s",
    r"/observables/drive/(critical_voltage|threshold|common_mode|bearing_voltage)": "V",
    r"/observables/drive/bearing_current": "A",
    r"/observables/drive/bearing_capacitance": "F",
    r"/observables/drive/contact_load": "N",
    r"/observables/drive/entrainment_speed": "m s-1",
    r"/observables/drive/film_minimum": "m",
    r"/observables/discharges/(window_time|time|run_time|duration)": "s",
    r"/observables/discharges/voltage": "V",
    r"/observables/discharges/peak_current": "A",
    r"/observables/discharges/charge": "C",
    r"/observables/discharges/energy": "J",
    r"/observables/discharges/current_density": "A m-2",
    r".*/time": "s",
    r".*/frequency": "Hz",
}
EXPECTED_COLUMN_UNITS = {
    "/observables/shaft/value": ["m", "m", "rad", "rad s-1", "N m", "m"],
    "/observables/impedance/value": ["Ohm", "deg"],
}
# H5MD's unit strings: SI symbols with an optional prefix, each with an optional integer power.
SYMBOLS = ["m", "s", "kg", "g", "N", "J", "W", "Pa", "Ohm", "S", "V", "A", "F", "C", "H",
           "Hz", "rad", "deg", "K"]
PREFIXES = ["", "k", "M", "G", "m", "u", "n", "p"]
FACTOR = re.compile(r"^(%s)(%s)(-?[1-9][0-9]*)?$" % ("|".join(PREFIXES), "|".join(SYMBOLS)))

passed, failed = 0, 0


def check(name, ok, detail=""):
    global passed, failed
    if ok:
        passed += 1
        print(f"ok   - {name}")
    else:
        failed += 1
        print(f"FAIL - {name}" + (f": {detail}" if detail else ""))
    return ok


def is_string(value):
    return isinstance(value, (str, bytes))


def text(value):
    return value.decode() if isinstance(value, bytes) else str(value)


def attribute_class(obj, name):
    """HDF5's datatype class and the shape of an attribute."""
    a = obj.attrs.get_id(name)
    return a.get_type().get_class(), a.shape


def valid_unit(unit):
    return bool(unit) and all(FACTOR.match(f) for f in unit.split(" "))


def matches(path, patterns):
    return any(re.fullmatch(p, path) for p in patterns)


def check_h5md_group(f, label, version):
    if not check(f"{label}: /h5md is a group", isinstance(f.get("h5md"), h5py.Group)):
        return
    h = f["h5md"]
    cls, shape = attribute_class(h, "version") if "version" in h.attrs else (None, None)
    check(f"{label}: /h5md version is an integer [2] = [1, 1]",
          cls == h5py.h5t.INTEGER and shape == (2,) and list(h.attrs["version"]) == [1, 1],
          f"class {cls}, shape {shape}")
    for sub, names in (("author", ["name"]), ("creator", ["name", "version"])):
        g = h.get(sub)
        ok = isinstance(g, h5py.Group)
        for n in names:
            ok = ok and n in g.attrs and attribute_class(g, n) == (h5py.h5t.STRING, ())
            ok = ok and bool(text(g.attrs[n]))
        check(f"{label}: /h5md/{sub} is a group with string {names}", ok)
    creator = h.get("creator")
    if creator is not None and "name" in creator.attrs:
        check(f"{label}: creator name is bearingsim", text(creator.attrs["name"]) == "bearingsim")
        check(f"{label}: creator version is the program's ({version})",
              text(creator.attrs.get("version", "")) == version,
              text(creator.attrs.get("version", "")))


def check_boxes(f, label):
    groups = [g for g in f["particles"].values() if isinstance(g, h5py.Group)]
    check(f"{label}: there are particle groups", len(groups) >= 4, str(len(groups)))
    for g in groups:
        box = g.get("box")
        ok = isinstance(box, h5py.Group) and "dimension" in box.attrs and "boundary" in box.attrs
        detail = "no box group with dimension and boundary"
        if ok:
            dim_cls, dim_shape = attribute_class(box, "dimension")
            b_cls, b_shape = attribute_class(box, "boundary")
            boundary = [text(b) for b in box.attrs["boundary"]]
            ok = (dim_cls == h5py.h5t.INTEGER and dim_shape == () and
                  int(box.attrs["dimension"]) == 2 and b_cls == h5py.h5t.STRING and
                  b_shape == (2,) and all(b in ("none", "periodic") for b in boundary) and
                  ("edges" in box or "periodic" not in boundary) and boundary == ["none"] * 2)
            detail = f"dimension {box.attrs['dimension']} {dim_shape}, boundary {boundary}"
        check(f"{label}: {g.name}/box: dimension 2, boundary [none, none]", ok, detail)


def time_dependent_elements(f):
    out = []

    def visit(name, obj):
        if isinstance(obj, h5py.Group) and "value" in obj and name != "h5md":
            out.append(obj)
    f.visititems(visit)
    return out


def check_time_dependent(f, label):
    elements = time_dependent_elements(f)
    bad = []
    for g in elements:
        step, time, value = g.get("step"), g.get("time"), g.get("value")
        if not all(isinstance(d, h5py.Dataset) for d in (step, time, value)):
            bad.append(f"{g.name}: step/time/value missing")
            continue
        if step.dtype.kind != "i" or time.dtype.kind != "f":
            bad.append(f"{g.name}: step {step.dtype}, time {time.dtype}")
            continue
        if not (step.ndim == 1 and time.shape == step.shape and value.ndim >= 1 and
                value.shape[0] == step.shape[0]):
            bad.append(f"{g.name}: step {step.shape}, time {time.shape}, value {value.shape}")
            continue
        s, t = step[()], time[()]
        if np.any(np.diff(s) <= 0) or np.any(np.diff(t) < 0):
            bad.append(f"{g.name}: step or time not increasing")
    check(f"{label}: {len(elements)} time-dependent elements have step/time/value with one "
          "first dimension, increasing", not bad and len(elements) >= 10, "; ".join(bad[:5]))


def numeric_datasets(f):
    out = []

    def visit(name, obj):
        if isinstance(obj, h5py.Dataset) and obj.dtype.kind in "iuf" and \
                not name.startswith("h5md") and not name.endswith("/step"):
            out.append(obj)
    f.visititems(visit)
    return out


def check_units(f, label):
    missing, malformed, wrong, unexpected = [], [], [], []
    datasets = numeric_datasets(f)
    for d in datasets:
        path = d.name
        if matches(path, DIMENSIONLESS):
            if "unit" in d.attrs:
                unexpected.append(f"{path}: {text(d.attrs['unit'])}")
            continue
        if path in EXPECTED_COLUMN_UNITS:
            cols = [text(u) for u in d.attrs.get("column_units", [])]
            if cols != EXPECTED_COLUMN_UNITS[path] or d.shape[-1] != len(cols):
                wrong.append(f"{path}: column_units {cols}")
            continue
        if "unit" not in d.attrs:
            missing.append(path)
            continue
        cls, shape = attribute_class(d, "unit")
        unit = text(d.attrs["unit"])
        if cls != h5py.h5t.STRING or shape != () or not valid_unit(unit):
            malformed.append(f"{path}: {unit!r}")
        for pattern, want in EXPECTED_UNITS.items():
            if re.fullmatch(pattern, path) and unit != want:
                wrong.append(f"{path}: {unit!r}, expected {want!r}")
    check(f"{label}: every one of {len(datasets)} numeric datasets of a quantity has a unit",
          not missing, ", ".join(missing))
    check(f"{label}: units are H5MD unit strings", not malformed, ", ".join(malformed))
    check(f"{label}: units are the quantities' SI units", not wrong, "; ".join(wrong))
    check(f"{label}: dimensionless datasets carry no unit", not unexpected, ", ".join(unexpected))


def check_open_flag(f, label):
    r, o = f.get("observables/resistance"), f.get("observables/open_circuit")
    if not check(f"{label}: /observables/open_circuit beside /observables/resistance",
                 r is not None and o is not None):
        return
    R, flag = r["value"][()], o["value"][()]
    check(f"{label}: open_circuit is an integer series on the resistance's steps",
          o["value"].dtype.kind == "i" and np.array_equal(o["step"][()], r["step"][()]))
    check(f"{label}: open_circuit = 1 exactly where R is inf ({int(np.sum(np.isinf(R)))} of "
          f"{R.size} samples)", np.array_equal(flag == 1, np.isinf(R)) and
          set(np.unique(flag)) <= {0, 1})


def check_drive(f, label):
    """The drive's datasets are there with their units (check_units) and not empty."""
    drive, discharges = f.get("observables/drive"), f.get("observables/discharges")
    check(f"{label}: /observables/drive and /observables/discharges are written",
          drive is not None and discharges is not None and drive["window_time"].size > 0,
          "" if drive is None else f"{drive['window_time'].size} windows")
    if drive is not None and discharges is not None:
        print(f"     ({drive['window_time'].size} windows, {discharges['voltage'].size} discharges)")


def main():
    if len(sys.argv) not in (3, 4):
        sys.exit(__doc__)
    cli, scenes = sys.argv[1], Path(sys.argv[2])
    line = subprocess.run([cli, "--version"], capture_output=True, text=True, check=True).stdout
    version = line.split()[1]
    with tempfile.TemporaryDirectory() as tmp:
        for scene in SCENES:
            out = Path(tmp) / scene
            p = subprocess.run([cli, "run", str(scenes / f"{scene}.toml"),
                                *SETTINGS.get(scene, SHORT),
                                "--out", str(out)], capture_output=True, text=True, timeout=300)
            if not check(f"{scene}: runs", p.returncode == 0, p.stderr.strip()):
                continue
            with h5py.File(out / "results.h5", "r") as f:
                check_h5md_group(f, scene, version)
                check_boxes(f, scene)
                check_time_dependent(f, scene)
                check_units(f, scene)
                if "elastic" not in scene:  # the elastic scene has no circuit
                    check_open_flag(f, scene)
                if scene == "6208_inverter":
                    check_drive(f, scene)
    folders = sorted(Path(sys.argv[3]).glob("*/results.h5")) if len(sys.argv) == 4 else []
    if len(sys.argv) == 4:
        check(f"{len(folders)} run folders in {sys.argv[3]}", len(folders) >= 13)
    for path in folders:
        label = path.parent.name
        with h5py.File(path, "r") as f:
            check_h5md_group(f, label, version)
            check_boxes(f, label)
            check_time_dependent(f, label)
            check_units(f, label)
            if "/observables/resistance" in f:
                check_open_flag(f, label)
            if "/observables/drive" in f:
                check_drive(f, label)
    print(f"{passed} passed, {failed} failed")
    sys.exit(0 if failed == 0 else 1)


if __name__ == "__main__":
    main()
