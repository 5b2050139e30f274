#!/usr/bin/env python3
"""bearingsim report DIR: the paper's figures and a self-contained HTML report.

DIR is the output folder of `bearingsim run` (summary.json, results.h5, scene.toml) or of
`bearingsim sweep` (sweep.json and one run folder per combination). The report goes to
DIR/report.html, the figures to DIR/figures/ (PNG and SVG each); the HTML embeds every PNG
as a base64 data URI, so it opens offline and can be mailed on its own. For a sweep, each
run folder gets its own report too, and DIR/report.html compares the runs.

Only the documented output is read (docs/output.md): the HDF5 layout, the summary.json
keys, the scene as it ran. A figure whose data is not in the folder is left out and the
report says why; a von Mises stress map is drawn only when /particles/NAME/von_mises exists
(elastic rings; the rigid-ring runs do not write one).

Exit codes: 0 report written; 1 report written, but a figure failed (a warning on stderr
names it); 2 DIR is not a bearingsim output folder (one line on stderr); 3 numpy,
matplotlib or h5py is missing; 130 interrupted.
"""

from __future__ import annotations

import argparse
import base64
import datetime
import html
import json
import logging
import math
import os
import sys
import tempfile
import time
import tomllib
import traceback
import warnings
from pathlib import Path

SCRIPT = Path(__file__).resolve()
EXIT_OK, EXIT_FIGURE_FAILED, EXIT_BAD_INPUT, EXIT_NO_MODULES, EXIT_INTERRUPTED = 0, 1, 2, 3, 130
PROG = "bearingsim report"
DEBIAN_PYTHON = "/usr/bin/python3"

np = h5py = plt = None  # imported by import_plotting()
reader = None  # the Python package's reader (python/bearingsim/reader.py), likewise


def data_dir() -> Path:
    """The catalogue (data/bearings, data/scenes): $BEARINGSIM_DATA, else next to the script."""
    env = os.environ.get("BEARINGSIM_DATA")
    return Path(env) if env else SCRIPT.parent.parent.parent / "data"


def import_plotting() -> None:
    """Imports numpy, h5py and matplotlib (Agg). When the python3 found first on PATH lacks
    them (a pyenv or venv interpreter), runs this script again under Debian's python3, which
    scripts/install-deps.sh provides them for."""
    global np, h5py, plt
    config = os.environ.get("MPLCONFIGDIR") or os.path.join(
        os.environ.get("XDG_CONFIG_HOME") or os.path.expanduser("~/.config"), "matplotlib")
    if not _writable(config):  # else matplotlib warns that it made a temporary one
        config = os.path.join(tempfile.gettempdir(), f"bearingsim-matplotlib-{os.getuid()}")
        os.makedirs(config, exist_ok=True)
        os.environ["MPLCONFIGDIR"] = config
    # Building the font cache (once per config folder) is logged as a warning; it is not one.
    logging.getLogger("matplotlib.font_manager").setLevel(logging.ERROR)
    try:
        import numpy
        import h5py as h5
        import matplotlib
        import_reader()
    except ImportError as e:
        if (os.environ.get("BEARINGSIM_REPORT_REEXEC") != "1" and os.path.exists(DEBIAN_PYTHON)
                and os.path.realpath(sys.executable) != os.path.realpath(DEBIAN_PYTHON)):
            os.environ["BEARINGSIM_REPORT_REEXEC"] = "1"
            os.execv(DEBIAN_PYTHON, [DEBIAN_PYTHON, str(SCRIPT), *sys.argv[1:]])
        print(f"{PROG}: Python module {e.name} is missing for {sys.executable} (Debian: "
              "apt-get install python3-numpy python3-h5py python3-matplotlib, or "
              "bash scripts/install-deps.sh)", file=sys.stderr)
        sys.exit(EXIT_NO_MODULES)
    matplotlib.use("Agg")
    import matplotlib.pyplot as pyplot
    np, h5py, plt = numpy, h5, pyplot
    plt.rcParams.update({
        "font.size": 10, "axes.titlesize": 11, "axes.labelsize": 10, "legend.fontsize": 8.5,
        "axes.grid": True, "grid.alpha": 0.3, "grid.linewidth": 0.6,
        "savefig.dpi": 150, "figure.dpi": 100, "svg.fonttype": "none",
    })


def import_reader() -> None:
    """The bearingsim package's reader: the package on sys.path (PYTHONPATH=build/python),
    else the source tree's python/ beside this script (apps/report/), else the package
    installed under the same prefix (PREFIX/share/bearingsim/report/)."""
    global reader
    root = SCRIPT.parent.parent.parent
    candidates = [None, root / "python",
                  *sorted(root.parent.glob("lib*/python3*/*-packages"))]
    for path in candidates:
        if path is not None and (path / "bearingsim" / "reader.py").exists():
            sys.path.insert(0, str(path))
        try:
            from bearingsim import reader as package_reader
        except ImportError:
            continue
        reader = package_reader
        return
    raise ImportError("the bearingsim package's reader (python/bearingsim/reader.py) is "
                      "missing", name="bearingsim")


def _writable(path: str) -> bool:
    p = Path(path)
    while not p.exists():
        if p.parent == p:
            return False
        p = p.parent
    return os.access(p, os.W_OK)


class BadInput(Exception):
    pass


# ---------------------------------------------------------------------------------------
# Formatting


_PREFIXES = [(1e9, "G"), (1e6, "M"), (1e3, "k"), (1.0, ""), (1e-3, "m"), (1e-6, "µ"), (1e-9, "n"),
             (1e-12, "p")]


def si(value, unit: str, digits: int = 4) -> str:
    """6000 N -> '6 kN', 2e-8 s -> '20 ns', with `digits` significant digits."""
    if value is None:
        return "–"
    try:
        v = float(value)
    except (TypeError, ValueError):
        return str(value)
    if math.isnan(v):
        return "–"
    if math.isinf(v):
        return ("∞" if v > 0 else "−∞") + (f" {unit}" if unit else "")
    if v == 0:
        return f"0 {unit}".strip()
    scale, prefix = 1.0, ""
    if unit not in ("rad/s", "rad", "deg", "°", "", "%"):
        for s, p in _PREFIXES:
            if abs(v) >= s * 0.9999:
                scale, prefix = s, p
                break
        else:
            scale, prefix = _PREFIXES[-1]
    text = f"{v / scale:.{digits}g}"
    if "e" in text:
        text = f"{v / scale:.{digits - 1}e}"
    text = text.replace("-", "−")
    sep = "" if unit in ("°", "%") else " "
    return f"{text}{sep}{prefix}{unit}".rstrip()


def num(value, digits: int = 4) -> str:
    if value is None:
        return "–"
    if isinstance(value, bool):
        return "yes" if value else "no"
    if isinstance(value, int):
        return f"{value:,}".replace("-", "−")
    try:
        v = float(value)
    except (TypeError, ValueError):
        return str(value)
    if math.isinf(v):
        return "∞"
    return f"{v:.{digits}g}".replace("-", "−")


_SUPERSCRIPT = str.maketrans("-0123456789", "⁻⁰¹²³⁴⁵⁶⁷⁸⁹")


def big(value, digits: int = 3) -> str:
    """1.69e9 -> '1.69×10⁹'; plain below a million."""
    if value is None:
        return "–"
    v = float(value)
    if abs(v) < 1e6:
        return f"{v:,.0f}"
    e = int(math.floor(math.log10(abs(v))))
    return f"{v / 10 ** e:.{digits}g}×10" + str(e).translate(_SUPERSCRIPT)


def key_units() -> dict:
    """Scene key -> unit, from docs/keys.md (generated from the code's key table)."""
    units = {}
    candidates = [data_dir().parent / "docs" / "keys.md",          # the source tree
                  SCRIPT.parent.parent.parent / "docs" / "keys.md",
                  SCRIPT.parent.parent / "docs" / "keys.md"]          # installed: share/bearingsim
    for path in candidates:
        try:
            text = path.read_text(encoding="utf-8")
        except OSError:
            continue
        for line in text.splitlines():
            cells = [c.strip() for c in line.strip().strip("|").split("|")]
            if len(cells) >= 5 and cells[0].startswith("`") and cells[0].endswith("`"):
                units[cells[0].strip("`")] = "" if cells[3] == "-" else cells[3]
        break
    return units


# ---------------------------------------------------------------------------------------
# A run's output folder


def open_results(path: Path, notes: list):
    """results.h5 as a finished file, else as one still streaming (SWMR) or whose writer died
    while streaming: its superblock then says "open for SWMR writing", and only an SWMR
    reader opens it (docs/output.md)."""
    try:
        return reader.open_results(path)
    except OSError as e:
        notes.append(f"results.h5 could not be opened ({e}).")
        return None


class Run:
    """A run folder: summary.json, scene.toml and results.h5, each possibly missing."""

    def __init__(self, folder: Path):
        self.dir = folder
        self.notes: list[str] = []  # what the report says about missing or partial output
        self.summary: dict | None = None
        path = folder / "summary.json"
        if path.exists():
            try:
                self.summary = json.loads(path.read_text(encoding="utf-8"))
            except (OSError, ValueError) as e:
                self.notes.append(f"summary.json could not be read ({e}).")
        else:
            self.notes.append("There is no summary.json: the run was killed before it could "
                              "write it, or is still running. The figures show the frames "
                              "results.h5 holds.")
        self.scene_text = ""
        self.scene: dict = {}
        path = folder / "scene.toml"
        if path.exists():
            self.scene_text = path.read_text(encoding="utf-8", errors="replace")
            try:
                self.scene = tomllib.loads(self.scene_text)
            except tomllib.TOMLDecodeError as e:
                self.notes.append(f"scene.toml could not be parsed ({e}).")
        self.h5 = None
        self.h5_unreadable = False
        path = folder / "results.h5"
        if path.exists():
            self.h5 = open_results(path, self.notes)
            # A results.h5 that does not open (truncated, not HDF5): its figures are missing.
            self.h5_unreadable = self.h5 is None
        else:
            self.notes.append("There is no results.h5.")
        if self.summary is None and self.h5 is None:
            raise BadInput(f"{folder}: not a bearingsim run folder (no readable summary.json "
                           "or results.h5)")
        if not self.scene_text and self.h5 is not None and "scene" in self.h5.attrs:
            self.scene_text = _text(self.h5.attrs["scene"])
            try:
                self.scene = tomllib.loads(self.scene_text)
            except tomllib.TOMLDecodeError:
                pass

    # --- summary and scene values

    def s(self, path: str, default=None):
        """A summary value by its dotted path ('theory.Qmax_N')."""
        node = self.summary
        for part in path.split("."):
            if not isinstance(node, dict) or part not in node:
                return default
            node = node[part]
        return default if node is None else node

    def key(self, dotted: str, default=None):
        """A scene value by its key ('load.Fr')."""
        node = self.scene
        for part in dotted.split("."):
            if not isinstance(node, dict) or part not in node:
                return default
            node = node[part]
        return node

    @property
    def status(self) -> str:
        if self.summary is not None and self.summary.get("status"):
            return str(self.summary["status"])
        if self.h5 is not None and "status" in self.h5.attrs:
            st = _text(self.h5.attrs["status"])
            return "incomplete" if st == "running" else st
        return "unknown"

    @property
    def complete(self) -> bool:
        return self.status == "complete"

    @property
    def name(self) -> str:
        return str(self.s("scene.name") or self.key("scene.name") or self.dir.name)

    @property
    def omega(self) -> float:
        return float(self.key("shaft.speed", 0.0) or 0.0)

    @property
    def Fr(self) -> float | None:
        v = self.key("load.Fr")
        return None if v is None else float(v)

    @property
    def dynamic(self) -> bool:
        return abs(self.omega) > 0.0

    # --- HDF5

    def has(self, path: str) -> bool:
        return self.h5 is not None and path in self.h5

    def array(self, path: str):
        if not self.has(path):
            return None
        return np.asarray(self.h5[path][()])

    def series(self, path: str):
        """A time series group -> (time [s], value), or None."""
        if not (self.has(path + "/time") and self.has(path + "/value")):
            return None
        t = np.asarray(self.h5[path + "/time"][()], dtype=float)
        v = np.asarray(self.h5[path + "/value"][()])
        n = min(len(t), len(v))
        return t[:n], v[:n]

    def attr(self, path: str, name: str, default=None):
        if not self.has(path) or name not in self.h5[path].attrs:
            return default
        return _text(self.h5[path].attrs[name])

    def frame_count(self) -> int:
        """Frames every frame series holds (an interrupted run's series may differ by one)."""
        counts = []
        for p in ("/particles/balls/position", "/observables/ball_load", "/observables/ball_psi",
                  "/observables/shaft", "/particles/cage/angle"):
            if self.has(p + "/value") and self.has(p + "/time"):
                counts.append(min(len(self.h5[p + "/value"]), len(self.h5[p + "/time"])))
        return min(counts) if counts else 0

    def frame_time(self, k: int) -> float:
        return float(self.h5["/particles/balls/position/time"][k])

    # --- geometry

    def geometry(self) -> dict:
        """The bearing's dimensions [m]: scene.toml's [bearing] over the catalogue file it
        names; what neither gives is derived from the ring particles."""
        g: dict = {}
        name = self.key("bearing.name") or self.s("scene.bearing")
        sources = {}
        if name:
            path = data_dir() / "bearings" / f"{name}.toml"
            try:
                for k, v in tomllib.loads(path.read_text(encoding="utf-8")).items():
                    if isinstance(v, (int, float)) and not isinstance(v, bool):
                        g[k] = float(v)
                        sources[k] = f"catalogue {path.name}"
            except (OSError, tomllib.TOMLDecodeError):
                pass
        for k, v in (self.scene.get("bearing") or {}).items():
            if isinstance(v, (int, float)) and not isinstance(v, bool):
                g[k] = float(v)
                sources[k] = "scene"
        g.setdefault("clearance", 0.0)
        outer = self.array("/particles/outer_ring/position")
        inner = self.array("/particles/inner_ring/position")
        if "inner_race_radius" not in g and inner is not None and len(inner):
            r = self.array("/particles/inner_ring/radius")
            g["inner_race_radius"] = float(np.max(np.hypot(inner[:, 0], inner[:, 1]) + r))
            sources["inner_race_radius"] = "ring particles"
        if "outer_race_radius" not in g and outer is not None and len(outer):
            r = self.array("/particles/outer_ring/radius")
            g["outer_race_radius"] = float(np.min(np.hypot(outer[:, 0], outer[:, 1]) - r)) \
                - g["clearance"] / 2
            sources["outer_race_radius"] = "ring particles"
        if "ball_radius" not in g and "inner_race_radius" in g and "outer_race_radius" in g:
            g["ball_radius"] = 0.5 * (g["outer_race_radius"] - g["inner_race_radius"])
            sources["ball_radius"] = "race radii"
        if "inner_race_radius" in g and "outer_race_radius" in g:
            g["pitch_radius"] = 0.5 * (g["inner_race_radius"] + g["outer_race_radius"]
                                       + g["clearance"] / 2)
        g["sources"] = sources
        return g

    def describe(self, skip: tuple = ()) -> str:
        """What ran, for captions: scene name, Fr, ω, dt, particles."""
        parts = []
        bearing = self.key("bearing.name") or self.s("scene.bearing")
        mode = self.key("rings.mode") or self.s("scene.rings")
        head = f"“{self.name}”"
        extra = ", ".join(x for x in (str(bearing) if bearing else "",
                                      f"{mode} rings" if mode else "") if x)
        if extra:
            head += f" ({extra})"
        if "load.Fr" not in skip and self.Fr is not None:
            parts.append(f"Fr = {si(self.Fr, 'N')}")
        if "shaft.speed" not in skip:
            parts.append(f"ω = {num(self.omega)} rad/s")
        dt = self.key("time.dt", self.s("time.dt_s"))
        if "time.dt" not in skip and dt is not None:
            parts.append(f"Δt = {si(dt, 's')}")
        particles = self.s("elements.ring_particles", self.key("rings.particles"))
        if "rings.particles" not in skip and particles is not None:
            parts.append(f"{int(particles):,} ring particles")
        text = head + (": " + ", ".join(parts) if parts else "")
        if not self.complete:
            simulated = self.s("time.simulated_s")
            text += f"; run {self.status}" + (
                f" at t = {si(simulated, 's')}" if simulated is not None else "")
        return text + "."


