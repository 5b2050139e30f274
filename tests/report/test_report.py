#!/usr/bin/env python3
"""Test of the report generator on real output of the CLI (standard library only).

    python3 tests/report/test_report.py BEARINGSIM [REPORT_SCRIPT]

BEARINGSIM is build/bin/bearingsim; REPORT_SCRIPT defaults to apps/report/bearingsim_report.py
next to this file's tree. It makes a small run, a two-load sweep and an interrupted run,
reports on each, and checks the figures (PNG and SVG), report.html (every figure embedded as a
data URI, nothing external, the scene, the summary table, the status) and that nothing was
warned. When the CLI has a `report` subcommand, that is run too. Prints one line per check
and "N passed, M failed"; exit code 0 when all passed, 1 otherwise. About 30 s.
"""

import base64
import json
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

SMALL = ["--set", "rings.particles=3000", "--set", "time.dt=2e-8",
         "--set", "shaft.ramp_start=0.0001", "--set", "shaft.ramp=0.0002"]
SHORT = SMALL + ["--set", "time.duration=0.0006", "--set", "output.snapshots=[0.0005]"]
RUN_FIGURES = ["load_distribution", "load_distribution_time", "history", "model", "resistance",
               "spectrum"]
SWEEP_FIGURES = ["sweep_summary", "sweep_resistance_vs_load", "sweep_resistance",
                 "sweep_spectrum", "sweep_load_distribution"]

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


def run(cmd, timeout=600):  # a guard against hangs, not a timing: a loaded machine is slow
    t0 = time.monotonic()
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)
    return p.returncode, p.stdout, p.stderr, time.monotonic() - t0


def report(script, folder, *extra):
    return run([sys.executable, str(script), str(folder), *extra])


def no_warnings(name, out, err):
    text = out + err
    bad = [line for line in text.splitlines()
           if re.search(r"warning|traceback|error", line, re.IGNORECASE)]
    check(f"{name}: no warnings or errors printed", not bad, "; ".join(bad[:3]))


def check_figures(name, folder, names):
    figs = folder / "figures"
    for n in names:
        png, svg = figs / f"{n}.png", figs / f"{n}.svg"
        ok_png = png.exists() and png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
        ok_svg = svg.exists() and b"<svg" in svg.read_bytes()[:4000]
        check(f"{name}: figures/{n}.png and .svg", ok_png and ok_svg,
              f"png {png.exists()}, svg {svg.exists()}")


def check_html(name, folder, names, status_words):
    path = folder / "report.html"
    if not check(f"{name}: report.html exists", path.exists()):
        return ""
    html = path.read_text(encoding="utf-8")
    for n in names:
        png = folder / "figures" / f"{n}.png"
        if png.exists():
            data = base64.b64encode(png.read_bytes()).decode("ascii")
            check(f"{name}: report.html embeds {n}.png as a data URI",
                  f'src="data:image/png;base64,{data}"' in html)
    sources = re.findall(r'\bsrc="([^"]*)"', html)
    check(f"{name}: every src is a data URI", all(s.startswith("data:") for s in sources),
          str([s[:40] for s in sources if not s.startswith("data:")]))
    external = re.findall(r'<(?:link|script)\b[^>]*(?:href|src)=|url\((?!data:)', html)
    check(f"{name}: no external resources", not external, str(external[:3]))
    figcaps = re.findall(r"<figcaption>(.*?)</figcaption>", html, re.S)
    check(f"{name}: a caption per figure", len(figcaps) == len(re.findall(r"<figure\b", html))
          and len(figcaps) >= len(names), f"{len(figcaps)} captions")
    for word in status_words:
        check(f"{name}: report.html says '{word}'", word.lower() in html.lower())
    return html


def check_run_html(name, folder, status_words):
    html = check_html(name, folder, RUN_FIGURES, status_words)
    if not html:
        return html
    scene = (folder / "scene.toml").read_text(encoding="utf-8")
    pre = re.search(r"<pre>(.*?)</pre>", html, re.S)
    check(f"{name}: the scene in a <pre>",
          pre is not None and "[bearing]" in pre.group(1) and "particles = 3000" in pre.group(1)
          and len(pre.group(1)) >= 0.9 * len(scene))
    table = re.search(r"<table>(.*?)</table>", html, re.S)
    check(f"{name}: the summary table",
          table is not None and all(k in table.group(1) for k in ("Qmax", "Resistance", "Status")))
    caps = re.findall(r"<figcaption>(.*?)</figcaption>", html, re.S)
    summary = json.loads((folder / "summary.json").read_text())
    scene_name = summary["scene"]["name"]
    good = [c for c in caps if scene_name in c.replace("&#x27;", "'") and "Fr = −6 kN" in c
            and "ω = 500 rad/s" in c and "Δt = 20 ns" in c and "3,000 ring particles" in c]
    check(f"{name}: every caption names the scene, Fr, ω, Δt, particles",
          caps and len(good) == len(caps), f"{len(good)} of {len(caps)}")
    return html


