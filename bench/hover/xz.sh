#!/bin/sh
# The hover's position axes refined alone (bench/README.md, "The hover past 21 nodes"): the
# quad-hover-safe-21 grid with N nodes on x and z instead of 21 (the same safe-box rule:
# x, z span +-(0.3 + h/2) with h = 0.6/(N - 2)), xdot, zdot, theta, thetadot as in -21.
# x and z are drift free, so the invariant table and the flows are those of -21; only the
# node arrays grow. AXES="theta=31 xdot=75" refines other axes as well (theta keeps the
# safe-box rule, +-(0.2 + h/2); the velocity axes keep their ranges). Solved with continuing
# goal nodes and --hold K; prints the FR volume, its level volumes, sweeps, wall time and
# peak RSS against the memory estimate.
#
#   bench/hover/xz.sh N K OUT [--verify [S]]     e.g. bench/hover/xz.sh 25 1 /tmp/xz25
set -eu
[ $# -ge 3 ] || { echo "usage: $0 N K OUT [--verify [SAMPLES]]" >&2; exit 2; }
n=$1 k=$2 out=$3
root=$(cd "$(dirname "$0")/../.." && pwd)
grid="$out.grid.toml"
/usr/bin/python3 - "$n" "$root/grids/quad-hover-safe-21.toml" "$grid" "${AXES:-}" <<'PY'
import re, sys
n = int(sys.argv[1]); text = open(sys.argv[2]).read()
nodes = {"x": n, "z": n}
nodes.update((a, int(m)) for a, m in (kv.split("=") for kv in sys.argv[4].split()))
def half(axis, m):  # the safe-box rule on x, z, theta; the velocity axes keep their range
    return {"x": 0.3 + 0.3 / (m - 2), "z": 0.3 + 0.3 / (m - 2),
            "theta": 0.2 + 0.2 / (m - 2)}.get(axis)
for axis, m in nodes.items():
    pat = rf'(name = "{axis}"\nlo = )(\S+)(\nhi = )(\S+)(\nn = )\d+'
    if not re.search(pat, text): sys.exit(f"xz.sh: no axis {axis} in quad-hover-safe-21")
    h = half(axis, m)
    rep = (rf'\g<1>{-h!r}\g<3>{h!r}\g<5>{m}' if h else rf'\g<1>\g<2>\g<3>\g<4>\g<5>{m}')
    text = re.sub(pat, rep, text)
desc = ", ".join(f"{a} {m}" for a, m in nodes.items())
text = re.sub(r'description = ".*"', f'description = "quad-hover-safe-21 with nodes {desc}"', text)
open(sys.argv[3], "w").write(text)
PY
shift 3
exec "$root/bench/hover/held.sh" "$grid" "$k" "$out" "$@"
