#!/usr/bin/env python3
"""Where a hover run's FR claims fail: closed-loop outcomes of `frdp simulate` grouped by the
start's speed |(xdot, zdot)| and by quartiles of each axis and of the claimed F.

    build/frdp simulate RUN --samples 4000 --seed 7 --no-figure -o RUN/sim
    /usr/bin/python3 bench/hover/claims_by_speed.py RUN/sim

Reads states.npy (trajectories x steps x 6, the start first), outcome.npy (0 goal, 1
violation, 2 left the box, 3 time out) and F.npy (the interpolated F along each trajectory).
"""
import sys

import numpy as np

AXES = ["x", "z", "xdot", "zdot", "theta", "thetadot"]
SPEEDS = [0, 0.25, 0.5, 0.75, 1.0, 1.5, 2, 3, 4, 5]


def main(d):
    S = np.load(d + "/states.npy")
    outcome = np.load(d + "/outcome.npy")
    F = np.load(d + "/F.npy")
    x0 = S[:, 0, :]
    ok = outcome == 0
    fails = (~ok).sum()
    print(f"{len(ok)} claimed-FR starts: {ok.mean():.4f} reach the goal safely; outcomes "
          f"{dict(zip(*[a.tolist() for a in np.unique(outcome, return_counts=True)]))}")
    speed = np.hypot(x0[:, 2], x0[:, 3])
    print("| speed (m/s) | starts | failing | share of all failures |")
    print("| --- | --- | --- | --- |")
    for lo, hi in zip(SPEEDS[:-1], SPEEDS[1:]):
        m = (speed >= lo) & (speed < hi)
        if m.sum():
            print(f"| {lo:g}–{hi:g} | {m.sum()} | {100 * (1 - ok[m].mean()):.1f} % | "
                  f"{100 * (~ok[m]).sum() / max(fails, 1):.1f} % |")
    print("failing per quartile of |value| (low to high):")
    for name, v in [(a, np.abs(x0[:, i])) for i, a in enumerate(AXES)] + [("F", F[:, 0])]:
        q = np.quantile(v, [0, 0.25, 0.5, 0.75, 1])
        k = np.digitize(v, q[1:-1])
        print(f"  {name:9s}" + "  ".join(
            f"{q[j]:.3g}–{q[j + 1]:.3g}: {100 * (1 - ok[k == j].mean()):.1f} %" for j in range(4)))


if __name__ == "__main__":
    main(sys.argv[1])