def _text(v) -> str:
    return reader.text(v)


# ---------------------------------------------------------------------------------------
# Figures


class Figures:
    """Saves figures as PNG + SVG into a folder and keeps them (with captions) in order."""

    def __init__(self, folder: Path, log=None):
        self.folder = folder
        self.log = log or (lambda msg: None)
        self.items: list[dict] = []  # {name, title, caption, png, svg}
        self.skipped: list[str] = []
        self.failed: list[str] = []
        folder.mkdir(parents=True, exist_ok=True)

    def save(self, fig, name: str, title: str, caption: str) -> None:
        png, svg = self.folder / f"{name}.png", self.folder / f"{name}.svg"
        fig.savefig(png, dpi=150)
        fig.set_layout_engine("none")  # the layout is made: the SVG keeps it, twice as fast
        fig.savefig(svg)
        plt.close(fig)
        self.log(f"wrote {svg.with_suffix('.{png,svg}')}")
        self.items.append({"name": name, "title": title, "caption": caption, "png": png,
                           "svg": svg})


def _theory_curve(psi_deg, Qmax, eps, N):
    psi = np.radians(psi_deg)
    base = 1.0 - (1.0 - np.cos(psi)) / (2.0 * eps)
    return Qmax * np.clip(base, 0.0, None) ** N


def _legend_below(ax, ncol: int = 2) -> None:
    """The legend under the axes (constrained layout makes room), clear of the data."""
    handles, labels = ax.get_legend_handles_labels()
    if handles:
        ax.legend(handles, labels, loc="upper center", bbox_to_anchor=(0.5, -0.14),
                  ncol=min(ncol, len(handles)), frameon=False)


def _psi_axis(ax):
    ax.set_xlim(-180, 180)
    ax.set_xticks(np.arange(-180, 181, 45))
    ax.set_xlabel("ψ, angle from the load direction [°]")


def load_distribution_final(run: Run):
    """(psi [deg], Q [N], t [s]) at the end, sorted by psi: the summary, else the last frame."""
    ld = run.s("load_distribution")
    if ld and ld.get("psi_deg") and ld.get("Q_N"):
        return np.asarray(ld["psi_deg"], float), np.asarray(ld["Q_N"], float), ld.get("t_s")
    n = run.frame_count()
    if n and run.has("/observables/ball_psi/value") and run.has("/observables/ball_load/value"):
        psi = np.degrees(np.asarray(run.h5["/observables/ball_psi/value"][n - 1], float))
        Q = np.asarray(run.h5["/observables/ball_load/value"][n - 1], float)
        order = np.argsort(psi)
        return psi[order], Q[order], float(run.h5["/observables/ball_psi/time"][n - 1])
    return None


def theory_laws(run: Run):
    """The theory curves the summary gives: [(label, Qmax, eps, N, style)]."""
    laws = []
    th = run.s("theory")
    if th and th.get("Qmax_N") is not None and th.get("epsilon") is not None:
        laws.append((f"rigid-ring theory (N = {num(th.get('N', 1.0), 3)}, ε = "
                     f"{num(th['epsilon'], 3)}): Qmax = {num(th['Qmax_N'])} N",
                     th["Qmax_N"], th["epsilon"], th.get("N", 1.0), dict(color="0.25", ls="-")))
    te = run.s("theory_effective_law")
    if te and te.get("Qmax_N") is not None:
        eps = te.get("epsilon", th.get("epsilon") if th else 0.5)
        laws.append((f"theory, measured ball law (N = {num(te.get('N'), 3)}): Qmax = "
                     f"{num(te['Qmax_N'])} N", te["Qmax_N"], eps, te.get("N", 1.0),
                     dict(color="tab:green", ls="--")))
    return laws


def fig_load_distribution(run: Run, figs: Figures):
    final = load_distribution_final(run)
    if final is None:
        figs.skipped.append("Load distribution: no ball loads in summary.json or results.h5.")
        return
    psi, Q, t = final
    fig, ax = plt.subplots(figsize=(7.5, 5.0), layout="constrained")
    grid = np.linspace(-180, 180, 721)
    laws = theory_laws(run)
    for label, Qmax, eps, N, style in laws:
        ax.plot(grid, _theory_curve(grid, Qmax, eps, N), lw=1.6, label=label, **style)
    ax.plot(psi, Q, "o", ms=7, color="tab:red", mec="k", mew=0.6, zorder=5,
            label="DEM, each ball (outer race)")
    inner = _inner_loads_at(run, t)
    if inner is not None:
        ax.plot(inner[0], inner[1], "D", ms=4.5, mfc="none", mec="tab:blue", mew=1.0, zorder=6,
                label="DEM, each ball (inner race)")
    _psi_axis(ax)
    ax.set_ylabel("ball load Q [N]")
    top = max([float(np.max(Q)) if len(Q) else 0.0] + [l[1] for l in laws])
    ax.set_ylim(0, 1.18 * top if top > 0 else 1.0)
    when = f" at t = {si(t, 's')}" if t is not None else ""
    ax.set_title(f"Radial load distribution Q(ψ){when}")
    _legend_below(ax)
    th = run.s("theory") or {}
    ld = run.s("load_distribution") or {}
    facts = []
    if ld.get("Qmax_N") is not None:
        facts.append(f"DEM Qmax = {num(ld['Qmax_N'])} N at ψ = {num(ld.get('psi_at_Qmax_deg'), 3)}°"
                     f" with {ld.get('loaded_balls', '?')} loaded balls")
    if th.get("Qmax_N") is not None:
        facts.append(f"the discrete rigid-ring theory for the same ball positions gives "
                     f"{num(th['Qmax_N'])} N with {th.get('loaded_balls', '?')} loaded balls "
                     f"(continuous theory Fr/(Z·Jr(ε)) = {num(th.get('continuous_Qmax_N'))} N)")
    te = run.s("theory_effective_law")
    if te and te.get("Qmax_N") is not None:
        facts.append(f"with the ball–race law measured on the packings (Q = K·δ^N, N = "
                     f"{num(te.get('N'), 3)}, fit from {te.get('points', '?')} points) it gives "
                     f"{num(te['Qmax_N'])} N")
    caption = (f"Load Q of each ball against its angle ψ from the load direction{when} "
               f"(points), and the rigid-ring theory Q(ψ) = Qmax·(1 − (1 − cos ψ)/(2ε))^N "
               f"(lines; the paper's Fig. 4b). " + ("; ".join(facts) + ". " if facts else "")
               + run.describe())
    if not laws:
        caption += " The summary holds no theory (the run did not finish)."
    figs.save(fig, "load_distribution", "Load distribution", caption)


def _inner_loads_at(run: Run, t):
    """The inner-race loads of the frame at time t (the summary's instant), sorted by ψ."""
    s_in, s_psi = run.series("/observables/ball_load_inner"), run.series("/observables/ball_psi")
    if s_in is None or s_psi is None or t is None or not len(s_in[0]):
        return None
    k = int(np.argmin(np.abs(s_in[0] - t)))
    dt = float(run.key("time.dt", 0.0) or 0.0)
    if abs(s_in[0][k] - t) > max(2 * dt, 1e-12) or k >= len(s_psi[1]):
        return None
    psi = np.degrees(np.asarray(s_psi[1][k], float))
    Q = np.asarray(s_in[1][k], float)
    order = np.argsort(psi)
    return psi[order], Q[order]