def main():
    if len(sys.argv) < 2:
        print("usage: test_report.py BEARINGSIM [REPORT_SCRIPT]", file=sys.stderr)
        return 2
    cli = Path(sys.argv[1]).resolve()
    script = Path(sys.argv[2]).resolve() if len(sys.argv) > 2 else \
        Path(__file__).resolve().parent.parent.parent / "apps" / "report" / "bearingsim_report.py"
    if not cli.exists() or not script.exists():
        print(f"missing: {cli if not cli.exists() else script}", file=sys.stderr)
        return 1
    tmp = Path(tempfile.mkdtemp(prefix="bearingsim-report-test-"))
    t_start = time.monotonic()

    # 1. One short run (makes the 3000-particle packing the other runs reuse).
    one = tmp / "run"
    rc, out, err, dt = run([str(cli), "run", "--quiet", "--out", str(one), *SHORT])
    if check("run: bearingsim run exits 0", rc == 0, err.strip()[-300:]):
        rc, out, err, dt = report(script, one)
        check(f"run: report exits 0 ({dt:.1f} s)", rc == 0, err.strip()[-500:])
        no_warnings("run", out, err)
        check_figures("run", one, RUN_FIGURES)
        check_run_html("run", one, ["complete"])
        # Once the CLI has a `report` subcommand (it execs this script), check that path too.
        probe = subprocess.run([str(cli), "--help"], capture_output=True, text=True)
        if re.search(r"^\s+report\b", probe.stdout + probe.stderr, re.M):
            rc, out, err, dt = run([str(cli), "report", str(one)])
            check(f"run: `bearingsim report DIR` exits 0 ({dt:.1f} s)", rc == 0, err[-300:])
            no_warnings("bearingsim report", out, err)

    # 2. A sweep over two loads.
    sweep = tmp / "sweep"
    rc, out, err, _ = run([str(cli), "sweep", "--quiet", "--vary", "load.Fr=-2000,-6000",
                           "--out", str(sweep), *SHORT])
    if check("sweep: bearingsim sweep exits 0", rc == 0, err.strip()[-300:]):
        rc, out, err, dt = report(script, sweep, "--quiet")
        check(f"sweep: report --quiet exits 0 ({dt:.1f} s)", rc == 0, err.strip()[-500:])
        check("sweep: --quiet prints nothing", not out and not err, (out + err)[-300:])
        check_figures("sweep", sweep, SWEEP_FIGURES)
        html = check_html("sweep", sweep, SWEEP_FIGURES, ["complete", "load.Fr"])
        svg = sweep / "figures" / "sweep_resistance_vs_load.svg"
        check("sweep: the R-vs-|Fr| legend and caption give the fitted slope",
              re.search(r"[Ff]itted slope [-−]?[0-9.]+", html) is not None and svg.exists()
              and re.search(r"fit \$R \\propto \|F_r\|\^\{[-−]?[0-9.]+\}",
                            svg.read_text(encoding="utf-8")) is not None)
        for sub in ("load.Fr=-2000", "load.Fr=-6000"):
            check(f"sweep: {sub}/report.html", (sweep / sub / "report.html").exists()
                  and (sweep / sub / "figures" / "model.png").exists())

    # 3. An interrupted run: SIGINT once the run writes frames.
    inter = tmp / "interrupted"
    p = subprocess.Popen([str(cli), "run", "--quiet", "--out", str(inter), *SMALL,
                          "--set", "time.duration=1.0", "--set", "output.flush_frames=1"],
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 30
    while not (inter / "results.h5").exists() and p.poll() is None and time.monotonic() < deadline:
        time.sleep(0.1)
    time.sleep(2.0)
    p.send_signal(signal.SIGINT)
    try:
        _, err = p.communicate(timeout=30)
    except subprocess.TimeoutExpired:
        p.kill()
        _, err = p.communicate()
    check("interrupted: bearingsim run exits 130", p.returncode == 130, f"{p.returncode} {err[-300:]}")
    summary = inter / "summary.json"
    status = json.loads(summary.read_text()).get("status") if summary.exists() else None
    if check("interrupted: summary status 'interrupted'", status == "interrupted", str(status)):
        rc, out, err, dt = report(script, inter)
        check(f"interrupted: report exits 0 ({dt:.1f} s)", rc == 0, err.strip()[-500:])
        no_warnings("interrupted", out, err)
        check_figures("interrupted", inter, RUN_FIGURES)
        html = check_run_html("interrupted", inter, ["interrupted", "incomplete"])
        check("interrupted: the status block says the run is incomplete",
              re.search(r'class="status interrupted"[^<]*incomplete', html) is not None)

    # 4. A study over the time step: study.png, and a Pareto flag no run contradicts.
    study = tmp / "study"
    rc, out, err, _ = run([str(cli), "study", "--quiet", "--vary", "time.dt=2e-8,5e-8",
                           "--reference", "time.dt=1e-8", "--out", str(study), "--report", *SHORT])
    if check("study: bearingsim study --report exits 0", rc == 0, err.strip()[-300:]):
        check("study: study.png and study.svg", (study / "study.png").exists()
              and (study / "study.svg").exists())
        sys.path.insert(0, str(script.parent))
        import study_plot
        table = study_plot.load_study(study)
        check("study: two runs, at least one on the Pareto front",
              len(table["runs"]) == 2 and any(r["pareto"] for r in table["runs"]))
        check("study: no run on the front is beaten on error and time",
              study_plot.pareto_is_consistent(table))

    # 5. Bad input: exit code 2 and one line.
    empty = tmp / "empty"
    empty.mkdir()
    rc, out, err, _ = report(script, empty)
    check("bad input: a folder without output exits 2", rc == 2 and len(err.strip().splitlines()) == 1,
          f"{rc} {err[-200:]}")
    rc, out, err, _ = report(script, tmp / "does-not-exist")
    check("bad input: a missing folder exits 2", rc == 2, f"{rc} {err[-200:]}")

    elapsed = time.monotonic() - t_start
    print(f"{passed} passed, {failed} failed ({elapsed:.0f} s)")
    if failed:
        print(f"output kept in {tmp}")
    else:
        shutil.rmtree(tmp, ignore_errors=True)
    return 0 if failed == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
