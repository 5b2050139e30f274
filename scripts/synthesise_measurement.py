#!/usr/bin/env python3
"""A synthetic "measurement" made from a run folder, in the format `bearingsim compare DIR
MEASURED.csv` reads (docs/measurements.md): the run's own R(t) or |Z|(t), scaled, offset and
with Gaussian noise added, at every k-th sample; or the run's impedance spectrum (its one
parallel R-C at the measurement frequency) at given frequencies, scaled, with noise on the
phase. The shipped examples in data/measurements/ were made with it (their first lines say
how). It is an example maker, not a model of any instrument.

    synthesise_measurement.py DIR OUT.csv [--quantity resistance|impedance] [--scale S]
        [--offset O] [--noise SIGMA] [--every K] [--seed N] [--note TEXT]
    synthesise_measurement.py DIR OUT.csv --spectrum F1,F2,... [--scale S] [--phase-noise DEG]
"""

import argparse
import cmath
import json
import math
from pathlib import Path

import h5py
import numpy as np


def time_series(args, out):
    dataset = "/observables/impedance" if args.quantity == "impedance" else "/observables/resistance"
    with h5py.File(Path(args.dir) / "results.h5", "r") as f:
        t = f[dataset + "/time"][:]
        v = f[dataset + "/value"][:]
    v = v[:, 0] if v.ndim == 2 else v
    rng = np.random.default_rng(args.seed)
    rows = [(ti, args.scale * vi + args.offset + args.noise * rng.standard_normal())
            for ti, vi in list(zip(t, v))[::args.every] if math.isfinite(vi)]
    column = "impedance_ohm" if args.quantity == "impedance" else "resistance_ohm"
    out.write(f"time_s,{column}\n")
    for ti, vi in rows:
        out.write(f"{ti!r},{vi!r}\n")


def spectrum(args, out):
    e = json.loads((Path(args.dir) / "summary.json").read_text())["electrical"]
    z0 = cmath.rect(e["impedance_ohm"], math.radians(e["phase_deg"]))
    y0 = 1 / z0
    f0 = e["measurement_frequency_hz"]
    G, C = y0.real, y0.imag / (2 * math.pi * f0)
    rng = np.random.default_rng(args.seed)
    out.write("frequency_hz,impedance_ohm,phase_deg\n")
    for f in (float(x) for x in args.spectrum.split(",")):
        z = 1 / complex(G, 2 * math.pi * f * C)
        phase = max(-90.0, min(90.0, math.degrees(cmath.phase(z)) + args.phase_noise * rng.standard_normal()))
        out.write(f"{f!r},{args.scale * abs(z)!r},{phase!r}\n")


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("dir")
    p.add_argument("out")
    p.add_argument("--quantity", choices=("resistance", "impedance"), default="resistance")
    p.add_argument("--scale", type=float, default=1.0)
    p.add_argument("--offset", type=float, default=0.0)
    p.add_argument("--noise", type=float, default=0.0, help="standard deviation [ohm]")
    p.add_argument("--every", type=int, default=1)
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--spectrum", help="comma-separated frequencies [Hz]")
    p.add_argument("--phase-noise", type=float, default=0.0, help="standard deviation [deg]")
    p.add_argument("--note", action="append", default=[], help="a header comment line")
    args = p.parse_args()
    with open(args.out, "w") as out:
        out.write("# SYNTHETIC, not a measurement: made by scripts/synthesise_measurement.py from "
                  "the run folder below\n")
        for line in args.note:
            out.write(f"# {line}\n")
        if args.spectrum:
            out.write(f"# the run's parallel R-C at its measurement frequency, |Z| x {args.scale}, "
                      f"phase noise sigma {args.phase_noise} deg (seed {args.seed})\n")
        else:
            out.write(f"# the run's {args.quantity} x {args.scale} + {args.offset} ohm + Gaussian noise "
                      f"sigma {args.noise} ohm (seed {args.seed}), every {args.every}. sample\n")
        (spectrum if args.spectrum else time_series)(args, out)


if __name__ == "__main__":
    main()