def fig_load_distribution_time(run: Run, figs: Figures):
    """Q(ψ) at several instants (the paper's Fig. 5): the summary's snapshots and the end,
    and frames of results.h5 from the second half of the run when those are fewer than 3."""
    instants = []
    snapshots = run.s("load_distribution_snapshots", []) or []
    if not run.dynamic and not snapshots:
        return  # a static run: Fig. 4b is the one distribution
    for snap in snapshots:
        if snap.get("psi_deg") and snap.get("Q_N"):
            instants.append((float(snap.get("t_s", float("nan"))),
                             np.asarray(snap["psi_deg"], float), np.asarray(snap["Q_N"], float)))
    final = load_distribution_final(run)
    if final is not None and final[2] is not None and not any(
            abs(float(final[2]) - t0) < 0.25 * _frame_interval(run) for t0, _, _ in instants):
        instants.append((float(final[2]), final[0], final[1]))
    n = run.frame_count()
    if run.dynamic and len(instants) < 3 and n >= 3:
        t_frames = np.asarray(run.h5["/observables/ball_psi/time"][:n], float)
        ks = np.unique(np.linspace(n // 2, n - 1, 4).round().astype(int))
        for k in ks:
            if len(instants) >= 4:
                break
            if any(abs(t_frames[k] - t0) < 0.25 * _frame_interval(run) for t0, _, _ in instants):
                continue
            psi = np.degrees(np.asarray(run.h5["/observables/ball_psi/value"][k], float))
            Q = np.asarray(run.h5["/observables/ball_load/value"][k], float)
            order = np.argsort(psi)
            instants.append((float(t_frames[k]), psi[order], Q[order]))
    instants.sort(key=lambda x: x[0])
    if len(instants) < 2:
        figs.skipped.append("Load distribution over time: fewer than two instants recorded.")
        return
    fig, ax = plt.subplots(figsize=(7.5, 5.0), layout="constrained")
    grid = np.linspace(-180, 180, 721)
    laws = theory_laws(run)
    if laws:
        label, Qmax, eps, N, _ = laws[0]
        ax.plot(grid, _theory_curve(grid, Qmax, eps, N), color="0.55", lw=1.3, ls="--",
                label="rigid-ring theory, ball positions at the end")
    colors = plt.cm.viridis(np.linspace(0.0, 0.85, len(instants)))
    markers = "osD^vP*X"
    for i, ((t, psi, Q), c) in enumerate(zip(instants, colors)):
        ax.plot(psi, Q, "-", marker=markers[i % len(markers)], color=c, ms=5.5, lw=1.0,
                label=f"DEM, t = {si(t, 's')}")
    _psi_axis(ax)
    ax.set_ylabel("ball load Q [N]")
    top = max(float(np.max(Q)) for _, _, Q in instants)
    ax.set_ylim(0, 1.18 * top if top > 0 else 1.0)
    ax.set_title("Load distribution at several instants")
    _legend_below(ax, 3)
    qmax = ", ".join(f"{num(float(np.max(Q)))} N" for _, _, Q in instants)
    why = ("the paper's Fig. 5: the distribution changes in time at constant load and speed, "
           "as the balls roll over the packings' micro-contacts" if run.dynamic else
           "the shaft does not turn: the instants show the bearing settling")
    caption = (f"Ball loads Q(ψ) at {len(instants)} instants ({why}); Qmax = {qmax}. "
               + run.describe())
    figs.save(fig, "load_distribution_time", "Load distribution over time", caption)


def _frame_interval(run: Run) -> float:
    return float(run.s("output.frame_interval_s", run.key("output.interval", 1e-4)) or 1e-4)


def fig_history(run: Run, figs: Figures):
    """Qmax(t), the shaft's deflection and the speeds, from the frames."""
    n = run.frame_count()
    load = run.series("/observables/ball_load")
    shaft = run.series("/observables/shaft")
    if n < 3 or load is None or shaft is None:
        figs.skipped.append("Time histories: fewer than three frames.")
        return
    t = load[0][:n] * 1e3
    panels = 3 if run.dynamic else 2
    fig, axes = plt.subplots(panels, 1, figsize=(7.5, 2.3 * panels + 0.6), sharex=True,
                             layout="constrained")
    ax = axes[0]
    Q = np.asarray(load[1][:n], float)
    ax.plot(t, Q.max(axis=1), "-", color="tab:red", lw=1.3, label="DEM, most loaded ball")
    th = run.s("theory.Qmax_N")
    if th is not None:
        ax.axhline(th, color="0.3", ls="--", lw=1.0, label=f"rigid-ring theory at the end: {num(th)} N")
    ax.set_ylabel("Qmax [N]")
    ax.legend(loc="best")
    ax = axes[1]
    sv = np.asarray(shaft[1][:n], float)
    ax.plot(t, sv[:, 5] * 1e6, color="tab:blue", lw=1.3, label="DEM, shaft deflection along the load")
    d = run.s("theory.radial_deflection_m")
    if d is not None:
        ax.axhline(d * 1e6, color="0.3", ls="--", lw=1.0,
                   label=f"rigid-ring theory: {num(d * 1e6, 3)} µm")
    ax.set_ylabel("deflection [µm]")
    ax.legend(loc="best")
    if run.dynamic:
        ax = axes[2]
        ax.plot(t, sv[:, 3], color="0.2", lw=1.3, label="shaft ω")
        cage = run.series("/observables/cage_speed")
        if cage is not None:
            ax.plot(t, np.asarray(cage[1][:n], float), color="tab:orange", lw=1.3,
                    label="cage, DEM (mean of the elements)")
        ratio = run.s("kinematics.cage_theory_rad_s")
        if ratio is not None and run.omega:
            ax.plot(t, sv[:, 3] * ratio / run.omega, color="tab:orange", ls="--", lw=1.0,
                    label="cage, theory ω/2·(1 − r_b/R_pitch)")
        ax.set_ylabel("angular speed [rad/s]")
        ax.legend(loc="best")
    axes[-1].set_xlabel("time t [ms]")
    axes[0].set_title("Time histories")
    caption = ("Largest ball load, shaft deflection along the load"
               + (", and shaft and cage speeds" if run.dynamic else "")
               + f" at each of the {n} frames of results.h5, against the rigid-ring theory "
               "(dashed). " + run.describe())
    figs.save(fig, "history", "Time histories", caption)


def _circles(ax, xy, r, **kw):
    """Circles of radii r [data units] at xy: one EllipseCollection, fast for ~10^4."""
    from matplotlib.collections import EllipseCollection
    d = 2.0 * np.broadcast_to(np.asarray(r, float), (len(xy),))
    col = EllipseCollection(d, d, np.zeros(len(xy)), units="xy", offsets=xy,
                            offset_transform=ax.transData, **kw)
    ax.add_collection(col)
    return col


def _last_frame_state(run: Run):
    """Everything the model figure draws, at the last frame (None when not recorded)."""
    n = run.frame_count()
    outer = run.array("/particles/outer_ring/position")
    inner = run.array("/particles/inner_ring/position")
    if n == 0 or outer is None or inner is None:
        return None
    k = n - 1
    st = {"k": k, "t": run.frame_time(k)}
    st["outer_xy"] = np.asarray(outer, float)
    st["outer_r"] = np.asarray(run.array("/particles/outer_ring/radius"), float)
    shaft = np.asarray(run.h5["/observables/shaft/value"][k], float)
    st["shaft"] = shaft
    c, s = math.cos(shaft[2]), math.sin(shaft[2])
    st["inner_xy"] = shaft[:2] + np.asarray(inner, float) @ np.array([[c, s], [-s, c]])
    st["inner_r"] = np.asarray(run.array("/particles/inner_ring/radius"), float)
    st["balls"] = np.asarray(run.h5["/particles/balls/position/value"][k], float)
    st["cage"] = (np.asarray(run.h5["/particles/cage/angle/value"][k], float)
                  if run.has("/particles/cage/angle/value") else None)
    st["ball_load"] = (np.asarray(run.h5["/observables/ball_load/value"][k], float)
                       if run.has("/observables/ball_load/value") else None)
    st["contacts"] = None
    rows = run.series("/observables/micro_contacts/frame_rows")
    if rows is not None and len(rows[0]):
        j = int(np.argmin(np.abs(rows[0] - st["t"])))
        o, cnt = (int(v) for v in rows[1][j])
        mc = "/observables/micro_contacts/"
        if all(run.has(mc + c) for c in ("ball", "race", "particle", "normal_force", "x", "y")):
            sl = slice(o, o + cnt)
            st["contacts"] = {c: np.asarray(run.h5[mc + c][sl]) for c in
                              ("ball", "race", "particle", "normal_force", "x", "y")}
            st["contacts_t"] = float(rows[0][j])
    return st


OUTER_COLOR, INNER_COLOR = "#aab3c0", "#c8bda6"
OUTER_LINE, INNER_LINE = "#c0392b", "#1f5fa8"


def _draw_model(a, st: dict, g: dict, window, detail: bool, lw_of) -> None:
    """Ring particles, balls, cage and contact forces into axes a [mm]; window = (cx, cy,
    half) draws only what is near it, with particle outlines and the touched particles
    shaded (detail)."""
    from matplotlib.collections import LineCollection
    from matplotlib.patches import Circle
    mm = 1e3
    rb, rc, pitch = g.get("ball_radius"), g.get("cage_radius"), g.get("pitch_radius")
    contacts = st["contacts"]
    balls = st["balls"] * mm

    def near(xy, r):
        if window is None:
            return np.ones(len(xy), bool)
        cx, cy, half = window
        return (np.abs(xy[:, 0] - cx) < half + r) & (np.abs(xy[:, 1] - cy) < half + r)

    for race, xy, r, color in ((0, st["outer_xy"] * mm, st["outer_r"] * mm, OUTER_COLOR),
                               (1, st["inner_xy"] * mm, st["inner_r"] * mm, INNER_COLOR)):
        sel = near(xy, r)
        col = _circles(a, xy[sel], r[sel], facecolors=color, edgecolors="0.35" if detail else "none",
                       linewidths=0.3 if detail else 0.0, zorder=1)
        col.set_rasterized(True)  # the SVG stays small; balls and forces stay vector
        if detail and contacts is not None:
            ids = np.unique(contacts["particle"][contacts["race"] == race]).astype(int)
            ids = ids[(ids >= 0) & (ids < len(xy))]
            ids = ids[near(xy[ids], r[ids])]
            hl = _circles(a, xy[ids], r[ids], facecolors=OUTER_LINE if race == 0 else INNER_LINE,
                          edgecolors="k", linewidths=0.4, alpha=0.55, zorder=2)
            hl.set_rasterized(True)
    for i, (x, y) in enumerate(balls):
        if rb:
            a.add_patch(Circle((x, y), rb * mm, facecolor="#7f8fa6", edgecolor="k", lw=0.8,
                               alpha=0.45, zorder=3))
        if window is None:
            a.text(x, y, f"{i}", ha="center", va="center", fontsize=7.5, zorder=7)
    if not rb:
        a.plot(balls[:, 0], balls[:, 1], "o", color="#7f8fa6", zorder=3)
    if st["cage"] is not None and pitch:
        cxy = pitch * mm * np.c_[np.cos(st["cage"]), np.sin(st["cage"])]
        if rc:
            for x, y in cxy:
                a.add_patch(Circle((x, y), rc * mm, facecolor="#e0a458", edgecolor="#8a5a1c",
                                   lw=0.7, alpha=0.8, zorder=3))
        else:
            a.plot(cxy[:, 0], cxy[:, 1], "s", color="#e0a458", zorder=3)
    if contacts is not None and len(contacts["ball"]):
        b = contacts["ball"].astype(int)
        segs = np.stack([balls[b], np.c_[contacts["x"], contacts["y"]] * mm], axis=1)
        colors = np.where(contacts["race"][:, None] == 0, np.array([[0.75, 0.22, 0.17, 1.0]]),
                          np.array([[0.12, 0.37, 0.66, 1.0]]))
        a.add_collection(LineCollection(segs, linewidths=lw_of(contacts["normal_force"]),
                                        colors=colors, capstyle="butt", zorder=5))
        if detail:
            a.plot(segs[:, 1, 0], segs[:, 1, 1], "o", ms=2.5, color="k", zorder=6)
    a.set_aspect("equal")
    a.set_xlabel("x [mm]")
    a.set_ylabel("y [mm]")
    a.grid(False)
    if window is not None:
        cx, cy, half = window
        a.set_xlim(cx - half, cx + half)
        a.set_ylim(cy - half, cy + half)


def _draw_defects(ax, run: Run, st: dict, shaft_xy, shaft_angle: float) -> None:
    """The scene's [[defects]] (docs/model.md §10) in red on the full view: a race spall as
    its arc on the race (the inner one turned with the shaft to the frame drawn), a ball
    spall as a ring round its ball."""
    defects = run.scene.get("defects") or []
    if not defects:
        return
    mm = 1e3
    Fx = float(run.key("load.Fx", 0.0) or 0.0)
    Fr = float(run.Fr or 0.0)
    load_dir = math.atan2(Fr, Fx) if (Fx or Fr) else -math.pi / 2
    outer_race = float(np.min(np.hypot(*st["outer_xy"].T) - st["outer_r"])) * mm
    sx, sy = shaft_xy
    inner_race = float(np.max(np.hypot(*(st["inner_xy"] * mm - [sx, sy]).T) + st["inner_r"] * mm))
    for d in defects:
        kind = d.get("kind", "")
        psi = math.radians(float(d.get("angle_deg", 0.0)))
        if kind in ("outer_race_spall", "inner_race_spall"):
            inner = kind == "inner_race_spall"
            R = inner_race if inner else outer_race
            ox, oy = (sx, sy) if inner else (0.0, 0.0)
            centre = load_dir + psi + (shaft_angle if inner else 0.0)
            half = 0.5 * float(d.get("width_m", 1e-3)) * mm / R
            th = np.linspace(centre - half, centre + half, 24)
            ax.plot(ox + R * np.cos(th), oy + R * np.sin(th), color="red", lw=4,
                    solid_capstyle="butt", zorder=9)
            ax.annotate(kind.replace("_", " "), xy=(ox + R * math.cos(centre), oy + R * math.sin(centre)),
                        xytext=(10, -14 if math.sin(centre) < 0 else 10), textcoords="offset points",
                        color="red", fontsize=8, zorder=9)
        elif kind == "ball_spall" and st.get("balls") is not None:
            k = int(d.get("ball", 0))
            if 0 <= k < len(st["balls"]):
                bx, by = st["balls"][k] * mm
                rb = float(run.geometry().get("ball_radius", 0.005)) * mm
                ax.add_patch(plt.Circle((bx, by), 1.15 * rb, fill=False, ec="red", lw=2, zorder=9))
                ax.annotate(f"ball spall (ball {k})", xy=(bx, by), xytext=(12, 12),
                            textcoords="offset points", color="red", fontsize=8, zorder=9)


def fig_model(run: Run, figs: Figures):
    st = _last_frame_state(run)
    if st is None:
        figs.skipped.append("DEM model: results.h5 holds no particles or frames.")
        return
    from matplotlib.lines import Line2D
    from matplotlib.patches import Circle, Patch, Rectangle
    g = run.geometry()
    rb = g.get("ball_radius")
    mm = 1e3
    balls = st["balls"] * mm
    contacts = st["contacts"]
    n_c = 0 if contacts is None else len(contacts["ball"])
    fmax = float(np.max(contacts["normal_force"])) if n_c else 0.0
    # The zoom: the most loaded ball, and the patches where it touches each race.
    if st["ball_load"] is not None and np.max(st["ball_load"]) > 0:
        focus = int(np.argmax(st["ball_load"]))
    elif fmax > 0:
        focus = int(contacts["ball"][np.argmax(contacts["normal_force"])])
    else:
        focus = int(np.argmin(balls[:, 1]))
    cx, cy = balls[focus]
    half = 1.5 * (rb * mm if rb else 8.0)
    rmean = float(np.mean(np.r_[st["outer_r"], st["inner_r"]])) * mm
    patches = []  # (race, window, forces)
    for race, name in ((1, "inner"), (0, "outer")):
        if not n_c:
            break
        m = (contacts["ball"] == focus) & (contacts["race"] == race)
        if not m.any():
            continue
        pts = np.c_[contacts["x"][m], contacts["y"][m]] * mm
        F = contacts["normal_force"][m]
        centre = (pts * F[:, None]).sum(axis=0) / max(F.sum(), 1e-300) if F.sum() > 0 else pts.mean(axis=0)
        spread = float(np.max(np.abs(pts - centre))) if len(pts) > 1 else 0.0
        half_patch = max(6 * rmean, 1.4 * spread + 3 * rmean)
        patches.append((race, name, (float(centre[0]), float(centre[1]), half_patch),
                        np.sort(F)[::-1]))
    layout = [["full", "zoom", "p0"], ["full", "zoom", "p1"], ["legend", "legend", "legend"]]
    fig, axd = plt.subplot_mosaic(layout, figsize=(15, 6.4), layout="constrained",
                                  width_ratios=[1.0, 1.0, 0.62], height_ratios=[0.5, 0.5, 0.07])
    ax, az, al = axd["full"], axd["zoom"], axd["legend"]
    al.axis("off")

    def lw_of(F):
        return 0.4 + 5.0 * np.asarray(F) / fmax if fmax > 0 else np.full(len(F), 1.0)

    _draw_model(ax, st, g, None, False, lw_of)
    _draw_model(az, st, g, (cx, cy, half), True, lw_of)
    for i in range(2):
        pa = axd[f"p{i}"]
        if i >= len(patches):
            pa.axis("off")
            continue
        race, name, window, F = patches[i]
        _draw_model(pa, st, g, window, True, lw_of)
        listed = ", ".join(f"{f:.0f}" for f in F[:6]) + (", …" if len(F) > 6 else "")
        pa.set_title(f"Ball {focus} on the {name} race: {len(F)} micro-contact"
                     f"{'s' if len(F) != 1 else ''}\n{listed} N (Σ {F.sum():.0f} N)", fontsize=9)
        wx, wy, wh = window
        az.add_patch(Rectangle((wx - wh, wy - wh), 2 * wh, 2 * wh, fill=False, ec="k", lw=0.9,
                               ls=":", zorder=8))
    # Full view: limits, the shaft, the load, the zoom's window.
    R_out = float(np.max(np.hypot(*st["outer_xy"].T) + st["outer_r"])) * mm
    lim = 1.06 * R_out
    ax.set_xlim(-lim, lim)
    ax.set_ylim(-lim, lim)
    sx, sy = st["shaft"][:2] * mm
    bore = float(np.min(np.hypot(*(st["inner_xy"] * mm - [sx, sy]).T) - st["inner_r"] * mm))
    ax.add_patch(Circle((sx, sy), bore, facecolor="0.93", edgecolor="0.5", lw=0.6, zorder=0))
    ang = st["shaft"][2]
    ax.plot([sx, sx + 0.6 * bore * math.cos(ang)], [sy, sy + 0.6 * bore * math.sin(ang)],
            color="0.55", lw=0.9, ls="--", zorder=1)  # the shaft's angle
    Fx = float(run.key("load.Fx", 0.0) or 0.0)
    Fr = run.Fr or 0.0
    if Fx or Fr:
        L = math.hypot(Fx, Fr)
        ux, uy = Fx / L, Fr / L
        ax.annotate("", xy=(sx + 0.75 * bore * ux, sy + 0.75 * bore * uy), xytext=(sx, sy),
                    arrowprops=dict(arrowstyle="-|>", color="k", lw=1.8, mutation_scale=18), zorder=6)
        # Beside the arrow, on the side away from the shaft's angle line.
        px, py = -uy, ux
        side = -1.0 if math.cos(ang) * px + math.sin(ang) * py > 0 else 1.0
        ax.text(sx + 0.45 * bore * ux + side * 0.07 * bore * px,
                sy + 0.45 * bore * uy + side * 0.07 * bore * py,
                f"Fr = {si(Fr, 'N')}" if not Fx else f"F = {si(L, 'N')}", fontsize=9,
                ha="left" if side * px >= 0 else "right", va="center", zorder=6,
                bbox=dict(boxstyle="round,pad=0.2", fc="white", ec="none", alpha=0.8))
    ax.add_patch(Rectangle((cx - half, cy - half), 2 * half, 2 * half, fill=False, ec="k",
                           lw=0.9, ls="--", zorder=6))
    _draw_defects(ax, run, st, (sx, sy), ang)
    ax.set_title(f"DEM model at t = {si(st['t'], 's')}")
    az.set_title(f"Zoom on the most loaded ball, {focus}" + (
        f" (Q = {num(st['ball_load'][focus])} N)" if st["ball_load"] is not None else ""))
    handles = [Patch(fc=OUTER_COLOR, label="outer ring particles"),
               Patch(fc=INNER_COLOR, label="inner ring particles"),
               Patch(fc="#7f8fa6", ec="k", alpha=0.45, label="balls"),
               Patch(fc="#e0a458", ec="#8a5a1c", label="cage elements")]
    if fmax > 0:
        handles += [Line2D([], [], color=OUTER_LINE, lw=2, label="contact force, outer race"),
                    Line2D([], [], color=INNER_LINE, lw=2, label="contact force, inner race")]
        ref = _nice(fmax)
        for F in (ref / 4, ref / 2, ref):
            if F <= 1.05 * fmax:
                handles.append(Line2D([], [], color="0.2", lw=float(lw_of([F])[0]),
                                      label=f"width: {F:,.0f} N" if F >= 10 else f"width: {F:.3g} N"))
    al.legend(handles=handles, loc="center", ncol=5, frameon=False)
    where = g["sources"].get("ball_radius")
    caption = (f"The DEM model to scale at the last frame (t = {si(st['t'], 's')}; the paper's "
               f"Fig. 4a): {len(st['outer_xy']):,} outer and {len(st['inner_xy']):,} inner ring "
               f"particles (the inner ring turned with the shaft by {num(math.degrees(ang), 4)}°), "
               f"{len(balls)} balls" + (f" (r_b = {si(rb, 'm')}, from the {where})" if rb else "")
               + ", the cage elements, and the "
               f"{n_c} micro-contacts as lines from each ball's centre to its contact point, of "
               f"width proportional to the normal force (largest {num(fmax)} N). Middle: the most "
               f"loaded ball (dashed square on the left); right: where it touches each race "
               f"(dotted squares), the touched ring particles shaded and the contact points "
               f"dotted. " + run.describe())
    figs.save(fig, "model", "The DEM model", caption)


def _nice(x: float) -> float:
    """A round number near x, not above it (1, 2, 5 × 10^k)."""
    if x <= 0:
        return 1.0
    e = 10 ** math.floor(math.log10(x))
    for m in (5, 2, 1):
        if m * e <= x:
            return m * e
    return e


def resistance_series(run: Run):
    s = run.series("/observables/resistance")
    if s is None or not len(s[0]):
        return None
    return s[0], np.asarray(s[1], float).reshape(len(s[0]), -1)[:, 0]


def _plot_resistance(ax, t, R, label, color="tab:blue"):
    """R(t) with open samples (R = ∞) as gaps, marked ▼ at the top; returns their count."""
    open_ = ~np.isfinite(R)
    ax.plot(t * 1e3, np.where(open_, np.nan, R), "-", color=color, lw=1.0,
            marker="." if len(t) < 200 else None, ms=4, label=label)
    if open_.any():
        ax.plot(t[open_] * 1e3, np.full(open_.sum(), 0.97), "v", color="tab:purple", ms=5,
                transform=ax.get_xaxis_transform(), clip_on=False,
                label=f"open circuit (R = ∞): {int(open_.sum())} of {len(t)} samples")
    return int(open_.sum())


def _linear_limits(ax, values):
    f = values[np.isfinite(values)]
    if len(f):
        lo, hi = float(np.min(f)), float(np.max(f))
        pad = 0.08 * (hi - lo) if hi > lo else 0.1 * abs(hi) + 1e-12
        ax.set_ylim(max(0.0, lo - pad), hi + pad)


def fig_resistance(run: Run, figs: Figures):
    s = resistance_series(run)
    if s is None:
        figs.skipped.append("Resistance R(t): results.h5 holds no /observables/resistance "
                            "(the electrical effect was off).")
        return
    t, R = s
    start = run.s("electrical.statistics_from_s")
    mean = run.s("electrical.R_mean_ohm")
    finite = R[np.isfinite(R)]
    wide = len(finite) > 0 and finite.min() > 0 and finite.max() / finite.min() > 20
    in_window = t >= (start if start is not None else t[0]) - 1e-12
    # A load ramp makes R start orders of magnitude higher: then the whole run on a log
    # axis, and below it the statistics window on a linear one, where the noise shows.
    zoom = wide and start is not None and in_window.sum() >= 2 and np.isfinite(R[in_window]).any()
    fig, axes = plt.subplots(2 if zoom else 1, 1, figsize=(7.5, 6.4 if zoom else 4.2),
                             layout="constrained", squeeze=False)
    ax = axes[0, 0]
    n_open = _plot_resistance(ax, t, R, "DEM, R between the rings")
    if start is not None and start > t[0]:
        ax.axvspan(t[0] * 1e3, start * 1e3, color="0.9", zorder=0,
                   label="before the statistics window")
    if mean is not None:
        ax.axhline(mean, color="tab:red", ls="--", lw=1.0,
                   label=f"mean over the window: {si(mean, 'Ω')}")
    if wide:
        ax.set_yscale("log")
    else:
        _linear_limits(ax, R)
    ax.set_xlim(t[0] * 1e3, t[-1] * 1e3 if t[-1] > t[0] else t[0] * 1e3 + 1e-3)
    ax.set_ylabel("resistance R [Ω]")
    ax.set_title("Electrical resistance of the bearing" + (": the whole run" if zoom else ""))
    if zoom:
        az = axes[1, 0]
        tw, Rw = t[in_window], R[in_window]
        _plot_resistance(az, tw, Rw, None)
        if mean is not None:
            az.axhline(mean, color="tab:red", ls="--", lw=1.0)
        _linear_limits(az, Rw)
        az.set_xlim(tw[0] * 1e3, tw[-1] * 1e3)
        az.set_ylabel("resistance R [Ω]")
        az.set_title(f"The statistics window, from t = {si(start, 's')}")
    axes[-1, 0].set_xlabel("time t [ms]")
    if zoom:
        ax.set_xlabel("time t [ms]")
    handles, labels = ax.get_legend_handles_labels()
    axes[-1, 0].legend(handles, labels, loc="upper center", bbox_to_anchor=(0.5, -0.2 if zoom else -0.14),
                       ncol=2, frameon=False)
    rate = run.attr("/observables/resistance", "sample_rate_hz", run.s("electrical.sample_rate_hz"))
    model = run.attr("/observables/resistance", "model", run.s("electrical.model"))
    caption = (f"Resistance R(t) between the inner and the outer ring ({len(t)} samples"
               + (f" at {si(float(rate), 'Hz')}" if rate else "")
               + (f", model “{model}”" if model else "")
               + "; the paper's Fig. 7 for one load)"
               + ("; top: the whole run on a log axis, bottom: the statistics window. " if zoom else ". ")
               + (f"{n_open} samples are open circuits (no conducting path, R = ∞): "
                  "gaps in the line, marked ▼ at the top. " if n_open else "No open samples. ")
               + (f"Over the window from t = {si(start, 's')}: mean {si(mean, 'Ω')}, std "
                  f"{si(run.s('electrical.R_std_ohm'), 'Ω')}, "
                  f"{num(run.s('electrical.conducting_balls_mean'), 3)} "
                  "conducting balls on average. " if mean is not None else "")
               + run.describe())
    figs.save(fig, "resistance", "Resistance R(t)", caption)


KINEMATIC = (("ftf_hz", "FTF (cage)", "tab:orange", "-"), ("bpfo_hz", "BPFO", "tab:red", "--"),
             ("bpfi_hz", "BPFI", "tab:green", "-."), ("bsf_hz", "BSF", "tab:purple", ":"))


def _spectrum(run: Run):
    f, a = run.array("/observables/resistance_spectrum/frequency"), \
        run.array("/observables/resistance_spectrum/amplitude")
    if f is None or a is None or not len(f):
        return None
    signal = run.attr("/observables/resistance_spectrum", "signal",
                      "conductance [S]" if run.s("electrical.spectrum_of") == "conductance"
                      else "resistance [ohm]")
    return np.asarray(f, float), np.asarray(a, float), signal


def _spectrum_axes(ax, freqs, kin: dict | None):
    """Kinematic lines and the axis scale; returns whether those are below the resolution."""
    fpos = freqs[freqs > 0]
    lines = sorted(((k, lab, c, ls) for k, lab, c, ls in KINEMATIC if kin and (kin.get(k) or 0) > 0),
                   key=lambda x: kin[x[0]])
    below = False
    if lines:
        fk = [kin[k] for k, *_ in lines]
        ax.set_xscale("log")
        lo = min(min(fk), float(fpos.min()) if len(fpos) else min(fk)) / 1.6
        hi = max(max(fk), float(freqs.max())) * 1.3
        ax.set_xlim(lo, hi)
        for k, lab, c, ls in lines:
            ax.axvline(kin[k], color=c, ls=ls, lw=1.3, label=f"{lab} = {num(kin[k], 4)} Hz")
        below = len(fpos) > 0 and max(fk) < float(fpos.min())
    elif len(freqs):
        ax.set_xlim(0, float(freqs.max()) * 1.02)
    ax.set_xlabel("frequency f [Hz]")
    return bool(lines), below


def _signal_label(signal: str):
    if signal.startswith("conductance"):
        return "amplitude of 1/R [S]", "conductance 1/R (some samples are open)"
    return "amplitude of R [Ω]", "resistance R"


def fig_spectrum(run: Run, figs: Figures):
    sp = _spectrum(run)
    if sp is None:
        if resistance_series(run) is not None:
            figs.skipped.append("Spectrum: results.h5 holds no /observables/resistance_spectrum "
                                "(fewer than 8 samples in the statistics window, or the run did "
                                "not finish).")
        return
    f, a, signal = sp
    fig, ax = plt.subplots(figsize=(7.5, 4.2), layout="constrained")
    keep = f > 0 if (run.s("kinematics.ftf_hz") or 0) > 0 else np.ones(len(f), bool)
    ax.plot(f[keep], a[keep], "-", marker="o" if keep.sum() < 100 else None, color="tab:blue",
            lw=1.0, ms=3.5, label="DEM spectrum")
    kin = run.s("kinematics") or {}
    has_lines, below = _spectrum_axes(ax, f, kin)
    ylabel, what = _signal_label(signal)
    ax.set_ylabel(ylabel)
    ax.set_ylim(bottom=0)
    ax.set_title(f"Amplitude spectrum of the {what.split(' (')[0]}")
    _legend_below(ax, 3)
    res = run.s("electrical.spectrum_resolution_hz")
    peaks = run.s("electrical.spectrum_peaks_hz") or []
    caption = (f"Amplitude spectrum of the {what} over the statistics window "
               f"({run.attr('/observables/resistance_spectrum', 'window', 'Hann window')})"
               + (f", resolution {si(res, 'Hz')}" if res else "")
               + (f"; its largest peaks at {', '.join(si(p, 'Hz') for p in peaks)}" if peaks else "")
               + ". " + ("Vertical lines: the bearing's kinematic frequencies (cage FTF, ball "
                         "passes on the outer and inner race BPFO and BPFI, ball spin BSF). "
                         if has_lines else "The shaft does not turn: no kinematic frequencies. ")
               + ("They lie below the spectrum's first bin: a longer window resolves them. "
                  if below else "") + run.describe())
    figs.save(fig, "spectrum", "Spectrum of R(t)", caption)


DIAGNOSIS_COLOURS = {"shaft": "tab:brown", "FTF": "tab:orange", "BPFO": "tab:red",
                     "BPFI": "tab:green", "BSF": "tab:purple", "2xBSF": "tab:pink"}


def fig_envelope_spectrum(run: Run, figs: Figures):
    """The diagnosis's envelope spectrum (docs/model.md, "Diagnosis") with each resolvable
    characteristic line and its harmonics marked (unresolved ones are not drawn)."""
    f = run.array("/observables/diagnosis/envelope/frequency")
    a = run.array("/observables/diagnosis/envelope/amplitude")
    d = run.s("diagnosis")
    if f is None or a is None or not len(f) or not d:
        return
    f, a = np.asarray(f, float), np.asarray(a, float)
    lines = d.get("lines", {})
    top = 0.0
    for v in lines.values():
        if v.get("status") != "unresolved":
            top = max(top, 3.3 * v["expected_hz"])
    top = top or float(f.max())
    keep = (f > 0) & (f <= top)
    fig, ax = plt.subplots(figsize=(7.5, 4.2), layout="constrained")
    ax.plot(f[keep], a[keep], "-", color="tab:blue", lw=0.9, label="envelope spectrum")
    for name, v in lines.items():
        if v.get("status") == "unresolved" or v.get("spectrum") != "envelope":
            continue
        c = DIAGNOSIS_COLOURS.get(name, "k")
        lab = f"{name} {num(v['expected_hz'], 4)} Hz" + (" (detected)" if v.get("detected") else "")
        ax.axvline(v["expected_hz"], color=c, lw=1.4 if v.get("detected") else 0.8,
                   ls="-" if v.get("detected") else ":", label=lab)
        for h in v.get("harmonics", []):
            if h.get("in_range"):
                ax.axvline(h["expected_hz"], color=c, lw=0.6, ls=":")
    ax.set_xlim(0, top)
    ax.set_ylim(bottom=0)
    ax.set_xlabel("frequency f [Hz]")
    ax.set_ylabel("envelope amplitude")
    band = d.get("envelope_band_hz") or [0, 0]
    ax.set_title(f"Envelope spectrum of the {d.get('signal', 'signal')}")
    _legend_below(ax, 3)
    detected = d.get("detected") or []
    caption = (f"Envelope spectrum of the {d.get('signal')}: band-passed to "
               f"{si(band[0], 'Hz')}–{si(band[1], 'Hz')} (the most impulsive band, spectral "
               f"kurtosis {num(d.get('envelope_band_kurtosis'), 3)}), Hilbert envelope, Welch "
               f"over {d.get('segments')} segment(s), resolution {si(d.get('resolution_hz'), 'Hz')}. "
               "Solid lines: detected characteristic frequencies; dotted: resolvable but not "
               "detected, and harmonics. Detected: " + (", ".join(detected) if detected else "none")
               + ". " + run.describe())
    figs.save(fig, "envelope_spectrum", "Envelope spectrum and diagnosis", caption)


def fig_von_mises(run: Run, figs: Figures):
    """Von Mises stress in the ring particles: only when /particles/NAME/von_mises exists
    (value [Pa] per particle of NAME, aligned with NAME/position; either a dataset (N) or a
    time series group whose last frame is drawn). The inner ring's fixed positions are in the
    shaft's frame; a time series of positions is taken as world coordinates."""
    if run.h5 is None or "particles" not in run.h5:
        return
    parts = []
    n = run.frame_count()
    shaft = np.asarray(run.h5["/observables/shaft/value"][n - 1], float) if n else np.zeros(6)
    for name in run.h5["particles"]:
        base = f"/particles/{name}"
        if not run.has(base + "/von_mises"):
            continue
        node = run.h5[base + "/von_mises"]
        vm = np.asarray(node["value"][-1] if isinstance(node, h5py.Group) else node[()], float)
        if vm.ndim == 2:
            vm = vm[-1]
        pos_node = run.h5.get(base + "/position")
        if pos_node is None or not run.has(base + "/radius"):
            continue
        if isinstance(pos_node, h5py.Group):
            xy = np.asarray(pos_node["value"][-1], float)
        else:
            xy = np.asarray(pos_node[()], float)
            if "shaft" in str(run.attr(base, "frame", "")):
                c, s = math.cos(shaft[2]), math.sin(shaft[2])
                xy = shaft[:2] + xy @ np.array([[c, s], [-s, c]])
        r = np.asarray(run.h5[base + "/radius"][()], float)
        m = min(len(xy), len(vm), len(r))
        parts.append((name, xy[:m], r[:m], vm[:m]))
    if not parts:
        return
    from matplotlib.colors import Normalize
    vmax = max(float(np.nanmax(p[3])) for p in parts) / 1e6
    norm = Normalize(0.0, vmax if vmax > 0 else 1.0)
    fig, ax = plt.subplots(figsize=(7.5, 6.6), layout="constrained")
    col = None
    for name, xy, r, vm in parts:
        col = _circles(ax, xy * 1e3, r * 1e3, cmap="inferno", norm=norm, linewidths=0)
        col.set_array(vm / 1e6)
        col.set_rasterized(True)
    lim = 1.05 * max(float(np.max(np.hypot(*p[1].T) + p[2])) for p in parts) * 1e3
    ax.set_xlim(-lim, lim)
    ax.set_ylim(-lim, lim)
    ax.set_aspect("equal")
    ax.grid(False)
    ax.set_xlabel("x [mm]")
    ax.set_ylabel("y [mm]")
    fig.colorbar(col, ax=ax, shrink=0.8, label="von Mises stress σ_VM [MPa]")
    ax.set_title("Von Mises stress in the rings")
    caption = (f"Von Mises stress of each particle ({', '.join(p[0] for p in parts)}) at the "
               f"last frame; largest {num(vmax, 4)} MPa. " + run.describe())
    figs.save(fig, "von_mises", "Von Mises stress", caption)


def fig_impedance(run: Run, figs: Figures):
    """Lubricated runs: |Z|(t) and phase at the measurement frequency, and Λ per contact."""
    z = run.series("/observables/impedance")
    lam = run.series("/observables/lambda")
    if z is None or not len(z[0]):
        return
    t, zv = z[0], np.asarray(z[1], float).reshape(len(z[0]), 2)
    fig, (az, al) = plt.subplots(2, 1, figsize=(7.5, 6.4), sharex=True, layout="constrained")
    mag = np.where(np.isfinite(zv[:, 0]), zv[:, 0], np.nan)
    az.plot(t * 1e3, mag, "-", color="tab:blue", lw=1.0, label="|Z|")
    az.set_yscale("log")
    f = run.s("electrical.measurement_frequency_hz")
    az.set_ylabel("|Z| [Ω]" + (f" at {si(f, 'Hz')}" if f else ""))
    ap = az.twinx()
    ap.plot(t * 1e3, zv[:, 1], "-", color="tab:orange", lw=0.8, label="phase")
    ap.set_ylabel("phase [°]", color="tab:orange")
    ap.set_ylim(-95, 5)
    regime = run.s("electrical.regime")
    az.set_title("Bearing impedance" + (f" ({str(regime).replace('_', ' ')})" if regime else ""))
    if lam is not None and len(lam[0]):
        lt, lv = lam[0], np.asarray(lam[1], float)
        lv = lv.reshape(len(lt), -1, 2)
        for b in range(lv.shape[1]):
            for race, style in ((1, "-"), (0, "--")):
                y = lv[:, b, race]
                if np.isfinite(y).any():
                    al.plot(lt * 1e3, y, style, lw=0.8, color=plt.cm.tab10.colors[b % 10],
                            label=f"ball {b}" if race == 1 else None)
        for bound in (1.0, 3.0):
            al.axhline(bound, color="0.4", ls=":", lw=1.0)
        al.set_yscale("log")
        al.set_ylabel("film parameter Λ")
        _legend_below(al, 5)
    al.set_xlabel("time t [ms]")
    caption = ("Impedance between the rings at the measurement frequency against time (phase "
               "on the right axis), and the film parameter Λ of each loaded contact (solid: "
               "inner race, dashed: outer; dotted: the boundary and full-film bounds). "
               + run.describe())
    figs.save(fig, "impedance", "Impedance and film parameter", caption)


def fig_bridge(run: Run, figs: Figures):
    """The measurement bridge's transient (electrical.bridge_periods > 0)."""
    t, drive, bearing = (run.array(f"/observables/bridge/{n}") for n in ("time", "drive", "bearing"))
    if t is None or drive is None or bearing is None or not len(t):
        return
    b = run.s("electrical.bridge") or {}
    fig, ax = plt.subplots(figsize=(7.5, 3.8), layout="constrained")
    ax.plot(t * 1e3, drive, "-", color="0.5", lw=1.0, label="drive")
    ax.plot(t * 1e3, bearing, "-", color="tab:blue", lw=1.2, label="bearing (inner ring)")
    ax.set_xlabel("time t [ms]")
    ax.set_ylabel("voltage [V]")
    ax.set_title("Measurement bridge across the bearing")
    _legend_below(ax)
    caption = ("A sine source through the bridge resistor"
               + (f" ({si(b.get('resistance_ohm'), 'Ω')})" if b.get("resistance_ohm") else "")
               + " into the inner ring, from rest, on the network of the last sample (transient "
               "analysis)" + (f"; the last period's amplitude {num(b.get('bearing_amplitude_V'))} V "
                              f"at {num(b.get('bearing_phase_deg'))}°, the impedance predicts "
                              f"{num(b.get('predicted_amplitude_V'))} V at "
                              f"{num(b.get('predicted_phase_deg'))}°"
                              if _finite(b.get("bearing_amplitude_V")) else "") + ". "
               + run.describe())
    figs.save(fig, "bridge", "Measurement bridge", caption)


def fig_discharges(run: Run, figs: Figures):
    """Bearing currents (drive.model = "inverter"): one window's bearing voltage with its
    breakdown instants, and the energies of every discharge."""
    t = run.array("/observables/drive/time")
    windows = run.array("/observables/drive/window_time")
    bearing = run.array("/observables/drive/bearing_voltage")
    if t is None or windows is None or bearing is None or not len(windows):
        return
    cm = run.array("/observables/drive/common_mode")
    bearing = np.asarray(bearing, float).reshape(len(windows), len(t))
    when = run.array("/observables/discharges/window_time")
    start = run.array("/observables/discharges/time")
    energy = run.array("/observables/discharges/energy")
    d = run.s("discharges") or {}
    w = len(windows) - 1  # the last window
    fig, (av, ae) = plt.subplots(2, 1, figsize=(7.5, 6.4), layout="constrained")
    bvr = (d.get("bearing_voltage_ratio") or {}).get("closed_form") or {}
    if cm is not None and _finite(bvr.get("mean")):
        av.plot(t * 1e6, np.asarray(cm, float) * bvr["mean"], "-", color="0.6", lw=0.8,
                label=f"BVR·v_cm (BVR {num(bvr['mean'])})")
    av.plot(t * 1e6, bearing[w], "-", color="tab:blue", lw=1.0, label="bearing (inner ring)")
    if when is not None and start is not None and len(when):
        mine = np.isclose(np.asarray(when, float), windows[w], rtol=0, atol=1e-12)
        if mine.any():
            top = av.get_ylim()[1]
            av.plot(np.asarray(start)[mine] * 1e6, np.full(int(mine.sum()), top), "v",
                    color="tab:red", ms=4, clip_on=False, label="breakdowns")
    av.set_xlabel(f"time in the window at t = {num(windows[w] * 1e3)} ms [µs]")
    av.set_ylabel("voltage [V]")
    av.set_title("Bearing voltage under the inverter drive")
    _legend_below(av, 3)
    if energy is not None and len(energy) and np.all(np.asarray(energy) > 0):
        e = np.asarray(energy, float)
        bins = np.logspace(np.log10(e.min()) - 0.05, np.log10(e.max()) + 0.05, 25)
        ae.hist(e, bins=bins, color="tab:red", alpha=0.8)
        ae.set_xscale("log")
    else:
        ae.text(0.5, 0.5, "no discharges", ha="center", va="center", transform=ae.transAxes)
    ae.set_xlabel("discharge energy [J]")
    ae.set_ylabel("discharges")
    caption = ("Top: the last drive window's inner-ring voltage (from rest, on the network as "
               "sampled), against the common-mode voltage times the closed-form BVR, with the "
               "instants at which a film broke down. Bottom: the energies of every discharge of "
               f"every window ({d.get('count', 0)} in {si(d.get('simulated_s'), 's')} of drive, "
               f"{num(d.get('rate_per_s'))} /s; thresholds "
               f"{num((d.get('threshold_V') or {}).get('min'))}–"
               f"{num((d.get('threshold_V') or {}).get('max'))} V). " + run.describe())
    figs.save(fig, "discharges", "Bearing currents", caption)


def _amplitude_spectrum(x, rate):
    """One-sided amplitude spectrum as the run's (Hann, mean removed, a sine reads its
    amplitude): the compare's lines are these spectra's maxima."""
    x = np.asarray(x, float)
    w = 0.5 * (1 - np.cos(2 * np.pi * np.arange(len(x)) / (len(x) - 1)))
    a = np.abs(np.fft.rfft((x - x.mean()) * w)) / w.sum()
    a[1:len(x) // 2 + (len(x) % 2)] *= 2
    return np.fft.rfftfreq(len(x), 1 / rate), a


def fig_measured(run: Run, figs: Figures):
    """`bearingsim compare DIR MEASURED.csv` wrote DIR/comparison.json: the measurement over
    the run's series (docs/measurements.md), and for a time series both spectra."""
    path = run.dir / "comparison.json"
    if not path.exists():
        return
    c = json.loads(path.read_text())
    s, fg = c["series"], c["figures"]
    sim = np.array([np.nan if v is None else v for v in s["simulated_ohm"]], float)
    meas = np.asarray(s["measured_ohm"], float)
    name = Path(str(c.get("measured", "measured"))).name
    figures = (f"mean difference {si(fg['mean_difference_ohm'], 'Ω')}, RMS of the difference "
               f"{si(fg['rms_difference_ohm'], 'Ω')}, RMS relative "
               f"{num(100 * fg['rms_relative_difference'], 3)} %")
    if c["kind"] == "spectrum":
        f = np.asarray(s["frequency_hz"], float)
        fig, (az, ap) = plt.subplots(2, 1, figsize=(7.5, 6.0), sharex=True, layout="constrained")
        az.loglog(f, sim, "-", color="tab:blue", label="simulated (the run's parallel R–C)")
        az.loglog(f, meas, "o", ms=4, color="tab:red", label=f"measured ({name})")
        az.set_ylabel("|Z| [Ω]")
        az.legend()
        ap.semilogx(f, s["simulated_phase_deg"], "-", color="tab:blue")
        if s.get("measured_phase_deg"):
            ap.semilogx(f, s["measured_phase_deg"], "o", ms=4, color="tab:red")
        ap.set_ylabel("phase [°]")
        ap.set_xlabel("frequency f [Hz]")
        eq = c.get("run_equivalent", {})
        caption = (f"The measured impedance spectrum {name} against the run's, its |Z| and phase "
                   f"at {si(eq.get('frequency_hz'), 'Hz')} taken as one parallel R–C "
                   f"(R = {si(eq.get('resistance_ohm'), 'Ω')}, C = {si(eq.get('capacitance_F'), 'F')}; "
                   f"exact at that frequency only): {figures}.")
        figs.save(fig, "measured", "Measurement beside the run", caption)
        return
    t = np.asarray(s["time_s"], float)
    label = "|Z|" if c["quantity"] == "impedance" else "R"
    fig, (at, af) = plt.subplots(2, 1, figsize=(7.5, 6.4), layout="constrained")
    at.plot(t * 1e3, sim, "-", lw=0.9, color="tab:blue", label="simulated")
    at.plot(t * 1e3, meas, "-", lw=0.9, color="tab:red", alpha=0.8, label=f"measured ({name})")
    at.set_xlabel("time t [ms]")
    at.set_ylabel(f"{label} [Ω]")
    at.legend()
    rate = fg["grid_rate_hz"]
    if c.get("lines", {}).get("computed"):
        for y, color, what in ((sim, "tab:blue", "simulated"), (meas, "tab:red", "measured")):
            fr, a = _amplitude_spectrum(y, rate)
            af.plot(fr, a, "-", lw=0.9, color=color, label=what)
        for line in c["lines"]["measured"]:
            af.plot(line["frequency_hz"], line["amplitude"], "v", color="tab:red", ms=5)
        for line in c["lines"]["simulated"]:
            af.plot(line["frequency_hz"], line["amplitude"], "^", color="tab:blue", ms=5)
        af.set_xlabel("frequency f [Hz]")
        af.set_ylabel(f"amplitude of {label} [Ω]")
        af.legend()
    else:
        af.set_axis_off()
    caption = (f"{label}(t) of the run and of the measurement {name} on one grid "
               f"({num(rate, 4)} Hz, from {si(fg['from_s'], 's')} to {si(fg['to_s'], 's')}), and "
               f"their amplitude spectra with the strongest lines marked: {figures}.")
    figs.save(fig, "measured", "Measurement beside the run", caption)


RUN_FIGURES = (fig_load_distribution, fig_load_distribution_time, fig_history, fig_model,
               fig_resistance, fig_impedance, fig_bridge, fig_discharges, fig_spectrum,
               fig_envelope_spectrum, fig_von_mises, fig_measured)


# ---------------------------------------------------------------------------------------
# Sweeps


class Sweep:
    def __init__(self, folder: Path):
        self.dir = folder
        try:
            self.table = json.loads((folder / "sweep.json").read_text(encoding="utf-8"))
        except (OSError, ValueError) as e:
            raise BadInput(f"{folder}/sweep.json: cannot be read ({e})")
        self.varied = list(self.table.get("varied") or [])
        self.rows = list(self.table.get("runs") or [])
        self.runs: list[tuple[dict, Run | None]] = []
        self.notes: list[str] = []
        for row in self.rows:
            sub = folder / str(row.get("folder", ""))
            try:
                self.runs.append((row, Run(sub) if row.get("folder") and sub.is_dir() else None))
            except BadInput as e:
                self.notes.append(str(e))
                self.runs.append((row, None))
        if not self.rows:
            self.notes.append("sweep.json lists no runs.")
        self.units = key_units()

    def label(self, row: dict, keys=None) -> str:
        keys = self.varied if keys is None else keys
        return ", ".join(f"{k} = {_value_text(row.get(k), self.units.get(k, ''))}" for k in keys)

    def x_key(self):
        for k in self.varied:
            if all(isinstance(r.get(k), (int, float)) and not isinstance(r.get(k), bool)
                   for r in self.rows):
                return k
        return self.varied[0] if self.varied else None

    def groups(self):
        """Rows grouped by the varied keys other than the x key: [(label, [rows])]."""
        xk = self.x_key()
        others = [k for k in self.varied if k != xk]
        out: dict = {}
        for row in self.rows:
            out.setdefault(tuple(json.dumps(row.get(k)) for k in others), []).append(row)
        return [(self.label(rows[0], others), rows) for rows in out.values()], xk

    def first_run(self) -> Run | None:
        return next((r for _, r in self.runs if r is not None), None)

    def describe(self) -> str:
        """What ran, for captions: the first run's scene without the varied keys, then
        the values they took."""
        base = self.first_run()
        varied = "; ".join(
            f"{k} = " + ", ".join(dict.fromkeys(_value_text(r.get(k), self.units.get(k, ""))
                                                for r in self.rows)) for k in self.varied)
        if base is None:
            return f"Runs with {varied}."
        return f"Runs of {base.describe(skip=tuple(self.varied))[:-1]}; {varied}."


def _value_text(v, unit: str) -> str:
    if isinstance(v, (int, float)) and not isinstance(v, bool):
        return si(v, unit) if unit and unit != "-" else num(v)
    return str(v)


def _x_positions(rows, xk):
    vals = [r.get(xk) for r in rows]
    if all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in vals):
        return np.asarray(vals, float), None
    cats = list(dict.fromkeys(str(v) for v in vals))
    return np.asarray([cats.index(str(v)) for v in vals], float), cats


SWEEP_PANELS = (
    ("Qmax_N", "largest ball load Qmax [N]",
     (("Qmax_N", "DEM", "o-"), ("theory_Qmax_N", "rigid-ring theory", "s--"))),
    ("loaded_balls", "loaded balls", (("loaded_balls", "DEM", "o-"),)),
    ("R_mean_ohm", "resistance R [Ω]",
     (("R_mean_ohm", "mean (bars: ± std)", "o-"), ("R_min_ohm", "min", "v:"),
      ("R_max_ohm", "max", "^:"))),
    ("conducting_balls_mean", "conducting balls (mean)", (("conducting_balls_mean", "DEM", "o-"),)),
    ("cage_rad_s", "cage speed [rad/s]",
     (("cage_rad_s", "DEM", "o-"), ("cage_theory_rad_s", "theory", "s--"))),
    ("open_samples", "open samples", (("open_samples", "DEM", "o-"),)),
)


def _finite(v):
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)


def fig_sweep_summary(sw: Sweep, figs: Figures):
    groups, xk = sw.groups()
    if xk is None or not sw.rows:
        figs.skipped.append("Sweep figures: sweep.json has no varied key or no runs.")
        return
    panels = [p for p in SWEEP_PANELS if any(_finite(r.get(p[0])) for r in sw.rows)]
    if not panels:
        figs.skipped.append("Sweep figures: no run has a summary figure.")
        return
    ncol = min(3, len(panels))
    nrow = math.ceil(len(panels) / ncol)
    fig, axes = plt.subplots(nrow, ncol, figsize=(4.2 * ncol, 3.1 * nrow + 0.4),
                             layout="constrained", squeeze=False)
    xs_all = sorted({r.get(xk) for r in sw.rows if _finite(r.get(xk))})
    unit = sw.units.get(xk, "")
    colors = plt.cm.tab10.colors
    for ax, (key, ylabel, curves) in zip(axes.flat, panels):
        for gi, (glabel, rows) in enumerate(groups):
            x, cats = _x_positions(rows, xk)
            order = np.argsort(x)
            for ci, (col, clabel, style) in enumerate(curves):
                y = np.asarray([r.get(col) if _finite(r.get(col)) else np.nan for r in rows], float)
                if np.all(np.isnan(y)):
                    continue
                label = clabel + (f" ({glabel})" if glabel else "")
                color = colors[(gi * len(curves) + ci) % 10] if len(groups) > 1 else colors[ci]
                if col == "R_mean_ohm":
                    err = np.asarray([r.get("R_std_ohm") if _finite(r.get("R_std_ohm")) else 0.0
                                      for r in rows], float)
                    ax.errorbar(x[order], y[order], yerr=err[order], fmt=style, color=color,
                                capsize=3, ms=5, lw=1.2, label=label)
                else:
                    ax.plot(x[order], y[order], style, color=color, ms=5, lw=1.2, label=label)
            if cats:
                ax.set_xticks(range(len(cats)), cats)
            elif 0 < len(xs_all) <= 6:
                ax.set_xticks(xs_all, [num(v) for v in xs_all])
        ax.set_ylabel(ylabel)
        ax.set_xlabel(f"{xk} [{unit}]" if unit else xk)
        if len(ax.get_legend_handles_labels()[0]) > 1:
            ax.legend(loc="best")
        if key in ("loaded_balls", "open_samples", "conducting_balls_mean"):
            ax.yaxis.get_major_locator().set_params(integer=True)
            top = max(1.0, ax.get_ylim()[1] * 1.05)
            ax.set_ylim(-0.04 * top, top)
    for ax in list(axes.flat)[len(panels):]:
        ax.set_visible(False)
    fig.suptitle(f"Sweep of {', '.join(sw.varied)}: the summary figures of each run")
    caption = (f"The summary figures of each run of the sweep (sweep.json) against {xk}: "
               + ", ".join(p[0] for p in panels) + ". "
               + sw.describe())
    figs.save(fig, "sweep_summary", "Sweep: summary figures", caption)


def fig_sweep_resistance_vs_load(sw: Sweep, figs: Figures):
    if "load.Fr" not in sw.varied:
        return
    others = [k for k in sw.varied if k != "load.Fr"]
    groups: dict = {}
    for row in sw.rows:
        groups.setdefault(tuple(json.dumps(row.get(k)) for k in others), []).append(row)
    fig, ax = plt.subplots(figsize=(7, 4.6), layout="constrained")
    drawn = 0
    fits = []
    for gi, rows in enumerate(groups.values()):
        pts = [(abs(float(r["load.Fr"])), float(r["R_mean_ohm"])) for r in rows
               if _finite(r.get("load.Fr")) and _finite(r.get("R_mean_ohm"))
               and r["load.Fr"] != 0 and r["R_mean_ohm"] > 0]
        if not pts:
            continue
        pts.sort()
        F, R = np.asarray(pts).T
        color = plt.cm.tab10.colors[gi % 10]
        glabel = sw.label(rows[0], others)
        ax.plot(F, R, "o", color=color, ms=7, mec="k", mew=0.5,
                label="DEM, mean R" + (f" ({glabel})" if glabel else ""))
        drawn += 1
        if len(np.unique(F)) >= 2:
            slope, icpt = np.polyfit(np.log(F), np.log(R), 1)
            Fg = np.geomspace(F.min(), F.max(), 50)
            ax.plot(Fg, np.exp(icpt) * Fg ** slope, "--", color=color, lw=1.2,
                    label=f"fit $R \\propto |F_r|^{{{slope:.3f}}}$" + (" (2 points)" if len(F) == 2 else ""))
            fits.append((glabel, slope, len(F)))
    if not drawn:
        plt.close(fig)
        figs.skipped.append("R_mean against |Fr|: no run has a finite mean resistance.")
        return
    ax.set_xscale("log")
    ax.set_yscale("log")
    from matplotlib.ticker import FuncFormatter
    plain = FuncFormatter(lambda v, _: f"{v:g}")
    for axis in (ax.xaxis, ax.yaxis):
        axis.set_major_formatter(plain)
        axis.set_minor_formatter(plain)
    ax.tick_params(which="minor", labelsize=8)
    ax.set_xlabel("radial load |Fr| [N]")
    ax.set_ylabel("mean resistance R_mean [Ω]")
    ax.grid(True, which="both", alpha=0.25)
    ax.set_title("Mean resistance against the radial load")
    _legend_below(ax)
    caption = ("Mean resistance over each run's statistics window against the radial load, on "
               "log–log axes, with the least-squares power law (the paper: R falls "
               "non-linearly as Fr grows). "
               + " ".join(f"Fitted slope {s:.3f}".replace("-", "−") + f" from {n} runs"
                          + (f" ({g})" if g else "") + "."
                          for g, s, n in fits)
               + " " + sw.describe())
    figs.save(fig, "sweep_resistance_vs_load", "Sweep: R against |Fr|", caption)


def fig_sweep_resistance(sw: Sweep, figs: Figures):
    curves = [(sw.label(row), resistance_series(run)) for row, run in sw.runs if run is not None]
    curves = [(lab, s) for lab, s in curves if s is not None]
    if not curves:
        figs.skipped.append("Sweep R(t): no run recorded a resistance.")
        return
    fig, ax = plt.subplots(figsize=(7.5, 4.4), layout="constrained")
    colors = plt.cm.viridis(np.linspace(0.0, 0.85, len(curves)))
    lo, hi, n_open = np.inf, 0.0, 0
    for (lab, (t, R)), c in zip(curves, colors):
        open_ = ~np.isfinite(R)
        n_open += int(open_.sum())
        Rp = np.where(open_, np.nan, R)
        ax.plot(t * 1e3, Rp, "-", color=c, lw=1.0, label=lab + (f" ({int(open_.sum())} open)"
                                                               if open_.any() else ""))
        f = Rp[np.isfinite(Rp)]
        if len(f):
            lo, hi = min(lo, float(f.min())), max(hi, float(f.max()))
    if lo > 0 and np.isfinite(lo) and hi / lo > 20:
        ax.set_yscale("log")
    ax.set_xlabel("time t [ms]")
    ax.set_ylabel("resistance R [Ω]")
    ax.set_title("Resistance R(t) of each run")
    _legend_below(ax)
    caption = ("Resistance between the rings against time for each run of the sweep (the "
               "paper's Fig. 7)" + (f"; {n_open} open samples (R = ∞) are gaps in the lines"
                                   if n_open else "; no open samples") + ". "
               + sw.describe())
    figs.save(fig, "sweep_resistance", "Sweep: R(t)", caption)


def fig_sweep_spectrum(sw: Sweep, figs: Figures):
    spectra = [(sw.label(row), run, _spectrum(run)) for row, run in sw.runs if run is not None]
    spectra = [x for x in spectra if x[2] is not None]
    if not spectra:
        return
    fig, ax = plt.subplots(figsize=(7.5, 4.2), layout="constrained")
    colors = plt.cm.viridis(np.linspace(0.0, 0.85, len(spectra)))
    kins = [tuple(round(float(run.s(f"kinematics.{k}", 0.0) or 0.0), 6) for k, *_ in KINEMATIC)
            for _, run, _ in spectra]
    same = len(set(kins)) == 1
    kin = spectra[0][1].s("kinematics") if same else None
    lines = same and any(v > 0 for v in kins[0])
    signals = {sp[2] for _, _, sp in spectra}
    for (lab, _, (f, a, signal)), c in zip(spectra, colors):
        keep = f > 0 if lines else np.ones(len(f), bool)
        ax.plot(f[keep], a[keep], "-o", color=c, ms=3, lw=1.0,
                label=lab + ("" if len(signals) == 1 else f" ({signal.split(' ')[0]})"))
    _spectrum_axes(ax, np.concatenate([sp[0] for _, _, sp in spectra]), kin if lines else None)
    ylabel, _ = _signal_label(next(iter(signals)))
    ax.set_ylabel(ylabel if len(signals) == 1 else "amplitude [Ω or S]")
    ax.set_ylim(bottom=0)
    ax.set_title("Amplitude spectra of R(t)")
    _legend_below(ax, 3)
    caption = ("Amplitude spectrum of each run's R(t) over its statistics window"
               + ("; vertical lines: the kinematic frequencies, the same for every run" if lines else
                  ("" if same else "; the kinematic frequencies differ between the runs and "
                   "are not drawn")) + ". " + sw.describe())
    figs.save(fig, "sweep_spectrum", "Sweep: spectra", caption)


def fig_sweep_load_distribution(sw: Sweep, figs: Figures):
    items = [(sw.label(row), run, load_distribution_final(run)) for row, run in sw.runs
             if run is not None]
    items = [x for x in items if x[2] is not None]
    if not items:
        return
    fig, ax = plt.subplots(figsize=(7.5, 5.0), layout="constrained")
    grid = np.linspace(-180, 180, 721)
    colors = plt.cm.viridis(np.linspace(0.0, 0.85, len(items)))
    top = 0.0
    for (lab, run, (psi, Q, t)), c in zip(items, colors):
        ax.plot(psi, Q, "o", color=c, mec="k", mew=0.5, ms=6, label=f"DEM, {lab}")
        top = max(top, float(np.max(Q)))
        laws = theory_laws(run)
        if laws:
            _, Qmax, eps, N, _ = laws[0]
            ax.plot(grid, _theory_curve(grid, Qmax, eps, N), "-", color=c, lw=1.1, alpha=0.8,
                    label=f"rigid-ring theory, {lab}")
            top = max(top, Qmax)
    _psi_axis(ax)
    ax.set_ylabel("ball load Q [N]")
    ax.set_ylim(0, 1.18 * top if top > 0 else 1.0)
    ax.set_title("Load distribution at the end of each run")
    _legend_below(ax)
    caption = ("Ball loads Q(ψ) at the end of each run (points) and the rigid-ring theory for "
               "the same ball positions (lines). "
               + sw.describe())
    figs.save(fig, "sweep_load_distribution", "Sweep: load distributions", caption)


REGIME_STYLE = {"boundary": ("tab:red", "s"), "mixed": ("tab:orange", "D"),
                "full_film": ("tab:blue", "o")}


def fig_sweep_impedance(sw: Sweep, figs: Figures):
    """Lubricated sweeps: |Z| and the phase at the measurement frequency, and the mean film
    parameter, against the varied key (shaft speed, viscosity...), marked by regime."""
    rows = [r for r in sw.rows if _finite(r.get("impedance_ohm"))]
    xk = sw.x_key()
    if not rows or xk is None or not all(_finite(r.get(xk)) for r in rows):
        return
    rows.sort(key=lambda r: float(r[xk]))
    x = np.asarray([float(r[xk]) for r in rows])
    Z = np.asarray([float(r["impedance_ohm"]) for r in rows])
    phase = np.asarray([float(r["phase_deg"]) if _finite(r.get("phase_deg")) else np.nan
                        for r in rows])
    lam = np.asarray([float(r["lambda_mean"]) if _finite(r.get("lambda_mean")) else np.nan
                      for r in rows])
    fig, (az, ap, al) = plt.subplots(3, 1, figsize=(7, 8.2), sharex=True, layout="constrained")
    az.plot(x, Z, "-", color="0.6", lw=1.0)
    ap.plot(x, phase, "-", color="0.6", lw=1.0)
    al.plot(x, lam, "-", color="0.6", lw=1.0)
    for regime, (color, marker) in REGIME_STYLE.items():
        pick = np.asarray([r.get("regime") == regime for r in rows])
        if pick.any():
            label = regime.replace("_", " ")
            az.plot(x[pick], Z[pick], marker, color=color, ms=7, mec="k", mew=0.5, label=label)
            ap.plot(x[pick], phase[pick], marker, color=color, ms=7, mec="k", mew=0.5)
            al.plot(x[pick], lam[pick], marker, color=color, ms=7, mec="k", mew=0.5)
    base = sw.first_run()
    f = base.s("electrical.measurement_frequency_hz") if base else None
    az.set_yscale("log")
    az.set_ylabel("|Z| [Ω]" + (f" at {si(f, 'Hz')}" if f else ""))
    az.legend(title="regime (most contacts)", loc="best")
    az.grid(True, which="both", alpha=0.25)
    ap.set_ylabel("phase [°]")
    ap.set_ylim(-95, 5)
    ap.grid(True, alpha=0.25)
    al.set_yscale("log")
    from matplotlib.ticker import FuncFormatter
    al.yaxis.set_major_formatter(FuncFormatter(lambda v, _: f"{v:g}"))
    # Minor labels at 2, 3 and 5 × 10^n only: all of them would overlap.
    al.yaxis.set_minor_formatter(FuncFormatter(
        lambda v, _: f"{v:g}" if v > 0 and f"{v:e}"[0] in "235" else ""))
    al.set_ylabel("film parameter Λ (mean)")
    for bound in (1.0, 3.0):
        al.axhline(bound, color="0.4", ls=":", lw=1.0)
    al.grid(True, which="both", alpha=0.25)
    if x.min() > 0 and x.max() / x.min() > 20:
        al.set_xscale("log")
    unit = sw.units.get(xk, "")
    al.set_xlabel(f"{xk} [{unit}]" if unit else xk)
    az.set_title("Bearing impedance and lubrication regime")
    caption = ("Impedance of the bearing between the rings at the measurement frequency "
               "(mean |Z| and phase over each run's statistics window) and the mean film "
               "parameter Λ of its loaded contacts (dotted: the boundary and full-film "
               "bounds), against " + xk + "; marker: the regime most contacts are in. "
               + sw.describe())
    figs.save(fig, "sweep_impedance", "Sweep: |Z| and regime", caption)


SWEEP_FIGURES = (fig_sweep_summary, fig_sweep_resistance_vs_load, fig_sweep_impedance,
                 fig_sweep_resistance, fig_sweep_spectrum, fig_sweep_load_distribution)


# ---------------------------------------------------------------------------------------
# HTML

CSS = """
body{font-family:system-ui,-apple-system,"Segoe UI",Roboto,Helvetica,Arial,sans-serif;
  max-width:1100px;margin:2em auto;padding:0 1em;color:#1d2330;line-height:1.45}
h1{font-size:1.6em;margin-bottom:.2em} h2{margin-top:1.6em;border-bottom:1px solid #ccd;
  padding-bottom:.2em} .meta{color:#556;font-size:.92em}
.status{padding:.6em 1em;border-radius:6px;font-weight:600;margin:1em 0}
.status.complete{background:#e3f4e6;border:1px solid #8cc99a}
.status.interrupted,.status.incomplete{background:#fff4d6;border:1px solid #e0bb55}
.status.failed,.status.unknown{background:#fde4e1;border:1px solid #e08a80}
.status .detail{font-weight:400;display:block;margin-top:.3em}
table{border-collapse:collapse;margin:.5em 0;font-size:.92em}
td,th{border:1px solid #ccd;padding:.25em .6em;text-align:left;vertical-align:top}
th{background:#f0f2f6} td.v{font-variant-numeric:tabular-nums}
pre{background:#f6f7f9;border:1px solid #dde;padding:.8em;overflow:auto;max-height:28em;
  font-size:.85em}
figure{margin:1.5em 0;padding:0} figure img{max-width:100%;height:auto;border:1px solid #e4e6ea}
figcaption{font-size:.92em;margin-top:.4em} .notes li{margin:.2em 0}
"""


def _status_block(status: str, error: str | None, detail: str, what: str = "run") -> str:
    words = {"complete": "Complete", "interrupted": "Interrupted: this run is incomplete",
             "failed": "Failed: this run is incomplete",
             "incomplete": f"Incomplete: the {what} did not finish",
             "unknown": "Status unknown"}
    text = f'<div class="status {html.escape(status)}">Status: {html.escape(words.get(status, status))}'
    if error:
        text += f'<span class="detail">Error: {html.escape(str(error))}</span>'
    if detail:
        text += f'<span class="detail">{html.escape(detail)}</span>'
    return text + "</div>"


def _figures_html(figs: Figures, folder: Path) -> str:
    out = []
    for i, item in enumerate(figs.items, 1):
        data = base64.b64encode(item["png"].read_bytes()).decode("ascii")
        svg = item["svg"].relative_to(folder).as_posix()
        out.append(
            f'<figure id="{item["name"]}"><img src="data:image/png;base64,{data}" '
            f'alt="{html.escape(item["title"])}"><figcaption><b>Figure {i}. '
            f'{html.escape(item["title"])}.</b> {html.escape(item["caption"])} '
            f'<span class="meta">(files: {html.escape(item["png"].relative_to(folder).as_posix())}, '
            f'<a href="{html.escape(svg)}">{html.escape(svg)}</a>)</span></figcaption></figure>')
    return "\n".join(out)


def _notes_html(notes: list[str]) -> str:
    if not notes:
        return ""
    return ('<h2>Notes</h2><ul class="notes">' + "".join(f"<li>{html.escape(n)}</li>" for n in notes)
            + "</ul>")


def _table(rows: list[tuple[str, str]]) -> str:
    body = "".join(f"<tr><th>{html.escape(k)}</th><td class=\"v\">{html.escape(v)}</td></tr>"
                   for k, v in rows if v not in (None, ""))
    return f"<table>{body}</table>"


def diagnosis_html(run: Run) -> str:
    """The diagnosis table: each characteristic line, expected and measured, its height
    above the floor, its harmonics and its verdict."""
    d = run.s("diagnosis")
    if not d:
        return ""
    against = bool(d.get("baseline", {}).get("source"))
    head = ("<tr><th>line</th><th>spectrum</th><th>expected [Hz]</th><th>measured [Hz]</th>"
            "<th>SNR [dB]</th><th>harmonics SNR [dB]</th><th>sidebands SNR [dB]</th>"
            + ("<th>rise over baseline [dB]</th><th>impacts timed (signal / envelope)</th>"
               if against else "") + "<th>verdict</th></tr>")
    rows = []
    for name, v in d.get("lines", {}).items():
        if v.get("status") == "unresolved":
            cells = [name, v.get("spectrum", ""), num(v["expected_hz"], 4), "", "", "", ""] + (
                ["", ""] if against else []) + ["unresolved: " + v.get("reason", "")]
        else:
            harm = ", ".join(f"{h['order']}x {num(h['snr_db'], 3)}" for h in v.get("harmonics", [])
                             if h.get("in_range"))
            sb = v.get("sidebands")
            side = (f"−{num(sb['lower'].get('snr_db'), 3)} / +{num(sb['upper'].get('snr_db'), 3)}"
                    if sb else "")
            cells = [name, v.get("spectrum", ""), num(v["expected_hz"], 4), num(v.get("measured_hz"), 4),
                     num(v.get("snr_db"), 3), harm, side]
            if against:
                imp = v.get("impacts", {})
                timed = " / ".join(
                    f"{imp[k]['count']} at {num(imp[k]['frequency_hz'], 4)} Hz, r {num(imp[k]['resultant'], 2)}, "
                    f"p {imp[k]['p_value']:.1e}" for k in ("signal", "envelope") if k in imp)
                cells += [num(v.get("rise_db"), 3), timed]
            verdict = "detected" if v.get("detected") else "not detected"
            cells.append(verdict + (f" ({v['reason']})" if v.get("reason") and not v.get("detected") else ""))
        rows.append("<tr>" + "".join(f"<td>{html.escape(str(c))}</td>" for c in cells) + "</tr>")
    rule = d.get("rule", {})
    return ("<h2>Diagnosis</h2><p>" + html.escape(
        f"Signal: {d.get('signal')} from {si(d.get('from_s'), 's')}, resolution "
        f"{si(d.get('resolution_hz'), 'Hz')}. Rule: {rule.get('text', '')} (threshold "
        f"{rule.get('threshold_db')} dB, harmonic {rule.get('harmonic_threshold_db')} dB)."
        + (f" Baseline: {d['baseline']['source']}." if against else "")
        + " Detected: " + (", ".join(d.get("detected") or []) or "nothing")
        + ". Faults: " + (", ".join(f.replace("_", " ") for f in d.get("faults") or []) or "none") + ".")
        + "</p><table>" + head + "".join(rows) + "</table>")


def summary_rows(run: Run) -> list[tuple[str, str]]:
    s = run.s
    rows = [("Status", run.status + (f" ({s('error')})" if s("error") else ""))]
    if s("time.simulated_s") is not None:
        rows.append(("Simulated time", f"{si(s('time.simulated_s'), 's')} of {si(s('time.requested_s'), 's')}"
                     f" requested, {num(s('time.steps'))} steps"))
    if s("time.dt_s") is not None:
        rows.append(("Time step Δt", f"{si(s('time.dt_s'), 's')} (stable limit "
                     f"{si(s('time.dt_critical_s'), 's')}), {s('time.integrator', '')}"))
    if s("time.settled") is not None and not run.dynamic:
        rows.append(("Settled to equilibrium", num(bool(s("time.settled")))))
    rows.append(("Load, shaft speed", f"Fr = {si(run.Fr, 'N')}, Fx = {si(run.key('load.Fx', 0.0), 'N')}, "
                 f"ω = {num(run.omega)} rad/s"))
    if s("elements.total") is not None:
        rows.append(("Elements", f"{num(s('elements.balls'))} balls, {num(s('elements.cage'))} cage, "
                     f"{num(s('elements.shaft'))} shaft, {num(s('elements.ring_particles'))} ring "
                     f"particles ({num(s('elements.outer_ring_particles'))} outer + "
                     f"{num(s('elements.inner_ring_particles'))} inner): {num(s('elements.total'))}"))
    if s("effects"):
        rows.append(("Effects", ", ".join(map(str, s("effects")))))
    if s("load_distribution.Qmax_N") is not None:
        rows.append(("Qmax, DEM", f"{num(s('load_distribution.Qmax_N'))} N at ψ = "
                     f"{num(s('load_distribution.psi_at_Qmax_deg'), 3)}°, "
                     f"{num(s('load_distribution.loaded_balls'))} loaded balls "
                     f"(t = {si(s('load_distribution.t_s'), 's')})"))
    if s("theory.Qmax_N") is not None:
        rows.append(("Qmax, rigid-ring theory", f"{num(s('theory.Qmax_N'))} N discrete "
                     f"({num(s('theory.loaded_balls'))} loaded balls), "
                     f"{num(s('theory.continuous_Qmax_N'))} N continuous; N = {num(s('theory.N'), 3)}, "
                     f"ε = {num(s('theory.epsilon'), 3)}, δr = {si(s('theory.radial_deflection_m'), 'm')}"))
    if s("theory_effective_law.Qmax_N") is not None:
        rows.append(("Qmax, theory with the measured ball law",
                     f"{num(s('theory_effective_law.Qmax_N'))} N (N = "
                     f"{num(s('theory_effective_law.N'), 4)}, K = {num(s('theory_effective_law.K'), 4)}, "
                     f"rms log error {num(s('theory_effective_law.fit_rms_log'), 3)})"))
    if run.dynamic and s("kinematics.cage_theory_rad_s") is not None:
        rows.append(("Cage speed", f"{num(s('kinematics.cage_rad_s'))} rad/s DEM (from t = "
                     f"{si(s('kinematics.cage_averaged_from_s'), 's')}), "
                     f"{num(s('kinematics.cage_theory_rad_s'))} rad/s theory"))
        rows.append(("Kinematic frequencies", ", ".join(
            f"{lab} {si(s('kinematics.' + k), 'Hz')}" for k, lab in
            (("shaft_hz", "shaft"), ("ftf_hz", "FTF"), ("bpfo_hz", "BPFO"), ("bpfi_hz", "BPFI"),
             ("bsf_hz", "BSF")))))
    if s("electrical") is not None:
        e = lambda k: s("electrical." + k)
        rows.append(("Electrical model", f"{e('model')}, backend {e('backend')}, "
                     f"{num(e('samples'))} samples at {si(e('sample_rate_hz'), 'Hz')}"))
        if e("R_mean_ohm") is not None:
            rows.append(("Resistance R", f"mean {si(e('R_mean_ohm'), 'Ω')}, rms {si(e('R_rms_ohm'), 'Ω')}, "
                         f"std {si(e('R_std_ohm'), 'Ω')}, min {si(e('R_min_ohm'), 'Ω')}, max "
                         f"{si(e('R_max_ohm'), 'Ω')} (from t = {si(e('statistics_from_s'), 's')}, "
                         f"{num(e('samples_in_window'))} samples)"))
        elif e("open"):
            rows.append(("Resistance R", "open circuit throughout the window"))
        rows.append(("Conducting balls, open samples", f"{num(e('conducting_balls_mean'), 3)} on "
                     f"average; {num(e('open_samples'))} open samples"))
        if e("spectrum_peaks_hz"):
            rows.append(("Spectrum peaks", ", ".join(si(p, "Hz") for p in e("spectrum_peaks_hz"))
                         + f" (resolution {si(e('spectrum_resolution_hz'), 'Hz')}, "
                         f"of the {e('spectrum_of')})"))
    if s("timing.wall_s") is not None:
        rows.append(("Timing", f"wall {si(s('timing.wall_s'), 's')}, loop {si(s('timing.loop_s'), 's')}, "
                     f"packing {si(s('timing.packing_s'), 's')}; {big(s('timing.steps_per_s'))} steps/s, "
                     f"{big(s('timing.element_steps_per_s'))} element-steps/s"))
    if s("memory.peak_rss_mb") is not None:
        rows.append(("Peak memory", f"{num(s('memory.peak_rss_mb'), 4)} MB"))
    if s("output.frames") is not None:
        rows.append(("Frames", f"{num(s('output.frames'))} every {si(s('output.frame_interval_s'), 's')}"))
    elif run.h5 is not None:
        rows.append(("Frames in results.h5", num(run.frame_count())))
    return rows


def _status_detail(run: Run) -> str:
    if run.complete:
        return ""
    sim, req = run.s("time.simulated_s"), run.s("time.requested_s")
    parts = []
    if sim is not None and req is not None:
        parts.append(f"It stopped at t = {si(sim, 's')} of the {si(req, 's')} requested.")
    elif run.h5 is not None and run.frame_count():
        parts.append(f"results.h5 holds {run.frame_count()} frames, to t = "
                     f"{si(run.frame_time(run.frame_count() - 1), 's')}.")
    parts.append("The figures show the output written before it stopped.")
    return " ".join(parts)


def _write_html(path: Path, title: str, body: str) -> None:
    text = (f'<!DOCTYPE html>\n<html lang="en"><head><meta charset="utf-8">'
            f'<meta name="viewport" content="width=device-width, initial-scale=1">'
            f"<title>{html.escape(title)}</title><style>{CSS}</style></head>\n<body>\n{body}\n"
            "</body></html>\n")
    part = path.with_name(path.name + ".part")
    part.write_text(text, encoding="utf-8")
    os.replace(part, path)


def _generated() -> str:
    return datetime.datetime.now().astimezone().strftime("%Y-%m-%d %H:%M %Z")


def _clean(folder: Path, names) -> None:
    for name in names:
        for ext in ("png", "svg"):
            (folder / f"{name}.{ext}").unlink(missing_ok=True)


def _make(fn, target, figs: Figures, log) -> None:
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        try:
            fn(target, figs)
        except KeyboardInterrupt:
            raise
        except Exception as e:  # a bug or unexpected data: report it, keep the other figures
            plt.close("all")
            where = traceback.extract_tb(e.__traceback__)[-1]
            msg = f"{fn.__name__[4:]}: {type(e).__name__}: {e} (line {where.lineno})"
            figs.failed.append(msg)
            log(f"warning: figure {msg}", always=True)
    for w in caught:
        log(f"warning: {fn.__name__[4:]}: {w.category.__name__}: {w.message}", always=True)


def _figure_names():
    return ("load_distribution", "load_distribution_time", "history", "model", "resistance", "measured",
            "spectrum", "envelope_spectrum", "von_mises", "sweep_summary", "sweep_resistance_vs_load",
            "sweep_resistance", "sweep_spectrum", "sweep_load_distribution")


def report_run(source, log) -> tuple[Path, Figures]:
    """The report of one run folder (a path, or a Run already open, which stays open)."""
    run = source if isinstance(source, Run) else Run(source)
    folder = run.dir
    figs = Figures(folder / "figures", log)
    _clean(figs.folder, _figure_names())
    for fn in RUN_FIGURES:
        _make(fn, run, figs, log)
    if run.h5_unreadable:
        figs.failed.append("the figures from results.h5: it could not be opened")
        log("warning: figure the figures from results.h5: it could not be opened", always=True)
    title = f"bearingsim report: {run.name}"
    origin = run.s("scene.origin") or (run.h5.attrs.get("scene_origin") if run.h5 is not None else "")
    overrides = run.s("scene.overrides") or []
    body = [f"<h1>{html.escape(title)}</h1>",
            f'<p class="meta">Run folder {html.escape(str(folder.resolve()))}; scene from '
            f"{html.escape(_text(origin) or '?')}"
            + (f", with --set {html.escape(' '.join(map(str, overrides)))}" if overrides else "")
            + f"; report made {_generated()}.</p>",
            _status_block(run.status, run.s("error"), _status_detail(run)),
            f"<p>{html.escape(run.describe())} "
            + html.escape(str(run.key("scene.description") or "")) + "</p>",
            "<h2>Scene</h2><p>The scene as it ran (scene.toml, every default filled in):</p>",
            f"<pre>{html.escape(run.scene_text or '(no scene.toml)')}</pre>",
            "<h2>Summary</h2>", _table(summary_rows(run)), diagnosis_html(run),
            "<h2>Figures</h2>", _figures_html(figs, folder) or "<p>No figure could be made.</p>",
            _notes_html(run.notes + figs.skipped + [f"Figure failed: {m}" for m in figs.failed])]
    if run.summary is not None:
        body.append("<details><summary>summary.json</summary><pre>"
                    + html.escape(json.dumps(run.summary, indent=2)) + "</pre></details>")
    _write_html(folder / "report.html", title, "\n".join(body))
    if run is not source and run.h5 is not None:
        run.h5.close()
    return folder / "report.html", figs


def report_sweep(folder: Path, log) -> tuple[Path, Figures, list]:
    sw = Sweep(folder)
    run_reports, failed = [], []
    for row, run in sw.runs:
        if run is None:
            continue
        path, figs = report_run(run, log)
        run_reports.append((row, path))
        failed += figs.failed
    figs = Figures(folder / "figures", log)
    _clean(figs.folder, _figure_names())
    for fn in SWEEP_FIGURES:
        _make(fn, sw, figs, log)
    complete = bool(sw.table.get("complete")) and all(r.get("status") == "complete" for r in sw.rows)
    status = "complete" if complete else "incomplete"
    base = sw.first_run()
    name = base.name if base else folder.name
    title = f"bearingsim sweep report: {name}"
    bad = [r for r in sw.rows if r.get("status") != "complete"]
    detail = "" if complete else (
        "The sweep stopped early: " + "; ".join(f"{sw.label(r)}: {r.get('status')}" for r in bad)
        + " (a sweep stops at the first run that does not complete)." if bad
        else "The sweep did not finish.")
    units = sw.units
    cols = [c for c in ("status", "Qmax_N", "theory_Qmax_N", "loaded_balls", "R_mean_ohm",
                        "R_std_ohm", "conducting_balls_mean", "open_samples", "cage_rad_s",
                        "wall_s") if any(r.get(c) is not None for r in sw.rows)]
    head = "".join(f"<th>{html.escape(k)}" + (f" [{html.escape(units.get(k, ''))}]" if units.get(k) else "")
                   + "</th>" for k in sw.varied) + "".join(f"<th>{c}</th>" for c in cols) + "<th>report</th>"
    reports = {id(row): path for row, path in run_reports}
    trs = []
    for row, run in sw.runs:
        cells = "".join(f"<td>{html.escape(num(row.get(k)) if _finite(row.get(k)) else str(row.get(k)))}</td>"
                        for k in sw.varied)
        cells += "".join(
            f'<td class="v">{html.escape(num(row.get(c)) if c != "status" else str(row.get(c)))}</td>'
            for c in cols)
        rel = reports.get(id(row))
        cells += (f'<td><a href="{html.escape(rel.relative_to(folder).as_posix())}">'
                  f"{html.escape(str(row.get('folder')))}</a></td>" if rel else "<td>–</td>")
        trs.append(f"<tr>{cells}</tr>")
    body = [f"<h1>{html.escape(title)}</h1>",
            f'<p class="meta">Sweep folder {html.escape(str(folder.resolve()))}; {len(sw.rows)} runs '
            f"varying {html.escape(', '.join(sw.varied))}; report made {_generated()}.</p>",
            _status_block(status, None, detail, "sweep")]
    if base:
        body.append(f"<p>{html.escape(sw.describe())} "
                    f"Each run folder has its own report.html (linked below).</p>")
        body += ["<h2>Scene</h2><p>The scene of the first run (scene.toml; the others differ "
                 f"only in {html.escape(', '.join(sw.varied))}):</p>",
                 f"<pre>{html.escape(base.scene_text or '(no scene.toml)')}</pre>"]
    body += ["<h2>Summary</h2>", f"<table><tr>{head}</tr>{''.join(trs)}</table>",
             "<h2>Figures</h2>", _figures_html(figs, folder) or "<p>No figure could be made.</p>",
             _notes_html(sw.notes + figs.skipped + [f"Figure failed: {m}" for m in figs.failed])]
    _write_html(folder / "report.html", title, "\n".join(body))
    for _, run in sw.runs:
        if run is not None and run.h5 is not None:
            run.h5.close()
    return folder / "report.html", figs, failed


def report_study(folder: Path, quiet: bool) -> int:
    """A study folder: the error-against-time figure (study_plot.py) beside study.md."""
    import_plotting()
    sys.path.insert(0, str(Path(__file__).resolve().parent))
    import study_plot  # noqa: E402 (beside this script)
    try:
        paths = study_plot.plot_study(folder, plt)
    except (OSError, ValueError, KeyError) as e:
        print(f"{PROG}: {folder}/study.json: {e}", file=sys.stderr)
        return EXIT_BAD_INPUT
    if not quiet:
        print(f"{PROG}: wrote {', '.join(str(p) for p in paths)}")
    return EXIT_OK


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(
        prog=PROG, description="Figures (PNG, SVG) and a self-contained HTML report from the "
        "output folder of `bearingsim run` or `bearingsim sweep`.")
    parser.add_argument("dir", metavar="DIR", help="run folder (summary.json, results.h5, "
                        "scene.toml) or sweep folder (sweep.json)")
    parser.add_argument("--quiet", "-q", action="store_true", help="print nothing but warnings "
                        "and errors")
    args = parser.parse_args(argv)
    folder = Path(args.dir)
    if not folder.is_dir():
        print(f"{PROG}: {folder}: no such folder", file=sys.stderr)
        return EXIT_BAD_INPUT
    is_sweep = (folder / "sweep.json").exists()
    if (folder / "study.json").exists():
        return report_study(folder, args.quiet)
    if not is_sweep and not any((folder / f).exists() for f in ("summary.json", "results.h5")):
        print(f"{PROG}: {folder}: not a bearingsim output folder (no summary.json, results.h5 "
              "or sweep.json)", file=sys.stderr)
        return EXIT_BAD_INPUT
    import_plotting()
    start = time.monotonic()

    def log(msg: str, always: bool = False) -> None:
        if always or not args.quiet:
            print(f"{PROG}: {msg}", file=sys.stderr)

    try:
        if is_sweep:
            path, figs, failed = report_sweep(folder, log)
            failed = failed + figs.failed
        else:
            path, figs = report_run(folder, log)
            failed = figs.failed
    except BadInput as e:
        print(f"{PROG}: {e}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except KeyboardInterrupt:
        print(f"{PROG}: interrupted", file=sys.stderr)
        return EXIT_INTERRUPTED
    if not args.quiet:
        print(f"{PROG}: wrote {path} ({len(figs.items)} figures in {figs.folder}, "
              f"{time.monotonic() - start:.1f} s)")
    return EXIT_FIGURE_FAILED if failed else EXIT_OK


if __name__ == "__main__":
    sys.exit(main())
