#!/usr/bin/env python3
"""Every run folder's results.xdmf opened by ParaView itself (docs/output.md, "ParaView").

    python3 tests/output/test_paraview.py RUNS_DIR

RUNS_DIR holds the run folders tests/output/test_xdmf.py wrote (a short run of every shipped
scene, and its defect runs). Each results.xdmf is opened with ParaView's own readers from
Debian's python3-paraview (scripts/install-deps.sh --paraview): the reader ParaView picks for
the file (OpenDataFile: an Xdmf3 reader) and both Xdmf3 readers by name. At every time step
the reader offers:
- the time steps are results.h5's frame times;
- the blocks are the frame's parts (names as results.xdmf gives them), each a point cloud of
  one one-point cell per point (VTK's poly-vertex of one point, from XDMF's Polyvertex);
- each block's points are the part's geometry (x, y, 0) and each point array its attribute, as
  results.h5 holds them for that frame: resolved from results.xdmf by test_xdmf.read_item,
  which checks that every item names a dataset of results.h5 with its shape and that a time
  series' slab is that frame's.
A reader that crashes takes the process with it: the test fails, the last line naming the
folder. Exit 77 (CTest: skipped) when python3-paraview is not installed.
"""

import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import h5py
import numpy as np

sys.path.insert(0, str(Path(__file__).parent))
from test_xdmf import read_item  # noqa: E402

try:
    from paraview import servermanager, simple
    from vtkmodules.util.numpy_support import vtk_to_numpy
except ImportError:
    print("ParaView's Python modules (Debian's python3-paraview) are not installed: skipped")
    sys.exit(77)

passed, failed = 0, 0


def check(ok, what):
    global passed, failed
    print(("ok   " if ok else "FAIL ") + what, flush=True)
    if ok:
        passed += 1
    else:
        failed += 1
    return ok


def expected_frames(folder):
    """Per frame: {part: (points N×2, {attribute: N values})} as results.xdmf resolves them."""
    root = ET.parse(folder / "results.xdmf").getroot()
    frames, problems = [], []
    with h5py.File(folder / "results.h5", "r", locking=False) as h5:
        for k, frame in enumerate(root.find("Domain/Grid").findall("Grid")):
            parts = {}
            for grid in frame.findall("Grid"):
                xy = read_item(grid.find("Geometry/DataItem"), h5, problems, k)
                fields = {a.get("Name"): read_item(a.find("DataItem"), h5, problems, k)
                          for a in grid.findall("Attribute")}
                parts[grid.get("Name")] = (xy, fields)
            frames.append((float(frame.find("Time").get("Value")), parts))
        times = h5["/particles/balls/position/time"][()]
    return frames, times, problems


def leaves(data, name=None):
    """[(name or None, vtkDataSet)] of the reader's output in order. Xdmf3ReaderS gives each
    part as a multipiece without a name, Xdmf3ReaderT as a block named `part` or `part[i]`."""
    if data.IsA("vtkMultiBlockDataSet") or data.IsA("vtkMultiPieceDataSet"):
        pieces = data.IsA("vtkMultiPieceDataSet")
        found = []
        for i in range(data.GetNumberOfPieces() if pieces else data.GetNumberOfBlocks()):
            meta = data.GetMetaData(i) if data.HasMetaData(i) else None
            child_name = meta.Get(data.NAME()) if meta and meta.Has(data.NAME()) else name
            found += leaves(data.GetPiece(i) if pieces else data.GetBlock(i), child_name)
        return found
    return [(None if name is None else name.split("[")[0], data)]


def compare_frame(k, parts, read):
    """The reader's leaves of frame k against results.xdmf's parts, in the file's order."""
    problems = []
    names = [name for name, _ in read]
    if len(read) != len(parts) or any(n not in (None, p) for n, p in zip(names, parts)):
        return [f"frame {k}: blocks {names}, results.xdmf's parts {list(parts)}"]
    for (name, (xy, fields)), (_, block) in zip(parts.items(), read):
        n = len(xy)
        points = vtk_to_numpy(block.GetPoints().GetData())
        if points.shape != (n, 3) or not (np.array_equal(points[:, :2], xy) and not points[:, 2].any()):
            problems.append(f"frame {k}: {name}'s points are not its geometry")
        cells = block.GetCells()
        if not (np.array_equal(vtk_to_numpy(cells.GetConnectivityArray()), np.arange(n))
                and np.array_equal(vtk_to_numpy(cells.GetOffsetsArray()), np.arange(n + 1))):
            problems.append(f"frame {k}: {name} is not {n} one-point cells")
        point_data = block.GetPointData()
        names = {point_data.GetArrayName(i) for i in range(point_data.GetNumberOfArrays())}
        if names != set(fields):
            problems.append(f"frame {k}: {name}'s arrays {sorted(names)}, not {sorted(fields)}")
            continue
        for field, want in fields.items():
            got = vtk_to_numpy(point_data.GetArray(field)).reshape(-1)
            if not np.array_equal(got, np.asarray(want).reshape(-1)):
                problems.append(f"frame {k}: {name}.{field} differs from results.h5")
    return problems


def check_folder(folder):
    frames, times, problems = expected_frames(folder)
    if not check(not problems and len(frames) > 0, f"{folder.name}: results.xdmf resolves ({problems[:3]})"):
        return
    path = str((folder / "results.xdmf").resolve())
    default = simple.OpenDataFile(path)
    picked = default.GetXMLName()
    simple.Delete(default)
    check(picked.startswith("Xdmf3Reader"), f"{folder.name}: ParaView opens it with {picked}")
    for reader_name in ("Xdmf3ReaderS", "Xdmf3ReaderT"):
        print(f"     {folder.name}: {reader_name} ...", flush=True)
        reader = getattr(simple, reader_name)(FileName=[path])
        reader.UpdatePipelineInformation()
        steps = np.atleast_1d(np.array(reader.TimestepValues, float))
        check(np.array_equal(steps, times), f"{folder.name}: {reader_name} offers the "
              f"{len(times)} frame times of results.h5")
        problems = []
        for k, (t, parts) in enumerate(frames):
            reader.UpdatePipeline(t)
            problems += compare_frame(k, parts, leaves(servermanager.Fetch(reader)))
        check(not problems, f"{folder.name}: {reader_name} reads every frame's {len(frames[-1][1])} "
              f"parts, points and arrays as results.h5 holds them" + (f": {problems[:4]}" if problems else ""))
        simple.Delete(reader)


def main():
    folders = sorted(p.parent for p in Path(sys.argv[1]).glob("*/results.xdmf"))
    check(len(folders) >= 13, f"{len(folders)} run folders to open")
    for folder in folders:
        check_folder(folder)
    print(f"{passed} passed, {failed} failed")
    return 0 if failed == 0 and passed > 0 else 1


if __name__ == "__main__":
    sys.exit(main())
