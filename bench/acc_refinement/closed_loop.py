"""Closed loop of ACC's sound inner controller on the exact flow (bench/README.md, "The sound
bracket on acc-fine").

Usage: /usr/bin/python3 bench/acc_refinement/closed_loop.py RUN [BASE_RUN]
From the corners, edge midpoints and centres of RUN's inner cells that BASE_RUN (a run on the
same grid) does not have (all inner cells without BASE_RUN), play the inner controller: the
action of the least-N inner cell holding the state (cells closed, within 1e-9), held for its
hold count, on the exact flow Δs' = Δv, Δv' = −u. A run fails if |Δs| exceeds 10 at any time
of a step (the closed-form maximum over the step), |Δv| leaves 5, the state leaves the inner
cells, or the goal (|Δs|, |Δv| ≤ 0.1 at a sample) takes more than the start cell's N steps.
"""
import sys

import numpy as np

DT, NUM_ACTIONS, DS_MAX, GOAL = 0.1, 21, 10.0, 0.1


def main():
    run = sys.argv[1]
    inner = np.load(run + "/inner.npy")
    policy = np.load(run + "/inner_policy.npy")
    hold = np.load(run + "/inner_hold.npy")
    ns, nv = inner.shape
    h = 2 * DS_MAX / (ns - 1)
    base = np.load(sys.argv[2] + "/inner.npy") if len(sys.argv) > 2 else np.full_like(inner, -1)

    def cell_of(s, v):
        best = None
        i0 = int(np.floor((s + 10) / h - 0.5)), int(np.floor((v + 5) / h - 0.5))
        for i in range(i0[0] - 1, i0[0] + 3):
            for j in range(i0[1] - 1, i0[1] + 3):
                if (0 <= i < ns and 0 <= j < nv and inner[i, j] >= 0
                        and abs(s - (-10 + i * h)) <= h / 2 + 1e-9
                        and abs(v - (-5 + j * h)) <= h / 2 + 1e-9):
                    if best is None or inner[i, j] < inner[best]:
                        best = (i, j)
        return best

    def run_from(s, v):
        n, steps = inner[cell_of(s, v)], 0
        while not (abs(s) <= GOAL and abs(v) <= GOAL):
            c = cell_of(s, v)
            if c is None:
                return "left the inner region"
            u = (2 * policy[c] - (NUM_ACTIONS - 1)) / (NUM_ACTIONS - 1)
            for _ in range(hold[c]):
                times = [0, DT] + ([v / u] if u != 0 and 0 < v / u < DT else [])
                if any(abs(s + v * t - u * t * t / 2) > DS_MAX + 1e-12 for t in times):
                    return "unsafe between samples"
                s, v, steps = s + v * DT - u * DT * DT / 2, v - u * DT, steps + 1
                if abs(v) > 5:
                    return "left the box"
            if steps > n:
                return f"more than N = {n} steps"
        return None

    cells = np.argwhere((inner >= 0) & (base < 0))
    failures = 0
    for i, j in cells:
        for ds in (-0.5, 0, 0.5):
            for dv in (-0.5, 0, 0.5):
                s = np.clip(-10 + i * h + ds * h, -10, 10)
                v = np.clip(-5 + j * h + dv * h, -5, 5)
                why = run_from(s, v)
                if why:
                    failures += 1
                    if failures <= 5:
                        print(f"from ({s}, {v}): {why}")
    print(f"{len(cells)} cells, {9 * len(cells)} runs, {failures} failures")


if __name__ == "__main__":
    main()
