"""bearingsim from Python: run a scene, sweep keys, read run folders (docs/python.md).

    import bearingsim
    r = bearingsim.run("data/scenes/6208_rigid_static.toml", set={"load.Fr": -4000}, out="out/x")
    r.summary                      # summary.json as a dict
    t, R = r.series("resistance")  # numpy arrays of a /observables series
    step, t, xy = r.frames("balls/position")
    r = bearingsim.load("out/x")   # any run folder, also while its run goes
    s = bearingsim.sweep(scene, vary={"load.Fr": [-2000, -6000]}, out="out/sweep")
    bearingsim.keys()              # the scene keys with type, default, unit and meaning

`run`, `sweep` and `keys` call the same C++ entry points as the CLI's commands, so a run
from Python is a run of `bearingsim run`: the same folder, the same numbers, the same
one-line messages (SceneError for the CLI's exit-2 cases, SimulationError for a run that
failed). The reader (`load`, `Run`, `Sweep`) is pure Python on h5py.
"""

from __future__ import annotations

import json
import math
import os
from pathlib import Path

from .errors import BearingsimError, NotARunFolder, SceneError, SimulationError
from .reader import Run, Sweep, load

__all__ = ["run", "sweep", "load", "compare", "keys", "version", "Run", "Sweep", "Comparison",
           "MeasurementComparison",
           "BearingsimError",
           "SceneError", "SimulationError", "NotARunFolder"]

_module = None


def _compiled():
    """The C++ module, imported on first use: the reader works without it (the report
    imports the package from the source tree, where no module is built)."""
    global _module
    if _module is None:
        from . import _paths
        # Installed, the catalogue data is PREFIX/share/bearingsim/data: the CLI finds it
        # beside itself, but the module is loaded by python, so it is told here. The build
        # tree's module has the source tree's data/ compiled in.
        if _paths.DATA and Path(_paths.DATA, "bearings").is_dir():
            os.environ.setdefault("BEARINGSIM_DATA", _paths.DATA)
        from . import _bearingsim
        _module = _bearingsim
    return _module


def version() -> str:
    """What `bearingsim --version` prints: version, git commit, build type, compiler."""
    return _compiled().version_line()


def keys() -> dict[str, dict]:
    """Every scene key, in the table's order: {key: {type, default, default_phrase, unit,
    doc, choices}} (`bearingsim keys`, docs/keys.md). `default` is the TOML literal or a
    phrase for derived defaults ("catalogue"); `default_phrase` is the default as
    `bearingsim keys` prints it (with the paper's choice where scene.models changes it)."""
    return {row.pop("key"): row for row in _compiled().keys()}


def _literal(value) -> str:
    """A Python value as the TOML literal `--set KEY=VALUE` takes."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        if not math.isfinite(value):
            return ("inf" if value > 0 else "-inf") if math.isinf(value) else "nan"
        return repr(value)  # the shortest text that reads back the same
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(_literal(v) for v in value) + "]"
    if isinstance(value, str):
        return json.dumps(value)  # a TOML basic string
    if hasattr(value, "item"):  # a numpy scalar
        return _literal(value.item())
    raise SceneError(f"--set: cannot write a {type(value).__name__} as a scene value")


def _overrides(settings) -> list[str]:
    if settings is None:
        return []
    if isinstance(settings, dict):
        return [f"{k}={_literal(v)}" for k, v in settings.items()]
    return [str(s) for s in settings]  # already KEY=VALUE, as on the command line


def _progress_callback(progress):
    """progress=True: a tqdm bar when tqdm is installed, else the CLI's line on stderr."""
    if progress is True:
        try:
            from tqdm import tqdm
        except ImportError:
            return None, False
        bar = tqdm(total=100, unit="%", bar_format="{l_bar}{bar}| {elapsed}<{remaining}")

        def update(fraction):
            bar.update(round(100 * fraction) - bar.n)
        update.close = bar.close
        return update, True
    if progress in (None, False):
        return None, True
    if not callable(progress):
        raise TypeError("progress: a callable taking the fraction done, True or None")
    return progress, True


def run(scene: str | os.PathLike | None = None, set=None, out="out", *, overwrite=False,
        progress=None, netlists=None, allow_large_memory=False) -> Run:
    """Runs a scene as `bearingsim run SCENE --out OUT --set K=V ...` does; returns its Run.

    scene: a scene file, or None for the embedded default scene. set: {key: value} (or a
    list of "KEY=VALUE"). progress: a callable called with the fraction done (0..1) about
    every 0.1 s — an exception it raises stops the run and is raised here —, True for a
    progress bar (tqdm if installed, else the CLI's progress on stderr), None for none.
    Raises SceneError (bad input, nothing written), SimulationError (the run failed; its
    folder is kept: `error.run`), KeyboardInterrupt (Ctrl-C: the run stopped cleanly,
    status "interrupted")."""
    callback, quiet = _progress_callback(progress)
    try:
        outcome = _compiled().run(
            "" if scene is None else os.fspath(scene), _overrides(set), os.fspath(out),
            overwrite, quiet, callback, None if netlists is None else os.fspath(netlists),
            allow_large_memory)
    finally:
        if hasattr(callback, "close"):
            callback.close()
    summary = outcome.pop("summary_json")
    outcome["summary"] = json.loads(summary) if summary else None
    result = Run(out, outcome)
    if outcome["status"] == "failed":
        raise SimulationError(outcome["error"], result)
    if outcome["status"] == "interrupted":
        raise KeyboardInterrupt(f"the run was interrupted; what it wrote is in {out}")
    if callback is not None:
        callback(1.0)
    return result


