#!/usr/bin/env python3
"""The von Mises stress round a crack under the passing balls (docs/studies.md): the outer
ring's particles within a window round the crack, at the four frames when a ball is
nearest to it and on either side, the cracked run above and its twin without the crack
below, the crack drawn. Usage: crack_stress.py CRACK_RUN HEALTHY_RUN OUT.png"""
import math
import sys
import tomllib

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def load(run):
    with h5py.File(f"{run}/results.h5", "r") as f:
        pos = f["/particles/outer_ring/current_position/value"][()]
        vm = f["/particles/outer_ring/von_mises/value"][()]
        t = f["/particles/outer_ring/von_mises/time"][()]
        r = f["/particles/outer_ring/radius"][()]
        psi = f["/observables/ball_psi/value"][()]
        tb = f["/observables/ball_psi/time"][()]
    return pos, vm, t, r, psi, tb


def main(crack_run, healthy_run, out_png):
    scene = tomllib.loads(open(f"{crack_run}/scene.toml", encoding="utf-8").read())
    d = scene["defects"][0]
    Fr, Fx = scene["load"]["Fr"], scene["load"].get("Fx", 0.0)
    load_dir = math.atan2(Fr, Fx)
    pos, vm, t, r, psi, tb = load(crack_run)
    hpos, hvm, ht, _, _, _ = load(healthy_run)
    race = float(np.min(np.hypot(pos[0, :, 0], pos[0, :, 1]) - r))
    rc = race + d["below_surface_m"]
    c = load_dir + math.radians(d["angle_deg"])
    cx, cy = rc * math.cos(c), rc * math.sin(c)
    along = c + math.pi / 2 + math.radians(d.get("orientation_deg", 0.0))
    hx, hy = 0.5 * d["length_m"] * math.cos(along), 0.5 * d["length_m"] * math.sin(along)
    # Frames after the ramps; the ball nearest the crack's ψ in each.
    frames = [k for k in range(len(t)) if t[k] > 0.0016]
    gap = []
    for k in frames:
        j = int(np.argmin(np.abs(tb - t[k])))
        dpsi = np.angle(np.exp(1j * (psi[j] - math.radians(d["angle_deg"]))))
        gap.append(float(np.min(np.abs(dpsi))))
    if not frames:
        sys.exit("no frames after the ramps")
    nearest = frames[int(np.argmin(gap))]
    i0 = frames.index(nearest)
    pick = sorted({frames[max(0, min(len(frames) - 1, i0 + s))] for s in (-4, -2, 0, 2, 4)})
    half = 3.0e-3
    fig, axes = plt.subplots(2, len(pick), figsize=(4.2 * len(pick), 7.4), squeeze=False,
                             layout="constrained")
    vmax = float(np.percentile(vm[pick][:, np.hypot(pos[0, :, 0] - cx, pos[0, :, 1] - cy) < half], 99.5))
    for col, k in enumerate(pick):
        for row, (P, V, T, label) in enumerate(((pos, vm, t, "crack"), (hpos, hvm, ht, "no crack"))):
            kk = int(np.argmin(np.abs(T - t[k])))
            ax = axes[row][col]
            m = np.hypot(P[kk, :, 0] - cx, P[kk, :, 1] - cy) < half
            sc = ax.scatter((P[kk, m, 0] - cx) * 1e3, (P[kk, m, 1] - cy) * 1e3, c=V[kk, m] / 1e6,
                            s=9, cmap="inferno", vmin=0, vmax=vmax / 1e6, linewidths=0)
            if row == 0:
                ax.plot([-hx * 1e3, hx * 1e3], [-hy * 1e3, hy * 1e3], color="cyan", lw=2)
            ax.set_aspect("equal")
            ax.set_xlim(-half * 1e3, half * 1e3)
            ax.set_ylim(-half * 1e3, half * 1e3)
            j = int(np.argmin(np.abs(tb - t[k])))
            dpsi = np.degrees(np.min(np.abs(np.angle(np.exp(1j * (psi[j] - math.radians(d["angle_deg"])))))))
            ax.set_title(f"{label}, t = {t[k] * 1e3:.2f} ms\nnearest ball {dpsi:.1f}° from the crack",
                         fontsize=9)
            ax.set_xlabel("x − crack centre [mm]")
            ax.set_ylabel("y − crack centre [mm]")
    fig.colorbar(sc, ax=axes, label="von Mises [MPa]", shrink=0.8)
    fig.suptitle(f"Outer ring round a {d['length_m'] * 1e3:.1f} mm crack, "
                 f"{d['below_surface_m'] * 1e3:.2f} mm below the race (cyan), under the passing balls")
    fig.savefig(out_png, dpi=110)
    print(f"wrote {out_png}: frames at {', '.join(f'{t[k] * 1e3:.2f}' for k in pick)} ms")


if __name__ == "__main__":
    main(*sys.argv[1:4])
