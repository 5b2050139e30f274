"""`bearingsim compare DIR MEASURED.csv` and `bearingsim.compare(dir, csv)`
(docs/measurements.md): measurements built here from the run's own series with a known scale
and offset, a pure sine and the run's own R–C spectrum must give exactly the errors and the
line that construction implies, computed here with NumPy from results.h5; bad files exit 2
with one line naming the file and the column, and write nothing."""

import cmath
import json
import math
import re

import h5py
import numpy as np
import pytest

import bearingsim
from conftest import SCENES, SOURCE, cli, cli_settings

SHORT = {"rings.particles": 3000, "time.dt": 2e-8, "shaft.ramp_start": 0.0001,
         "shaft.ramp": 0.0002}


@pytest.fixture(scope="module")
def dry(scratch):
    folder = scratch / "measured_dry"
    cli("run", SCENES / "6208_rigid_dynamic.toml", "--quiet", "--out", folder,
        *cli_settings({**SHORT, "time.duration": 0.004}))
    return folder


@pytest.fixture(scope="module")
def oiled(scratch):
    folder = scratch / "measured_oiled"
    cli("run", SCENES / "6208_lubricated.toml", "--quiet", "--out", folder,
        *cli_settings({**SHORT, "time.duration": 0.0012}))
    return folder


def series(folder, name, column=None):
    with h5py.File(folder / "results.h5", "r") as f:
        t, v = f[f"/observables/{name}/time"][:], f[f"/observables/{name}/value"][:]
    return t, (v if column is None else v[:, column])


def window(folder, t):
    """The run's samples compared by default: from the statistics window's start."""
    start = json.loads((folder / "summary.json").read_text())["electrical"]["statistics_from_s"]
    dt = (t[-1] - t[0]) / (len(t) - 1)
    return t >= start - 1e-9 * dt


def write_csv(path, header, rows, comments=("# made by the test",)):
    path.write_text("\n".join([*comments, header, *(",".join(repr(float(x)) for x in r)
                                                    for r in rows)]) + "\n")
    return path


def test_a_scaled_and_offset_copy_of_the_run_gives_exactly_its_mean_and_rms(dry, tmp_path):
    t, R = series(dry, "resistance")
    keep = np.isfinite(R)
    scale, offset = 1.07, 0.25
    csv = write_csv(tmp_path / "m.csv", "time_s,resistance_ohm",
                    zip(t[keep], scale * R[keep] + offset))
    p = cli("compare", dry, csv, "--out", tmp_path / "c.json")
    c = json.loads((tmp_path / "c.json").read_text())
    w = window(dry, t) & keep
    d = R[w] - (scale * R[w] + offset)
    f = c["figures"]
    assert f["points"] == w.sum() and f["left_out_open"] == 0
    assert f["mean_difference_ohm"] == pytest.approx(d.mean(), rel=1e-12)
    assert f["mean_difference_ohm"] == pytest.approx((1 - scale) * R[w].mean() - offset, rel=1e-12)
    assert f["rms_difference_ohm"] == pytest.approx(np.sqrt(np.mean(d ** 2)), rel=1e-12)
    assert f["mean_measured_ohm"] == pytest.approx(scale * R[w].mean() + offset, rel=1e-12)
    assert f["relative_rms_difference"] == pytest.approx(
        np.sqrt(np.mean(d ** 2)) / (scale * R[w].mean() + offset), rel=1e-12)
    assert f["max_relative_difference"] == pytest.approx(np.max(np.abs(d) / (scale * R[w] + offset)),
                                                         rel=1e-12)
    assert f["grid_rate_hz"] == pytest.approx(1 / ((t[-1] - t[0]) / (len(t) - 1)), rel=1e-9)
    # The printed table carries the same mean difference.
    assert f"{d.mean():.6g}" in p.stdout


def test_a_measurement_at_every_third_sample_is_compared_at_its_own_times(dry, tmp_path):
    t, R = series(dry, "resistance")
    keep = np.flatnonzero(np.isfinite(R))[1::3]
    csv = write_csv(tmp_path / "m3.csv", "time_s,resistance_ohm", zip(t[keep], R[keep] + 0.5))
    c = bearingsim.compare(dry, csv, out=tmp_path / "c3.json")
    f = c.figures
    # On its own times the measurement is the run + 0.5 exactly: no interpolation error.
    assert f["mean_difference_ohm"] == pytest.approx(-0.5, rel=1e-12)
    assert f["rms_difference_ohm"] == pytest.approx(0.5, rel=1e-12)
    assert f["max_abs_difference_ohm"] == pytest.approx(0.5, rel=1e-12)
    dt = (t[-1] - t[0]) / (len(t) - 1)
    assert f["grid_rate_hz"] == pytest.approx(1 / (3 * dt), rel=1e-9)
    assert np.all(np.isin(np.round(c.series["time_s"] / dt), np.round(t[keep] / dt)))


