"""Where the sound inner region's deficit lies on ACC (README.md, "ACC under refinement").

Usage: /usr/bin/python3 bench/acc_refinement/deficit.py NAME=RUN_DIR ...
(each RUN_DIR a `frdp solve acc --grid G --semantics sound` run on the default box).

The deficit is the area of the exact discrete braking set (verify/acc_exact.h's closed form,
as in table.py) in cells that are not inner. It is split by where it lies, each part given
as area / h, i.e. cells of deficit per unit length of boundary (Δv):
  box edge    the rows Δv = ±5 (the half cells of the box edge);
  goal        cells with |Δs|, |Δv| ≤ 0.3 (the goal box is 0.1 × 0.1);
  wall        a row's deficit below its first inner cell for Δv > 0 (the wall Δs = −10) and
              above its last one for Δv < 0 (Δs = 10);
  braking     the other end of the row (the braking curves), by bands of |Δv|: below 10 h
              (one step moves less than a cell), [10 h, 0.1), then 0.1–0.5, 0.5–1, 1–2, …;
  holes       deficit cells between a row's first and last inner cell.
Per band of the braking part it also prints the deficit in metres per row (its mean) and
the holds and step counts of the row's outermost inner cells; per run, the points
(corners, edge midpoints, centres of every cell) breaking inner ⊆ exact ⊆ outer or lying in
the inner region outside the continuous-time braking set (tube semantics); and, given three
runs or more, a fit deficit = c + a h + e h² (c: the part that does not shrink with h).
"""
import sys

import numpy as np

U_MAX, DS_MAX, DT, BOX_S, BOX_V = 1.0, 10.0, 0.1, 10.0, 5.0


def reach(v):
    """Sampled braking reach from speed |v|: v²/(2u) − u δ²/2 (verify/acc_exact.h)."""
    t = np.abs(v) / U_MAX
    delta = np.abs(t - DT * np.round(t / DT))
    return v**2 / (2 * U_MAX) - U_MAX * delta**2 / 2


def exact_interval(v):
    """The exact set's Δs interval at speed v (empty where lo > hi)."""
    r = reach(v)
    lo = np.where(v < 0, -DS_MAX + r, -DS_MAX)
    hi = np.where(v > 0, DS_MAX - r, DS_MAX)
    return np.maximum(lo, -BOX_S), np.minimum(hi, BOX_S)


def exact_area_per_cell(ns, nv, h, sub=32):
    """The exact set's area in every (clipped) cell, by `sub` midpoint samples of Δv per row
    (exact in Δs)."""
    s = -BOX_S + h * np.arange(ns)
    a = np.maximum(s - h / 2, -BOX_S)[:, None]
    b = np.minimum(s + h / 2, BOX_S)[:, None]
    area = np.zeros((ns, nv))
    v = -BOX_V + h * np.arange(nv)
    vlo, vhi = np.maximum(v - h / 2, -BOX_V), np.minimum(v + h / 2, BOX_V)
    for k in range(sub):
        vk = vlo + (vhi - vlo) * (k + 0.5) / sub
        lo, hi = exact_interval(vk)
        area += np.clip(np.minimum(hi[None, :], b) - np.maximum(lo[None, :], a), 0, None)
    return area * ((vhi - vlo) / sub)[None, :]


def feasible(s, v, continuous=False):
    """verify/acc_exact.h's AccFeasibleDiscrete (or AccFeasibleContinuous) at ACC's defaults."""
    r = v**2 / (2 * U_MAX) if continuous else reach(v)
    return (np.abs(s) <= DS_MAX) & np.where(v >= 0, s + r <= DS_MAX, s - r >= -DS_MAX)


def violations(inner, outer, h):
    """Points (corners, edge midpoints, centres of every cell, clipped to the box) breaking
    inner ⊆ exact ⊆ outer, and inner points outside the continuous-time braking set."""
    ns, nv = inner.shape
    s = (-BOX_S + h * np.arange(ns))[:, None]
    v = (-BOX_V + h * np.arange(nv))[None, :]
    bad = [0, 0, 0]
    for ds in (-0.5, 0, 0.5):
        for dv in (-0.5, 0, 0.5):
            x = np.clip(s + ds * h, -BOX_S, BOX_S)
            y = np.clip(v + dv * h, -BOX_V, BOX_V)
            bad[0] += int(np.count_nonzero((inner >= 0) & ~feasible(x, y)))
            bad[1] += int(np.count_nonzero((outer < 0) & feasible(x, y)))
            bad[2] += int(np.count_nonzero((inner >= 0) & ~feasible(x, y, True)))
    return bad


