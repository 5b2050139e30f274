"""The Python package against the CLI and against results.h5 read directly (docs/python.md)."""

import math
import os
import signal
import subprocess
import threading
import time
import tomllib

import h5py
import numpy as np
import pytest

import bearingsim
from conftest import CASES, CLI, SCENES, cli, cli_settings, read_summary

# What differs between two runs of the same scene: when and where they ran, how long.
VOLATILE = {"timing", "provenance", "started_utc", "host", "wall_s", "peak_rss_mb", "out_dir",
            "memory"}


def same_numbers(a, b, path=""):
    """Every number of summary a equals b's (rel. 1e-12, as the reference results test),
    every string and key the same; the volatile sections left out."""
    if isinstance(a, dict):
        assert isinstance(b, dict), path
        keys_a = {k for k in a if k not in VOLATILE}
        keys_b = {k for k in b if k not in VOLATILE}
        assert keys_a == keys_b, f"{path}: keys differ: {keys_a ^ keys_b}"
        for k in keys_a:
            same_numbers(a[k], b[k], f"{path}/{k}")
    elif isinstance(a, list):
        assert isinstance(b, list) and len(a) == len(b), path
        for i, (x, y) in enumerate(zip(a, b)):
            same_numbers(x, y, f"{path}[{i}]")
    elif isinstance(a, float) or isinstance(b, float):
        assert math.isclose(a, b, rel_tol=1e-12, abs_tol=1e-300) or (
            math.isnan(a) and math.isnan(b)), f"{path}: {a} != {b}"
    else:
        assert a == b, f"{path}: {a!r} != {b!r}"


def test_run_gives_the_cli_summary(case):
    name, cli_dir, run = case
    assert run.status == "complete"
    same_numbers(read_summary(cli_dir), run.summary)
    # The summary `run` returns is the one in the folder.
    same_numbers(run.outcome["summary"], run.summary)


def test_load_reads_a_cli_folder(case):
    name, cli_dir, _ = case
    r = bearingsim.load(cli_dir)
    assert isinstance(r, bearingsim.Run) and r.status == "complete"
    assert r.summary == read_summary(cli_dir)
    assert r.scene == tomllib.loads((cli_dir / "scene.toml").read_text())


def test_frames_have_the_file_shapes_and_are_in_metres(case):
    name, cli_dir, _ = case
    r = bearingsim.load(cli_dir)
    step, t, xy = r.frames("balls/position")
    with h5py.File(cli_dir / "results.h5", "r") as f:
        g = f["/particles/balls/position"]
        assert xy.shape == g["value"].shape and step.shape == g["step"].shape
        np.testing.assert_array_equal(xy, g["value"][()])
    scene = r.scene
    bearing = tomllib.loads((SCENES.parent / "bearings" / "6208.toml").read_text())
    assert xy.shape[1:] == (bearing["balls"], 2)
    # Frames every output.interval from t = 0, the last at the end; t = step·dt.
    dt, interval = scene["time"]["dt"], scene["output"]["interval"]
    np.testing.assert_allclose(t, step * dt, rtol=1e-9, atol=1e-15)
    assert t[0] == 0.0 and np.all(np.diff(t) > 0)
    assert len(t) >= math.floor(t[-1] / interval + 1e-9) + 1
    # Metres: the ball centres sit between the races, at the catalogue's inner race radius
    # plus a ball radius (30.3 mm for the 6208), give or take the contact deflections.
    pitch = bearing["inner_race_radius"] + bearing["ball_radius"]
    radius = np.hypot(xy[..., 0], xy[..., 1])
    np.testing.assert_allclose(radius, pitch, rtol=1e-3)


def test_series_have_the_file_shapes_and_units(case):
    name, cli_dir, _ = case
    r = bearingsim.load(cli_dir)
    assert "resistance" in r.names() and "balls/position" in r.names()
    t, R = r.series("resistance")
    with h5py.File(cli_dir / "results.h5", "r") as f:
        g = f["/observables/resistance"]
        assert R.shape == g["value"].shape == t.shape
        unit = g["value"].attrs.get("unit", g.attrs.get("unit"))
    assert r.unit("resistance") == (None if unit is None else bearingsim.reader.text(unit))
    # Samples at electrical.sample_rate from t = 0.
    rate = r.summary["electrical"]["sample_rate_hz"]
    np.testing.assert_allclose(np.diff(t), 1.0 / rate, rtol=1e-6)
    # Ohms: R_mean, R_min, R_max of the summary recomputed from the series over its window.
    el = r.summary["electrical"]
    assert len(t) == el["samples"]
    window = R[t >= el["statistics_from_s"] - 0.5 / rate]
    assert len(window) == el["samples_in_window"]
    if el["R_mean_ohm"] is not None:
        assert el["R_mean_ohm"] == pytest.approx(window.mean(), rel=1e-9)
        assert (el["R_min_ohm"], el["R_max_ohm"]) == (window.min(), window.max())


