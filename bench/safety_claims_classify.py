#!/usr/bin/env python3
"""Outcomes of bench/safety_claims.py samples simulated by `frdp simulate`, by where they lie:
near the box edge, near a hazard, inside the level-1 extents (Wilson 95 % intervals)."""
import sys, json, math, numpy as np, tomllib
S = np.load(sys.argv[1]); d = sys.argv[2]; run = sys.argv[3]
o = np.load(d + '/outcome.npy'); L = np.load(d + '/length.npy')
j = json.load(open(run + '/result.json')); P = j['model']['params']
H = np.array([[P[f'hazard_{k}_x'], P[f'hazard_{k}_y']] for k in range(1, 9)])
ax = j['grid']['axes'] if 'axes' in j['grid'] else j['grid']
hx = (P['arena'] * 2) / (ax[0]['n'] - 1)
print('outcomes', {int(k): int((o == k).sum()) for k in np.unique(o)}, 'cell', hx)
db = np.minimum(P['arena'] - np.abs(S[:, 0]), P['arena'] - np.abs(S[:, 1]))
dh = np.min(np.linalg.norm(S[:, None, :2] - H[None], axis=2), axis=1) - P['hazard_radius']
near_box = db < hx
near_haz = (dh < hx) & ~near_box
other = ~near_box & ~near_haz
for name, m in [('within 1 cell of box edge', near_box), ('within 1 cell of a hazard', near_haz), ('elsewhere', other)]:
    g = (o[m] == 0).sum()
    print(f'{name}: {m.sum()} samples, {g} reach goal ({100*g/max(1,m.sum()):.1f} %)')
for c in [0.5, 1, 2, 3, 5]:
    m = db < c * hx
    print(f'  box band {c} cells: {m.sum()} samples, {(o[m]==0).sum()} goal; outside it {(~m).sum()} samples, {(o[~m]==0).sum()} goal')
# elsewhere goal-reachers
idx = np.where(other & (o == 0))[0]
print('elsewhere goal-reachers (x y th v F db dh):')
for i in idx[:15]: print(np.round(S[i], 3), round(db[i], 3), round(dh[i], 3))
inside = (np.abs(S[:, 0]) <= 1.5) & (np.abs(S[:, 1]) <= 1.5)
for name, m in [('inside the task extents [-1.5,1.5]^2', inside), ('outside (box band 0.5 m)', ~inside)]:
    g = (o[m] == 0).sum(); n = m.sum()
    if n == 0:
        print(f"{name}: 0 samples"); continue
    z = 1.96; p = g / max(n, 1)
    den = 1 + z*z/n; c = (p + z*z/(2*n)) / den; h = z*math.sqrt(p*(1-p)/n + z*z/(4*n*n)) / den
    print(f'{name}: {n} samples, {g} reach goal ({100*p:.1f} %, Wilson [{100*(c-h):.1f}, {100*(c+h):.1f}])')