def bands(h):
    """(label, lo, hi) of the |Δv| bands; the first is where one step moves less than a cell."""
    edges = [0.0, 10 * h, 0.1, 0.5, 1, 2, 3, 4, 5 + h]
    labels = ["< 10h", "10h–0.1", "0.1–0.5", "0.5–1", "1–2", "2–3", "3–4", "4–5"]
    return list(zip(labels, edges[:-1], edges[1:]))


def profile(run):
    inner = np.load(run + "/inner.npy")
    hold = np.load(run + "/inner_hold.npy")
    ns, nv = inner.shape
    h = 2 * BOX_S / (ns - 1)
    s = -BOX_S + h * np.arange(ns)
    v = -BOX_V + h * np.arange(nv)
    area = exact_area_per_cell(ns, nv, h)
    miss = np.where(inner < 0, area, 0.0)
    won = inner >= 0
    first = np.where(won.any(0), won.argmax(0), ns)
    last = np.where(won.any(0), ns - 1 - won[::-1].argmax(0), -1)
    i = np.arange(ns)[:, None]
    below, above = i < first[None, :], i > last[None, :]
    holes = ~below & ~above
    goal = (np.abs(s)[:, None] <= 0.3 + 1e-12) & (np.abs(v)[None, :] <= 0.3 + 1e-12)
    edge = np.zeros_like(won)
    edge[:, [0, nv - 1]] = True
    rest = ~goal & ~edge
    pos = (v > 0)[None, :]
    wall = rest & ((pos & below) | (~pos & above))
    brake = rest & ((pos & above) | (~pos & below))
    parts = {
        "total": miss.sum(),
        "box edge": miss[edge & ~goal].sum(),
        "goal": miss[goal].sum(),
        "wall": miss[wall].sum(),
        "holes": miss[rest & holes].sum(),
    }
    rows = []
    av = np.abs(v)
    for label, a, b in bands(h):
        inband = (av >= a) & (av < b) & (np.arange(nv) > 0) & (np.arange(nv) < nv - 1)
        m = brake & inband[None, :]
        length = inband.sum() * h  # Δv length of the band (both signs)
        # Outermost inner cell on the braking side of each row of the band.
        js = np.nonzero(inband & (last >= 0))[0]
        edge_i = np.where(v[js] > 0, last[js], first[js])
        hs, ns_ = hold[edge_i, js], inner[edge_i, js]
        metres = (miss * m)[:, js].sum(0) / h  # deficit per row in metres (area / row height)
        rows.append((label, miss[m].sum(), length, metres.mean() if len(js) else 0.0,
                     np.bincount(hs, minlength=17)[[1, 2, 4, 8, 16]] / max(len(js), 1),
                     ns_.mean() if len(js) else 0.0))
        parts[f"braking {label}"] = miss[m].sum()
    bad = violations(inner, np.load(run + "/outer.npy"), h)
    return h, parts, rows, bad


def main():
    results = [(name, *profile(run)) for name, run in (a.split("=", 1) for a in sys.argv[1:])]
    names = [r[0] for r in results]
    print("| part (area / h) | " + " | ".join(f"{n} (h = {r[1]:.4g})" for n, r in
                                               zip(names, results)) + " |")
    print("| --- |" + " --- |" * len(results))
    for key in results[0][2]:
        print(f"| {key} | " + " | ".join(f"{r[2][key] / r[1]:.2f}" for r in results) + " |")
    if len(results) >= 3:  # deficit = c + a h + e h²: c is what does not shrink with h
        hs = np.array([r[1] for r in results])
        d = np.array([r[2]["total"] for r in results])
        c, a, e = np.linalg.lstsq(np.stack([hs**0, hs, hs**2], 1), d, rcond=None)[0]
        print(f"\nfit of the deficit: {c:.4f} + {a:.1f} h + {e:.0f} h² "
              f"(a constant {c:.4f} adds {c:.4f} / h to the deficit per h)")
    for name, h, _, rows, bad in results:
        print(f"\n{name}: inner points outside the exact set {bad[0]}, feasible points outside "
              f"the outer region {bad[1]}, inner points outside the continuous-time set {bad[2]}")
        print(f"\n{name} (h = {h:.4g}): braking side by |Δv| band")
        print("| band | area / h | per unit Δv (cells a row) | metres a row | "
              "edge holds 1/2/4/8/16 | edge N |")
        print("| --- | --- | --- | --- | --- | --- |")
        for label, m, length, metres, hs, n in rows:
            print(f"| {label} | {m / h:.2f} | {m / h / max(length, 1e-300):.2f} "
                  f"| {metres:.5f} | {'/'.join(f'{x:.2f}' for x in hs)} | {n:.1f} |")


if __name__ == "__main__":
    main()