def test_a_bad_key_raises_scene_error_with_the_cli_line(scratch):
    scene = SCENES / "6208_rigid_static.toml"
    p = cli("run", scene, "--out", scratch / "bad_cli", "--set", "load.Frr=-4000", check=False)
    assert p.returncode == 2
    line = p.stderr.strip().splitlines()[-1]
    assert line.startswith("bearingsim: error: ")
    with pytest.raises(bearingsim.SceneError) as e:
        bearingsim.run(scene, set={"load.Frr": -4000}, out=scratch / "bad_py")
    assert str(e.value) == line[len("bearingsim: error: "):]
    assert not (scratch / "bad_py").exists()  # nothing written
    # A value out of range and a folder that is a file: the CLI's exit-2 cases too.
    (scratch / "a_file").write_text("")
    for settings, out in (({"time.dt": -1.0}, scratch / "bad_py2"), ({}, scratch / "a_file")):
        p = cli("run", scene, "--out", out, *cli_settings(settings), check=False)
        assert p.returncode == 2
        with pytest.raises(bearingsim.SceneError) as e:
            bearingsim.run(scene, set=settings, out=out)
        assert str(e.value) == p.stderr.strip().splitlines()[-1][len("bearingsim: error: "):]


def test_keys_are_the_cli_table():
    keys = bearingsim.keys()
    lines = cli("keys").stdout.splitlines()
    assert len(keys) == len(lines) > 50
    for line, (key, row) in zip(lines, keys.items()):
        assert line.startswith(f"{key} = {row['default_phrase']}  [{row['unit']}]  ")
        assert row["default_phrase"].startswith(row["default"])
    assert keys["load.Fr"]["unit"] == "N" and keys["load.Fr"]["type"] == "number"


def test_progress_reaches_the_callback_and_an_exception_stops_the_run(scratch):
    scene, settings = CASES["dynamic"]
    fractions = []
    bearingsim.run(SCENES / scene, set={**settings, "time.duration": 0.0003},
                   out=scratch / "progress", progress=fractions.append)
    assert fractions and fractions[-1] == 1.0
    assert all(0.0 <= f <= 1.0 for f in fractions) and fractions == sorted(fractions)

    class Stop(Exception):
        pass

    def stop(fraction):
        raise Stop(fraction)
    with pytest.raises(Stop):
        bearingsim.run(SCENES / scene, set={**settings, "time.duration": 0.01},
                       out=scratch / "stopped", progress=stop)
    r = bearingsim.load(scratch / "stopped")
    assert r.status == "interrupted"
    assert r.summary["status"] == "interrupted"


def test_sweep_runs_every_value_into_its_folder(scratch):
    scene, settings = CASES["static"]
    s = bearingsim.sweep(SCENES / scene, vary={"load.Fr": [-2000, -6000]},
                         set={k: v for k, v in settings.items() if k != "load.Fr"},
                         out=scratch / "sweep")
    assert s.exit_code == 0 and s.varied == ["load.Fr"]
    assert [row["load.Fr"] for row in s.rows] == [-2000, -6000]
    runs = s.runs
    assert [r.scene["load"]["Fr"] for r in runs] == [-2000.0, -6000.0]
    for row, r in zip(s.rows, runs):
        assert row["status"] == r.status == "complete"
        assert row["Qmax_N"] == r.summary["load_distribution"]["Qmax_N"]
    # Three times the load, more on the most loaded ball.
    assert runs[1].summary["load_distribution"]["Qmax_N"] > runs[0].summary[
        "load_distribution"]["Qmax_N"]
    assert isinstance(bearingsim.load(scratch / "sweep"), bearingsim.Sweep)


def test_sweep_progress_reaches_the_callback_and_an_exception_stops_the_sweep(scratch):
    scene, settings = CASES["dynamic"]
    base = {**settings, "time.duration": 0.0003}
    fractions = []
    s = bearingsim.sweep(SCENES / scene, vary={"load.Fr": [-2000, -3000]}, set=base,
                         out=scratch / "sweep_progress", progress=fractions.append)
    assert s.exit_code == 0 and fractions and fractions[-1] == 1.0
    assert all(0.0 <= f <= 1.0 for f in fractions) and fractions == sorted(fractions)
    # Each case's end: half of the sweep after the first of two.
    assert 0.5 in fractions, fractions

    class Stop(Exception):
        pass

    def stop_in_first_case(fraction):
        if fraction > 0.0:
            raise Stop(fraction)
    with pytest.raises(Stop):
        bearingsim.sweep(SCENES / scene, vary={"load.Fr": [-2000, -3000, -4000]},
                         set={**base, "time.duration": 0.01}, out=scratch / "sweep_stopped",
                         progress=stop_in_first_case)
    first = bearingsim.load(scratch / "sweep_stopped" / "load.Fr=-2000")
    assert first.status == "interrupted"
    # The sweep stopped there: the other cases never started.
    assert not (scratch / "sweep_stopped" / "load.Fr=-3000" / "summary.json").exists()
    assert not (scratch / "sweep_stopped" / "load.Fr=-4000").exists()