def test_a_pure_sine_gives_its_line(dry, tmp_path):
    t, R = series(dry, "resistance")
    grid = t[window(dry, t)]
    n = len(grid)
    rate = 1 / ((t[-1] - t[0]) / (len(t) - 1))
    f0, amplitude = 12 * rate / n, 0.3  # on a bin of the compared window
    csv = write_csv(tmp_path / "sine.csv", "time_s,resistance_ohm",
                    zip(grid, 3.0 + amplitude * np.sin(2 * np.pi * f0 * (grid - grid[0]))))
    c = bearingsim.compare(dry, csv, out=tmp_path / "sine.json", lines=3)
    lines = c.lines["measured"]
    assert c.lines["computed"] and 1 <= len(lines) <= 3
    assert lines[0]["frequency_hz"] == pytest.approx(f0, rel=1e-9)
    # A Hann window over n samples reads a bin-centred sine's amplitude to O(1/n^2).
    assert lines[0]["amplitude"] == pytest.approx(amplitude, rel=1e-4)
    assert all(line["amplitude"] < 1e-3 * amplitude for line in lines[1:])  # nothing else
    assert c.figures["mean_measured_ohm"] == pytest.approx(3.0, abs=1e-12)
    assert c.figures["std_measured_ohm"] == pytest.approx(amplitude / math.sqrt(2), rel=1e-9)
    # The run's own strongest line is the summary's (the same spectrum of the same window).
    summary = json.loads((dry / "summary.json").read_text())
    assert c.lines["simulated"][0]["frequency_hz"] == pytest.approx(
        summary["electrical"]["spectrum_peaks_hz"][0], rel=1e-9)


def test_an_impedance_series_and_the_python_result_are_the_cli_s(oiled, tmp_path):
    t, Z = series(oiled, "impedance", 0)
    keep = np.isfinite(Z)
    csv = write_csv(tmp_path / "z.csv", "time_s,impedance_ohm", zip(t[keep], 0.9 * Z[keep]))
    c = bearingsim.compare(oiled, csv)
    assert c.path == oiled / "comparison.json"
    written = json.loads(c.path.read_text())
    assert written["figures"] == c.figures and written["kind"] == "time_series"
    w = window(oiled, t) & keep
    assert c.figures["mean_difference_ohm"] == pytest.approx(0.1 * Z[w].mean(), rel=1e-12)
    assert c.figures["rms_relative_difference"] == pytest.approx(0.1 / 0.9, rel=1e-12)
    assert str(c) == cli("compare", oiled, csv).stdout


def test_a_spectrum_of_the_runs_parallel_rc_matches_it(oiled, tmp_path):
    e = json.loads((oiled / "summary.json").read_text())["electrical"]
    y0 = 1 / cmath.rect(e["impedance_ohm"], math.radians(e["phase_deg"]))
    G, C = y0.real, y0.imag / (2 * math.pi * e["measurement_frequency_hz"])
    freqs = np.geomspace(10, 1e5, 9)
    z = 1 / (G + 2j * np.pi * freqs * C)
    rows = zip(freqs, 1.25 * np.abs(z), np.degrees(np.angle(z)) + 2.0)
    csv = write_csv(tmp_path / "s.csv", "frequency_hz,impedance_ohm,phase_deg", rows)
    c = bearingsim.compare(oiled, csv, out=tmp_path / "s.json")
    assert c.kind == "spectrum" and c.figures["points"] == 9
    assert c.figures["max_relative_difference"] == pytest.approx(0.25 / 1.25, rel=1e-9)
    assert c.figures["rms_relative_difference"] == pytest.approx(0.25 / 1.25, rel=1e-9)
    assert c.figures["rms_phase_difference_deg"] == pytest.approx(2.0, rel=1e-9)
    assert np.allclose(c.series["simulated_ohm"], np.abs(z), rtol=1e-12)
    assert c.data["run_equivalent"]["capacitance_F"] == pytest.approx(C, rel=1e-12)
    # At the run's own measurement frequency the R–C is the run's |Z| exactly.
    one = write_csv(tmp_path / "f0.csv", "frequency_hz,impedance_ohm",
                    [(e["measurement_frequency_hz"], e["impedance_ohm"]),
                     (2 * e["measurement_frequency_hz"], e["impedance_ohm"])])
    c0 = bearingsim.compare(oiled, one, out=tmp_path / "f0.json")
    assert c0.series["simulated_ohm"][0] == pytest.approx(e["impedance_ohm"], rel=1e-12)


