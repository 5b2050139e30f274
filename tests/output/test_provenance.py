#!/usr/bin/env python3
"""Every results folder says what made it and re-runs from its own scene.toml (docs/output.md,
"Provenance").

    python3 tests/output/test_provenance.py BEARINGSIM SOURCE_DIR

- `bearingsim --version` names the version and the git commit; when SOURCE_DIR is a git work
  tree, the commit is `git rev-parse HEAD`'s (with "-dirty" for uncommitted changes);
- a `git archive` of HEAD (no .git) still gives the commit: cmake/WriteVersion.cmake run on
  the unpacked archive writes HEAD's commit;
- summary.json's `provenance` {version, git_commit, build_type, compiler, started_utc, host}
  agrees with --version, the clock and the host name; results.h5 has the same as root
  attributes; scene.toml's first line carries them;
- scene.toml holds every key of `bearingsim keys` with a value (catalogue values too:
  data/bearings, data/materials, data/lubricants), floats in the shortest form that reads
  back the same (no 17-digit expansions);
- the folder copied elsewhere re-runs from its own scene.toml with no data/ at all
  (BEARINGSIM_DATA pointing at an empty folder) to the same summary: every number identical,
  everything but provenance, timing, memory, wall times, the output paths and how the scene
  was given.
Prints one line per check and "N passed, M failed"; exit code 0 when all passed.
"""

import datetime
import json
import os
import re
import shutil
import socket
import subprocess
import sys
import tempfile
import tomllib
from pathlib import Path

import h5py

# Short runs of shipped scenes: the paper's dry rigid scene (static, catalogue steel) and the
# lubricated one (the physical models' materials and a lubricant from data/lubricants).
RUNS = {
    "6208_rigid_static": ["--set", "time.duration=0.0005", "--set", "rings.particles=4000",
                          "--set", "load.Fr=-4000"],
    "6208_lubricated": ["--set", "time.duration=0.0006", "--set", "rings.particles=4000",
                        "--set", "time.dt=1e-7"],
}
# What describes the invocation, the machine or the moment, not what was computed.
NOT_COMPARED = {"provenance", "timing", "memory", "output"}
NOT_COMPARED_SCENE = {"origin", "overrides"}
WALL_TIMES = {"wall_s", "solve_s"}  # at any level

passed, failed = 0, 0


def check(ok, what):
    global passed, failed
    print(("ok   " if ok else "FAIL ") + what)
    if ok:
        passed += 1
    else:
        failed += 1
    return ok


def differences(a, b, path=""):
    """Where two summaries differ (numbers exactly: the runs are deterministic)."""
    if isinstance(a, dict) and isinstance(b, dict):
        out = []
        for k in sorted(set(a) | set(b)):
            if (path == "" and k in NOT_COMPARED or path == ".scene" and k in NOT_COMPARED_SCENE
                    or k in WALL_TIMES):
                continue
            if k not in a or k not in b:
                out.append(f"{path}.{k}: only in one")
            else:
                out += differences(a[k], b[k], f"{path}.{k}")
        return out
    if isinstance(a, list) and isinstance(b, list):
        if len(a) != len(b):
            return [f"{path}: {len(a)} vs {len(b)} items"]
        return [d for i, (x, y) in enumerate(zip(a, b)) for d in differences(x, y, f"{path}[{i}]")]
    return [] if a == b else [f"{path}: {a!r} vs {b!r}"]


def git(source, *args):
    try:
        r = subprocess.run(["git", "-C", str(source), *args], capture_output=True, text=True)
    except FileNotFoundError:  # no git on this machine: nothing to compare with
        return None
    return r.stdout.strip() if r.returncode == 0 else None


def check_version(cli, source, work):
    line = subprocess.run([cli, "--version"], capture_output=True, text=True, check=True).stdout
    m = re.match(r"^bearingsim (\d+\.\d+\.\d+) \(git ([0-9a-f]{7,}(-dirty)?|unknown), (\w*), (.+)\)$",
                 line.strip())
    check(m is not None, f"--version: {line.strip()}")
    if m is None:
        return None
    top = git(source, "rev-parse", "--show-toplevel")
    if top and Path(top).resolve() == Path(source).resolve():
        head = git(source, "rev-parse", "HEAD")
        commit = m.group(2)
        check(head.startswith(commit.removesuffix("-dirty")),
              f"--version's commit {commit} is HEAD's {head[:12]}")
        # The same sources as a tarball (no .git): WriteVersion finds the commit git archive
        # wrote into cmake/git-commit.txt.
        unpacked = work / "tarball"
        unpacked.mkdir()
        archive = subprocess.run(["git", "-C", str(source), "archive", "HEAD", "cmake"],
                                 capture_output=True, check=True).stdout
        subprocess.run(["tar", "-x", "-C", str(unpacked)], input=archive, check=True)
        out = work / "version_info.cpp"
        subprocess.run(["cmake", f"-DSOURCE_DIR={unpacked}", f"-DOUTPUT={out}", "-DVERSION=0",
                        "-DBUILD_TYPE=x", "-DCOMPILER=y", "-P",
                        str(unpacked / "cmake" / "WriteVersion.cmake")], check=True)
        check(f'"{head[:12]}"' in out.read_text(),
              f"a git archive of HEAD (no .git) still names commit {head[:12]}")
    else:
        print("(not a git work tree: the commit is not compared with git's)")
    return {"version": m.group(1), "git_commit": m.group(2), "build_type": m.group(4),
            "compiler": m.group(5)}


