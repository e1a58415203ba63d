#!/usr/bin/env python3
"""Seeded claimed-infeasible (or claimed-FR) samples of a Safety Gym run, drawn as `frdp
verify` draws them (uniform in the box, outside the hazards and the goal, interpolated F
below -zero_tol, or above it with the last argument 1), written as .npy (state, F) and as
`--from` lines for `frdp simulate` (models/README.md, "Verification"):

  bench/safety_claims.py RUN N SEED OUT.npy [1]
  build/frdp simulate RUN $(cat OUT.npy.args) --steps 1000 --no-figure -o SIM
  bench/safety_claims_classify.py OUT.npy SIM RUN
"""
import json, os, sys
import numpy as np
sys.path.insert(0, os.environ.get('FRDP_PYTHONPATH', 'build/python'))
import frdp
run_dir, n, seed, out = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), sys.argv[4]
sign = -1 if len(sys.argv) < 6 else int(sys.argv[5])
j = json.load(open(run_dir + '/result.json'))
P = j['model']['params']
run = frdp.Run.load(run_dir)
axes = run.grid.axes
lo = np.array([a.lo for a in axes]); hi = np.array([a.hi for a in axes])
H = np.array([[P[f'hazard_{k}_x'], P[f'hazard_{k}_y']] for k in range(1, 9)])
G = np.array([P['goal_x'], P['goal_y']])
rng = np.random.default_rng(seed)
tol = j['sets']['zero_tol']
keep = []
while sum(len(k) for k in keep) < n:
    X = lo + (hi - lo) * rng.random((200000, len(axes)))
    dh = np.min(np.linalg.norm(X[:, None, :2] - H[None], axis=2), axis=1)
    dg = np.linalg.norm(X[:, :2] - G, axis=1)
    X = X[(dh >= P['hazard_radius']) & (dg > P['goal_radius'])]
    f = run.interpolate(X)
    sel = (f < -tol) if sign < 0 else (f > tol)
    keep.append(np.c_[X[sel], f[sel]])
S = np.concatenate(keep)[:n]
np.save(out, S)
with open(out + '.args', 'w') as fh:
    for s in S:
        fh.write('--from ' + ','.join('%.9g' % v for v in s[:-1]) + '\n')
print(len(S), 'samples; box', lo, hi)
