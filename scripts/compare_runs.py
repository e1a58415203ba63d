#!/usr/bin/env python3
"""compare_runs.py BASE NEW: every .npy under BASE bitwise equal to NEW's, every .json/.csv/.txt
equal apart from timing-like keys and the two directories' own paths (scripts/golden_runs.sh)."""
import sys, os, json, re, filecmp
base, new = sys.argv[1], sys.argv[2]
SKIP = re.compile(r'(seconds|_s$|time|timings|peak|rss|date|path|out$|source_dir|elapsed|wall)')
bad = 0
def strip(o):
    if isinstance(o, str):
        return o.replace(os.path.abspath(new), 'OUT').replace(os.path.abspath(base), 'OUT')
    if isinstance(o, dict):
        return {k: strip(v) for k, v in o.items() if not SKIP.search(k)}
    if isinstance(o, list):
        return [strip(v) for v in o]
    return o
def jdiff(a, b, p=''):
    out = []
    if isinstance(a, dict) and isinstance(b, dict):
        for k in sorted(set(a) | set(b)):
            if k not in a: out.append(f'{p}.{k}: only in new')
            elif k not in b: out.append(f'{p}.{k}: only in base')
            else: out += jdiff(a[k], b[k], p + '.' + k)
    elif isinstance(a, list) and isinstance(b, list) and len(a) == len(b):
        for i, (x, y) in enumerate(zip(a, b)): out += jdiff(x, y, f'{p}[{i}]')
    elif a != b:
        out.append(f'{p}: {str(a)[:80]} != {str(b)[:80]}')
    return out
for root, dirs, files in os.walk(base):
    for f in files:
        pb = os.path.join(root, f); rel = os.path.relpath(pb, base); pn = os.path.join(new, rel)
        if not os.path.exists(pn):
            print('MISSING', rel); bad += 1; continue
        if f.endswith('.npy'):
            if not filecmp.cmp(pb, pn, shallow=False): print('DIFF npy', rel); bad += 1
        elif f.endswith('.json'):
            try:
                d = jdiff(strip(json.load(open(pb))), strip(json.load(open(pn))))
            except Exception as e:
                d = [f'unreadable {e}']
            if d: print('DIFF json', rel, *d[:10], sep='\n   '); bad += 1
        elif f.endswith(('.csv', '.txt')) and 'trace' not in f:
            a = [re.sub(r'[0-9.]+ ?s\b', 'T', l).replace(os.path.abspath(base), 'OUT') for l in open(pb).read().splitlines()]
            b = [re.sub(r'[0-9.]+ ?s\b', 'T', l).replace(os.path.abspath(new), 'OUT') for l in open(pn).read().splitlines()]
            if a != b:
                print('DIFF text', rel); bad += 1
                for x, y in zip(a, b):
                    if x != y: print('   -', x[:120]); print('   +', y[:120]); break
print('compare:', 'IDENTICAL' if not bad else f'{bad} differences')