def check_folder(name, folder, build, started_before):
    summary = json.loads((folder / "summary.json").read_text())
    p = summary.get("provenance", {})
    check(set(p) == {"version", "git_commit", "build_type", "compiler", "started_utc", "host"},
          f"{name}: summary.json provenance has {sorted(p)}")
    check(all(p.get(k) == v for k, v in build.items()),
          f"{name}: provenance names what --version prints")
    started = datetime.datetime.strptime(p.get("started_utc", ""), "%Y-%m-%dT%H:%M:%SZ")
    started = started.replace(tzinfo=datetime.timezone.utc)
    now = datetime.datetime.now(datetime.timezone.utc)
    check(started_before - datetime.timedelta(seconds=1) <= started <= now,
          f"{name}: started_utc {p['started_utc']} is within the run")
    check(p.get("host") == socket.gethostname(), f"{name}: host {p.get('host')}")
    with h5py.File(folder / "results.h5", "r", locking=False) as f:
        attrs = {k: (v.decode() if isinstance(v, bytes) else str(v)) for k, v in f.attrs.items()}
    check(all(attrs.get(k) == v for k, v in p.items()),
          f"{name}: results.h5 root attributes carry the same provenance")
    text = (folder / "scene.toml").read_text()
    first = text.splitlines()[0]
    check(p["git_commit"] in first and p["started_utc"] in first and p["host"] in first,
          f"{name}: scene.toml's first line: {first}")
    log = (folder / "run.log").read_text().splitlines()
    t = summary["time"]
    ending = (f"{summary['status']} after " if "status" in summary else "complete after ")
    check(log and log[0] == first[2:] and log[1] == f"scene {summary['scene']['origin']}"
          and any(l.startswith(ending) and l.endswith(
              f": {t['steps']} steps, t = {t['simulated_s']:.9g} s, "
              f"{summary['output']['frames']} frames in results.h5") for l in log)
          and all(f"  --set {o}" in log for o in summary["scene"].get("overrides", [])),
          f"{name}: run.log says what ran and how it ended ({len(log)} lines)")
    return summary, text


def check_resolved(name, text, cli):
    scene = tomllib.loads(text)
    keys = subprocess.run([cli, "keys"], capture_output=True, text=True, check=True).stdout
    declared = [l.split()[0] for l in keys.splitlines()
                if re.match(r"^[a-z_]+\.[a-z_0-9]+\s", l)]
    missing = [k for k in declared
               if k.split(".", 1)[1] not in scene.get(k.split(".", 1)[0], {})]
    check(declared and not missing,
          f"{name}: scene.toml sets all {len(declared)} keys" + (f" (missing {missing})" if missing else ""))
    long = re.findall(r"[0-9]\.?[0-9]{16,}", text)
    check(not long, f"{name}: floats in their shortest form" + (f" (got {long[:3]})" if long else ""))
    # Catalogue values, as the files give them (independently read here).
    check(scene["materials"]["cage_youngs_modulus"] == 3e9 and scene["bearing"]["balls"] == 9
          and scene["bearing"]["ball_radius"] == 0.0063,
          f"{name}: the catalogue's values are in it (cage E = 3e9 Pa, Z = 9, r_b = 6.3 mm)")


def main():
    cli, source = sys.argv[1], Path(sys.argv[2])
    with tempfile.TemporaryDirectory() as tmp:
        work = Path(tmp)
        build = check_version(cli, source, work)
        if build is None:
            return 1
        empty_data = work / "no_data"
        empty_data.mkdir()
        for name, settings in RUNS.items():
            first = work / name / "first"
            started = datetime.datetime.now(datetime.timezone.utc).replace(microsecond=0)
            subprocess.run([cli, "run", str(source / "data" / "scenes" / f"{name}.toml"),
                            "--quiet", "--out", str(first), *settings], check=True)
            summary, text = check_folder(name, first, build, started)
            check_resolved(name, text, cli)
            # Elsewhere, without the source tree's data/: only the folder's own scene.toml.
            copy = work / "elsewhere" / name
            shutil.copytree(first, copy)
            shutil.rmtree(first)
            again = work / name / "again"
            env = dict(os.environ, BEARINGSIM_DATA=str(empty_data))
            r = subprocess.run([cli, "run", str(copy / "scene.toml"), "--quiet", "--out",
                                str(again)], env=env, capture_output=True, text=True)
            if not check(r.returncode == 0, f"{name}: the copy re-runs from its scene.toml "
                         f"with an empty data folder (exit {r.returncode}) {r.stderr.strip()}"):
                continue
            rerun = json.loads((again / "summary.json").read_text())
            diff = differences(summary, rerun)
            check(not diff, f"{name}: the re-run's summary is the same" +
                  (f": {diff[:5]}" if diff else ""))
            body = lambda t: [l for l in t.splitlines() if not l.startswith("#")]
            check(body((again / "scene.toml").read_text()) == body(text),
                  f"{name}: the re-run's scene.toml is the same (a fixed point)")
    print(f"{passed} passed, {failed} failed")
    return 0 if failed == 0 and passed > 0 else 1


if __name__ == "__main__":
    sys.exit(main())
