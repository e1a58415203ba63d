#!/usr/bin/python3
"""The NumPy/SciPy reference peer: the ACC risky-Bellman sweep written the way a researcher
would in NumPy/SciPy (vectorised successors, one scipy.sparse matrix per action), timed on
the same grid and in the same run as frdp's fused sweep (bench/frdp_bench), so the ratio is
measured side by side. It also solves to the same residual and compares F with frdp's run,
which makes it an independent check of the answer.

  bench/numpy_peer.py --build build --n0 1001      # acc-fine (1001 x 501)
"""
import argparse, json, os, subprocess, sys, tempfile, time

import numpy as np
import scipy.sparse as sp


def acc_tables(n0, n1, dt=0.1, gamma=0.99, u_max=1.0, na=21):
    # frdp's node formula (lo (n-1-i) + hi i) / (n-1): exact ends, symmetric about 0.
    i0, i1 = np.arange(n0), np.arange(n1)
    ds = (-10.0 * (n0 - 1 - i0) + 10.0 * i0) / (n0 - 1)
    dv = (-5.0 * (n1 - 1 - i1) + 5.0 * i1) / (n1 - 1)
    S, V = np.meshgrid(ds, dv, indexing="ij")
    S, V = S.ravel(), V.ravel()
    N = n0 * n1
    h0, h1 = 20 / (n0 - 1), 10 / (n1 - 1)
    goal_node = (np.abs(S) <= 0.1) & (np.abs(V) <= 0.1)
    P, b = [], []
    for a in range(na):
        u = u_max * (2 * a - (na - 1)) / (na - 1)
        s1 = S + V * dt - u * dt * dt / 2
        v1 = V - u * dt
        viol = (np.abs(s1) > 10) | (np.abs(v1) > 5)
        goal = ~viol & (np.abs(s1) <= 0.1) & (np.abs(v1) <= 0.1)
        inner = ~viol & ~goal
        fa = np.clip((s1 + 10) / h0, 0, n0 - 1)
        fb = np.clip((v1 + 5) / h1, 0, n1 - 1)
        ia = np.minimum(fa.astype(int), n0 - 2)
        ib = np.minimum(fb.astype(int), n1 - 2)
        wa, wb = fa - ia, fb - ib
        rows = np.nonzero(inner)[0]
        cols, vals = [], []
        for da, db, w in ((0, 0, (1 - wa) * (1 - wb)), (1, 0, wa * (1 - wb)),
                          (0, 1, (1 - wa) * wb), (1, 1, wa * wb)):
            cols.append(((ia + da) * n1 + ib + db)[rows])
            vals.append(w[rows])
        P.append(sp.csr_matrix((np.concatenate(vals), (np.tile(rows, 4), np.concatenate(cols))),
                               shape=(N, N)))
        b.append(goal.astype(float) - viol.astype(float))
    return P, np.array(b), goal_node


def sweep(P, b, F, free, gamma):
    Q = np.stack([Pa @ F for Pa in P]) + b
    out = F.copy()
    out[free] = gamma * Q.max(axis=0)[free]
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--build", default="build")
    ap.add_argument("--n0", type=int, default=1001)
    ap.add_argument("--sweeps", type=int, default=10, help="timed sweeps (median reported)")
    ap.add_argument("--solve", action="store_true", help="also solve to 1e-9 and compare F")
    ap.add_argument("--storage", type=int, default=1,
                    help="frdp's node-order sweep for reference: 0 explicit table, "
                         "1 translation invariant (default)")
    args = ap.parse_args()
    n0, n1, gamma = args.n0, args.n0 // 2 + 1, 0.99

    t = time.perf_counter()
    P, b, goal = acc_tables(n0, n1)
    build_s = time.perf_counter() - t
    free = ~goal
    F = np.where(goal, 1.0, 0.0)
    times = []
    for _ in range(args.sweeps):
        t = time.perf_counter()
        F = sweep(P, b, F, free, gamma)
        times.append(time.perf_counter() - t)
    numpy_ms = 1e3 * float(np.median(times))

    # frdp's sweeps in the same run: the column sweep the solver uses (values kept
    # transposed for the whole solve; best SIMD level here), the same with F transposed
    # into columns and back in every sweep, and the node-order sweep for reference.
    bench = os.path.join(args.build, "bench", "frdp_bench")
    names = {f"BM_AccColumnSweep/{n0}/0/0/": "column sweep (solver's layout)",
             f"BM_AccColumnSweep/{n0}/0/1/": "column sweep + transposing F both ways",
             f"BM_AccRiskyBellmanSweep/{n0}/{args.storage}/": "node-order sweep"}
    out = subprocess.run([bench, "--benchmark_filter=" + "|".join(names),
                          "--benchmark_repetitions=5", "--benchmark_format=json"],
                         capture_output=True, text=True, check=True)
    median = {}
    for r in json.loads(out.stdout)["benchmarks"]:
        if r.get("aggregate_name") == "median":
            median[r["run_name"].replace("/real_time", "") + "/"] = (r["real_time"],
                                                                      r.get("label", ""))
    print(f"ACC {n0} x {n1}: successor tables numpy {build_s:.2f} s")
    print(f"one risky-Bellman Jacobi sweep (median): numpy/scipy.sparse {numpy_ms:.1f} ms")
    for key, what in names.items():
        ms, label = median[key]
        print(f"  frdp {what}{' (' + label + ')' if label else ''}: {ms:.1f} ms, "
              f"ratio {numpy_ms / ms:.1f}x")

    if args.solve:
        F = np.where(goal, 1.0, 0.0)
        k = 0
        while True:
            G = sweep(P, b, F, free, gamma)
            k += 1
            r = np.abs(G - F).max()
            F = G
            if r <= 1e-9:
                break
        with tempfile.TemporaryDirectory() as d:
            subprocess.run([os.path.join(args.build, "frdp"), "solve", "acc", "--grid",
                            f"acc-{'fine' if n0 == 1001 else 'coarse'}", "-q", "--no-figures",
                            "--out", d + "/run"], check=True)
            Ff = np.load(d + "/run/F.npy").ravel()
            bound = json.load(open(d + "/run/result.json"))["solver"]["bound"]
        diff = np.abs(Ff - F).max()
        print(f"numpy Jacobi: {k} sweeps to residual {r:.2e}; max |F_numpy - F_frdp| = {diff:.2e} "
              f"(bounds {bound:.1e} + {gamma / (1 - gamma) * r:.1e})")
        return 0 if diff <= bound + gamma / (1 - gamma) * r + 1e-9 else 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
