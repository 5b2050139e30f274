#!/usr/bin/env python3
"""CI: the folder the README's first command wrote holds the complete run it promises.

    python3 .ci/check_readme_run.py out/default

The run is the embedded default scene as shipped (full size). Checks, each against the run's
own scene.toml (its resolved keys) rather than numbers kept here:
- summary.json says "complete" and simulated the scene's duration (steps · dt);
- results.h5 opens, its status attribute is "complete", its frames end at the duration and
  are as many as summary.json counts, one every output.interval plus the start;
- results.xdmf is an XDMF document with one frame per results.h5 frame;
- run.log says complete with the same steps and frames; scene.toml names the embedded scene.
Exit 0 when all hold, 1 otherwise (each failure on its own line).
"""

import json
import math
import sys
import tomllib
import xml.etree.ElementTree as ET
from pathlib import Path

import h5py


def main():
    folder = Path(sys.argv[1])
    failures = []

    def require(ok, what):
        print(("ok   " if ok else "FAIL ") + what)
        if not ok:
            failures.append(what)

    scene = tomllib.loads((folder / "scene.toml").read_text())
    summary = json.loads((folder / "summary.json").read_text())
    dt, duration = scene["time"]["dt"], scene["time"]["duration"]
    interval = scene["output"]["interval"]
    steps = round(duration / dt)
    require(summary["status"] == "complete", f"summary.json: status {summary['status']}")
    require(summary["scene"]["origin"] == "<embedded default scene>"
            and summary["scene"]["overrides"] == [],
            f"the embedded default scene ran as shipped ({summary['scene']['origin']}, "
            f"overrides {summary['scene']['overrides']})")
    with h5py.File(folder / "results.h5", "r") as h5:
        status = h5.attrs["status"]
        times = h5["/particles/balls/position/time"][()]
    require(status == "complete", f"results.h5: status {status}")
    frames = summary["output"]["frames"]
    require(len(times) == frames and math.isclose(times[-1], duration, rel_tol=1e-9)
            and frames >= round(duration / interval) + 1,
            f"results.h5: {len(times)} frames (summary {frames}) to t = {times[-1]:.6g} s "
            f"(duration {duration} s, every {interval} s)")
    root = ET.parse(folder / "results.xdmf").getroot()
    xdmf_frames = len(root.find("Domain/Grid").findall("Grid"))
    require(root.tag == "Xdmf" and xdmf_frames == frames, f"results.xdmf: {xdmf_frames} frames")
    log = (folder / "run.log").read_text()
    require("complete after" in log and f"{steps} steps" in log and f"{frames} frames" in log,
            f"run.log: complete, {steps} steps, {frames} frames")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
