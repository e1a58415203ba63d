#!/usr/bin/env python3
"""Where a hover run's FR claims fail: closed-loop outcomes of `frdp simulate` grouped by the
start's speed |(xdot, zdot)| and by quartiles of each axis and of the claimed F.

    build/frdp simulate RUN --samples 4000 --seed 7 --no-figure -o RUN/sim
    /usr/bin/python3 bench/hover/claims_by_speed.py RUN/sim

Reads states.npy (trajectories x steps x 6, the start first), outcome.npy (0 goal, 1
violation, 2 left the box, 3 time out), length.npy (steps taken) and F.npy (the interpolated F
along each trajectory). Also prints how close the failing trajectories came to the goal disc
(radius GOAL_R, the hover's default) at their samples, and how many cross it between two
samples (the straight segment between consecutive sample positions: the disc is met in
continuous time, missed at the sample times the grid problem checks).
"""
import sys

import numpy as np

AXES = ["x", "z", "xdot", "zdot", "theta", "thetadot"]
GOAL_R = 0.001 ** 0.5  # quad-hover's goal_r2 = 0.001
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
    near_misses(S, outcome, np.load(d + "/length.npy"))


def near_misses(S, outcome, length):
    closest, crossing, steps = [], 0, []
    for i in np.flatnonzero(outcome != 0):
        p = S[i, : int(length[i]) + 1, :2]
        a, seg = p[:-1], np.diff(p, axis=0)
        t = np.clip(-(a * seg).sum(1) / np.maximum((seg * seg).sum(1), 1e-300), 0, 1)
        crossing += bool((np.hypot(*(a + t[:, None] * seg).T) < GOAL_R).any())
        closest.append(np.hypot(*p.T).min() / GOAL_R)
        steps.append(int(length[i]))
    if not steps:
        return
    q = np.percentile(closest, [25, 50, 75])
    print(f"failing: closest sample to the goal's centre {q[0]:.2f} / {q[1]:.2f} / {q[2]:.2f} r "
          f"(quartiles), {crossing} of {len(steps)} cross the disc between two samples; "
          f"steps to the failure, median {np.median(steps):g}")


if __name__ == "__main__":
    main(sys.argv[1])
