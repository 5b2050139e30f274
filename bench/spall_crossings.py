#!/usr/bin/python3
"""What each ball does in R(t) while it crosses an outer-race spall (docs/studies.md, "Against
the healthy twin"): for a finished run (and, for comparison, its healthy twin or any run of the
same bearing), every crossing of the spall's centre ψ by a ball after the ramps: how many
samples that ball's own path is open (/observables/ball_resistance infinite) within ±0.8 ms, and
the total R's peak over the run's median in the same window; then the total R's spread (its
largest excursion, 99.9 % quantile, standard deviation, over the median) and the number of
excursions beyond the baseline's extreme after a moving average of L samples (the signal
impacts of docs/model.md §11.3 at that window).

Usage: /usr/bin/python3 bench/spall_crossings.py RUN [BASELINE] [--psi-deg 0] [--windows 1,5,9]
The ball ψ is interpolated between frames (every output.interval); R at electrical.sample_rate.
"""
import argparse
import json

import h5py
import numpy as np


def load(folder):
    with h5py.File(f"{folder}/results.h5", "r") as f:
        t = f["/observables/resistance/time"][()]
        r = f["/observables/resistance/value"][()]
        per_ball = f["/observables/ball_resistance/value"][()]
        frame_t = f["/observables/ball_psi/time"][()]
        psi = np.unwrap(f["/observables/ball_psi/value"][()], axis=0)
    summary = json.load(open(f"{folder}/summary.json"))
    psi_t = np.stack([np.interp(t, frame_t, psi[:, b]) for b in range(psi.shape[1])], 1)
    return t, r, per_ball, psi_t, summary


def wrap(a):
    return (a + np.pi) % (2 * np.pi) - np.pi


def crossings(t, r, per_ball, psi_t, psi0, after_s, half_window_s=8e-4):
    rate = 1.0 / (t[1] - t[0])
    half = int(round(half_window_s * rate))
    median = np.median(r[t >= after_s])
    out = []
    for b in range(per_ball.shape[1]):
        w = wrap(psi_t[:, b] - psi0)
        for i in np.where((w[:-1] < 0) & (w[1:] >= 0) & (t[:-1] >= after_s))[0]:
            s = slice(max(i - half, 0), i + half)
            out.append((t[i], b, int(np.sum(~np.isfinite(per_ball[s, b]))), r[s].max() / median - 1))
    return sorted(out), median


def moving_average(x, length):
    if length <= 1:
        return x
    finite = np.where(np.isfinite(x), x, 1e3 * np.nanmax(np.where(np.isfinite(x), x, np.nan)))
    return np.convolve(finite, np.ones(length) / length, mode="valid")


def excursions(x, threshold):
    above = x > threshold
    return int(np.sum(above[1:] & ~above[:-1]) + (1 if above[0] else 0))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("run")
    ap.add_argument("baseline", nargs="?")
    ap.add_argument("--psi-deg", type=float, default=0.0)
    ap.add_argument("--windows", default="1,3,5,9")
    a = ap.parse_args()
    runs = [a.run] + ([a.baseline] if a.baseline else [])
    signals = {}
    for folder in runs:
        t, r, per_ball, psi_t, s = load(folder)
        after = s["diagnosis"]["from_s"]
        cross, median = crossings(t, r, per_ball, psi_t, np.radians(a.psi_deg), after)
        opened = np.array([c[2] for c in cross])
        rise = np.array([c[3] for c in cross])
        x = r[t >= after]
        signals[folder] = x
        print(f"{folder}: median R {median:.4g} ohm; {len(cross)} crossings of psi = "
              f"{a.psi_deg:g} deg")
        print(f"  the crossing ball's path open: {opened.mean():.1f} samples on average "
              f"(min {opened.min()}, max {opened.max()}); crossings with an open path "
              f"{np.sum(opened > 0)}")
        print(f"  total R's peak within the crossing over the median: mean {rise.mean():+.3f}, "
              f"min {rise.min():+.3f}, max {rise.max():+.3f}")
        print(f"  total R over the whole window: largest {x.max() / median - 1:+.3f}, 99.9 % "
              f"{np.quantile(x, 0.999) / median - 1:+.3f}, std {x.std() / median:.3f}")
    if a.baseline:
        x, y = signals[a.run], signals[a.baseline]
        for length in [int(v) for v in a.windows.split(",")]:
            xs, ys = moving_average(x, length), moving_average(y, length)
            print(f"  moving average of {length:2d} samples: baseline extreme "
                  f"{ys.max() / np.median(ys) - 1:+.3f} over its median, excursions of the run "
                  f"beyond it {excursions(xs, ys.max())}")


if __name__ == "__main__":
    main()