def test_compare_is_the_cli_compare(scratch):
    scene, settings = CASES["static"]
    a, b = scratch / "compare_a", scratch / "compare_b"
    ra = bearingsim.run(SCENES / scene, set=settings, out=a)
    bearingsim.run(SCENES / scene, set={**settings, "load.Fr": -4400}, out=b)
    same = bearingsim.compare(ra, a / "summary.json")
    assert same.ok and same.beyond == 0 and all(row[4] for row in same.rows)
    differ = bearingsim.compare(a, b)
    cli_run = subprocess.run([CLI, "compare", str(a), str(b)], capture_output=True, text=True)
    assert not differ and cli_run.returncode == 1
    assert str(differ) == cli_run.stdout
    rows = {row[0]: row for row in differ.rows}
    qa = read_summary(a)["load_distribution"]["Qmax_N"]
    qb = read_summary(b)["load_distribution"]["Qmax_N"]
    _, ta, tb, rel, within = rows["load_distribution.Qmax_N"]
    assert (ta, tb) == (qa, qb) and not within
    assert math.isclose(rel, abs(qa - qb) / max(abs(qa), abs(qb)), rel_tol=1e-12)
    assert bearingsim.compare(a, b, rtol=1.0).ok
    with pytest.raises(bearingsim.SceneError, match="--rtol"):
        bearingsim.compare(a, b, rtol=-1)
    with pytest.raises(bearingsim.SceneError, match="B = "):
        bearingsim.compare(a, scratch / "nowhere")


def test_load_follows_a_run_while_it_goes(scratch):
    """SWMR: frames read while the CLI still writes them, the same frames once it stopped."""
    scene, settings = CASES["dynamic"]
    folder = scratch / "live"
    p = subprocess.Popen([CLI, "run", SCENES / scene, "--quiet", "--out", folder,
                          *cli_settings({**settings, "time.duration": 1.0,
                                         "output.flush_frames": 1})])
    try:
        deadline, seen = time.monotonic() + 300, None
        while time.monotonic() < deadline and p.poll() is None:
            if (folder / "results.h5").exists():
                r = bearingsim.load(folder)
                step, t, xy = r.frames("balls/position")
                if len(step) >= 3:
                    seen = (r.status, step, t, xy)
                    break
            time.sleep(0.2)
        assert seen is not None, "no frames appeared while the run went"
        status, step, t, xy = seen
        assert status == "running" and r.summary is None
        assert len(step) == len(t) == len(xy)
    finally:
        p.send_signal(signal.SIGINT)
        p.wait(timeout=120)
    r = bearingsim.load(folder)
    assert r.status == "interrupted"
    step2, t2, xy2 = r.frames("balls/position")
    assert len(step2) >= len(step)
    np.testing.assert_array_equal(xy2[:len(step)], xy)


def test_version_is_the_cli_version():
    assert bearingsim.version() == cli("--version").stdout.strip()


def test_a_failed_run_raises_simulation_error_with_the_cli_line(scratch):
    """CVODE refuses tolerances below what doubles resolve: the run starts, then fails."""
    settings = {"rings.particles": 3000, "time.duration": 2e-5, "time.dt": 2e-8,
                "time.integrator": "cvode", "time.cvode_rtol": 1e-300, "time.cvode_atol": 1e-300}
    p = cli("run", "--quiet", "--out", scratch / "fail_cli", *cli_settings(settings), check=False)
    assert p.returncode == 3
    with pytest.raises(bearingsim.SimulationError) as e:
        bearingsim.run(None, set=settings, out=scratch / "fail_py")
    line = p.stderr.strip().splitlines()[-1][len("bearingsim: error: "):]
    assert str(e.value) == line.replace("fail_cli", "fail_py")  # it names the folder's run.log
    assert e.value.run.status == "failed" and "CVODE" in e.value.run.summary["error"]


def test_ctrl_c_stops_the_run_cleanly_and_raises_keyboard_interrupt(scratch):
    scene, settings = CASES["dynamic"]
    timer = threading.Timer(1.0, os.kill, (os.getpid(), signal.SIGINT))
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            bearingsim.run(SCENES / scene, set={**settings, "time.duration": 1.0},
                           out=scratch / "ctrl_c")
    finally:
        timer.cancel()
    r = bearingsim.load(scratch / "ctrl_c")
    assert r.status == "interrupted"
    step, t, xy = r.frames("balls/position")
    assert len(step) >= 1 and t[-1] < 1.0