def sweep(scene: str | os.PathLike | None, vary: dict, out="sweep", *, set=None,
          overwrite=False, quiet=True, jobs=1, progress=None) -> Sweep:
    """Runs a scene once per combination of the varied keys' values, as `bearingsim sweep`
    does: one run folder per case under OUT, and sweep.json / sweep.csv; returns its Sweep.

    vary: {key: [values]}. Every case's scene is checked before the first runs (SceneError).
    A case that fails does not stop the others: its row's status says so, and the Sweep's
    exit_code is the CLI's. jobs > 1 runs cases in parallel processes of the CLI.
    progress: as run's, with the fraction of the whole sweep done (at each case's end, and
    with jobs = 1 within each case about every 0.1 s); an exception it raises interrupts the
    running case, stops the sweep (the remaining cases are "not run") and is raised here."""
    variations = [f"{k}={','.join(_literal(v) for v in values)}" for k, values in vary.items()]
    callback, _ = _progress_callback(progress)
    try:
        code = _compiled().sweep("" if scene is None else os.fspath(scene), _overrides(set),
                                 variations, os.fspath(out), overwrite, quiet, int(jobs),
                                 _compiled_cli() if jobs > 1 else "", callback)
    finally:
        if hasattr(callback, "close"):
            callback.close()
    if callback is not None:
        callback(1.0)
    return Sweep(out, code)


class Comparison:
    """Two runs' summaries side by side (`bearingsim compare A B`): `rows` are (quantity,
    a, b, relative difference, within) for every number of either summary (None on the
    side without it), `beyond` counts those outside the tolerance, `ok` is beyond == 0,
    `table` (and str()) the CLI's table."""

    def __init__(self, result: dict):
        self.rows = [tuple(r) for r in result["rows"]]
        self.beyond = int(result["beyond"])
        self.ok = self.beyond == 0
        self.table = result["table"]

    def __bool__(self):
        return self.ok

    def __str__(self):
        return self.table

    def __repr__(self):
        return f"<Comparison: {len(self.rows)} numbers, {self.beyond} beyond the tolerance>"


class MeasurementComparison:
    """A measurement beside a run (`bearingsim compare DIR MEASURED.csv`, docs/measurements.md):
    `kind` ("time_series" or "spectrum"), `quantity` ("resistance" or "impedance"),
    `figures` (mean, RMS of the difference, relative errors... as in comparison.json),
    `lines` (time series: the strongest spectral lines of both), `series` (numpy arrays of
    both on the common grid: time_s or frequency_hz, simulated_ohm, measured_ohm, and the
    phases of a spectrum), `data` (all of comparison.json), `table` (and str()) what the CLI
    prints, `path` the JSON file written."""

    def __init__(self, data: dict, table: str, path: Path):
        import numpy as np
        self.data = data
        self.kind = data["kind"]
        self.quantity = data["quantity"]
        self.figures = data["figures"]
        self.lines = data.get("lines")
        self.series = {k: np.array([np.nan if v is None else v for v in vs], dtype=float)
                       for k, vs in data["series"].items()}
        self.table = table
        self.path = path

    def __str__(self):
        return self.table

    def __repr__(self):
        f = self.figures
        return (f"<MeasurementComparison {self.kind} of {self.quantity}: {f['points']} points, "
                f"RMS difference {f['rms_difference_ohm']:.4g} ohm>")


def compare(a, b, *, rtol: float = 1e-9, atol: float = 0.0, start: float | None = None,
            lines: int = 5, out=None):
    """Compares two results folders (or summary.json files) as `bearingsim compare A B
    --rtol R --atol T` does (a Comparison); a Run works too. With a measurement file (.csv)
    as b, as `bearingsim compare DIR MEASURED.csv [--from START] [--lines N] [--out OUT]`
    does: writes OUT (default DIR/comparison.json) and returns a MeasurementComparison.
    Raises SceneError for a folder without a summary, a bad tolerance or a bad measurement
    file (the CLI's exit 2)."""
    def path(x):
        return os.fspath(x.folder if isinstance(x, Run) else x)
    if os.fspath(b).lower().endswith(".csv"):
        text, table = _compiled().compare_measurement(
            path(a), os.fspath(b), "" if out is None else os.fspath(out),
            -1.0 if start is None else float(start), int(lines))
        written = Path(out) if out is not None else Path(path(a)) / "comparison.json"
        return MeasurementComparison(json.loads(text), table, written)
    return Comparison(_compiled().compare(path(a), path(b), float(rtol), float(atol)))


def _compiled_cli() -> str:
    _compiled()
    from . import _paths
    return _paths.CLI
