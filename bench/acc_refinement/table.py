"""The ACC refinement table of README.md ("ACC under refinement").

Usage: /usr/bin/python3 bench/acc_refinement/table.py NAME=RUN_DIR ...
(each RUN_DIR a `frdp solve acc --grid G --semantics sound` run). Prints one Markdown row
per run: h, u_max dt / h, inner, outer, undecided, undecided / h, and the inner region's
deficit and the outer region's excess over the area of the exact discrete braking set
(verify/acc_exact.h's closed form at ACC's defaults, integrated here over dv).
"""
import json
import sys

import numpy as np

U_MAX, DS_MAX, DT = 1.0, 10.0, 0.1


def exact_area():
    # x is discrete-time feasible iff ds ≤ ds_max − (v²/(2u) − u δ²/2), δ the distance from
    # v/u to dt·ℤ (mirrored for v < 0), and ds ≥ −ds_max.
    v = np.linspace(0.0, 5.0, 2_000_001)
    t = v / U_MAX
    delta = np.abs(t - DT * np.round(t / DT))
    reach = v**2 / (2 * U_MAX) - U_MAX * delta**2 / 2
    width = np.clip(2 * DS_MAX - reach, 0.0, 2 * DS_MAX)
    return 2 * np.trapz(width, v)


def main():
    exact = exact_area()
    print(f"exact discrete braking set area: {exact:.4f}")
    print("| grid | h | u_max dt / h | inner | outer | undecided | undecided / h "
          "| exact − inner | outer − exact |")
    for arg in sys.argv[1:]:
        name, run = arg.split("=", 1)
        s = json.load(open(run + "/result.json"))["sound"]
        h = 2 * DS_MAX / (np.load(run + "/outer.npy").shape[0] - 1)
        i, o, u = s["inner"]["volume"], s["outer"]["volume"], s["undecided"]["volume"]
        print(f"| {name} | {h:.4g} | {U_MAX * DT / h:.3g} | {i:.3f} | {o:.3f} | {u:.3f} "
              f"| {u / h:.0f} | {exact - i:.3f} | {o - exact:.3f} |")


if __name__ == "__main__":
    main()