def test_the_shipped_examples_read_and_the_report_overlays_them(dry, oiled, tmp_path):
    examples = SOURCE / "data" / "measurements"
    c = bearingsim.compare(dry, examples / "6208_dynamic_resistance_synthetic.csv")
    assert c.kind == "time_series" and c.figures["points"] > 50
    s = bearingsim.compare(oiled, examples / "6208_lubricated_spectrum_synthetic.csv",
                           out=tmp_path / "s.json")
    assert s.kind == "spectrum" and s.figures["points"] == 13
    cli("report", dry, "--quiet")
    assert (dry / "figures" / "measured.png").stat().st_size > 0
    assert "Measurement beside the run" in (dry / "report.html").read_text(encoding="utf-8")


BAD = [
    ("no_header.csv", "# only a comment\n", "no header line"),
    ("neither.csv", "t,R\n0,1\n1,2\n", "neither time_s nor frequency_hz"),
    ("both_quantities.csv", "time_s,resistance_ohm,impedance_ohm\n0,1,1\n1,2,2\n",
     "one of resistance_ohm, impedance_ohm"),
    ("not_a_number.csv", "time_s,resistance_ohm\n0.001,1\n0.002,abc\n",
     "line 3, column resistance_ohm: 'abc' is not a number"),
    ("nan.csv", "time_s,resistance_ohm\n0.001,1\n0.002,nan\n",
     "line 3, column resistance_ohm: not a finite number"),
    ("backwards.csv", "time_s,resistance_ohm\n0.002,1\n0.001,2\n",
     "line 3, column time_s: must increase"),
    ("fields.csv", "time_s,resistance_ohm\n0.001,1,7\n", "line 2: 3 fields, the header has 2"),
    ("negative.csv", "time_s,resistance_ohm\n0.001,-1\n0.002,1\n", "column resistance_ohm: must be >= 0"),
    ("phase.csv", "frequency_hz,impedance_ohm,phase_deg\n10,1,-200\n20,1,0\n",
     "column phase_deg: must lie in [-180, 180]"),
    ("one_row.csv", "time_s,resistance_ohm\n0.001,1\n", "fewer than 2 rows"),
    ("late.csv", "time_s,resistance_ohm\n5,1\n6,2\n", "overlap fewer than 2"),
]


@pytest.mark.parametrize("name,text,message", BAD)
def test_a_bad_measurement_exits_2_with_one_line_naming_the_file(dry, tmp_path, name, text, message):
    csv = tmp_path / name
    csv.write_text(text)
    out = tmp_path / "never.json"
    p = cli("compare", dry, csv, "--out", out, check=False)
    assert p.returncode == 2, p.stderr
    lines = p.stderr.strip().splitlines()
    assert len(lines) == 1 and message in lines[0] and name in lines[0], p.stderr
    assert not out.exists() and p.stdout == ""
    with pytest.raises(bearingsim.SceneError, match=re.escape(message)):
        bearingsim.compare(dry, csv, out=out)


def test_what_the_run_lacks_exits_2_naming_the_folder(dry, tmp_path):
    cases = [("time_s,impedance_ohm\n0.001,1\n0.002,2\n", "no /observables/impedance"),
             ("frequency_hz,impedance_ohm\n10,1\n20,2\n", "needs a lubricated run")]
    for i, (text, message) in enumerate(cases):
        csv = tmp_path / f"dry{i}.csv"
        csv.write_text(text)
        p = cli("compare", dry, csv, "--out", tmp_path / "never.json", check=False)
        lines = p.stderr.strip().splitlines()
        assert p.returncode == 2 and len(lines) == 1 and "DIR" in lines[0] and message in lines[0]
    p = cli("compare", dry, tmp_path / "missing.csv", check=False)
    assert p.returncode == 2 and "missing.csv" in p.stderr and "no such file" in p.stderr
    p = cli("compare", dry, tmp_path / "dry0.csv", "--lines", "0", check=False)
    assert p.returncode == 2 and "--lines" in p.stderr
    p = cli("compare", dry, dry, "--lines", "3", check=False)
    assert p.returncode == 2 and "--lines" in p.stderr and "only with a measurement" in p.stderr
