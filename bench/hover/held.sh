#!/bin/sh
# The hover with held actions (bench/README.md, "Held actions"): quad-hover-safe-N solved with
# continuing goal nodes and --hold K, printing the FR volume, its level volumes, the sweeps,
# wall time and peak RSS against the memory estimate; with --verify, verified (--samples S).
#
#   bench/hover/held.sh N K OUT [--verify [S]]     e.g. bench/hover/held.sh 13 4 /tmp/h13
# N may also be a grid file's path (bench/hover/xz.sh passes its own).
set -eu
[ $# -ge 3 ] || { echo "usage: $0 N K OUT [--verify [SAMPLES]]" >&2; exit 2; }
n=$1 k=$2 out=$3
root=$(cd "$(dirname "$0")/../.." && pwd)
case $n in *[!0-9]*) grid=$n ;; *) grid=quad-hover-safe-$n ;; esac
/usr/bin/time -v "$root/build/frdp" solve quad-hover --grid "$grid" \
  --goal-nodes continue --hold "$k" -o "$out" -q --no-figures 2> "$out.solve.time"
/usr/bin/python3 "$root/bench/hover/summary.py" "$out"
grep -E "Elapsed|Maximum resident" "$out.solve.time"
if [ "${4:-}" = "--verify" ]; then
  /usr/bin/time -v "$root/build/frdp" verify "$out" -q --samples "${5:-1000}" \
    2> "$out.verify.time" || true
  grep -E "Elapsed|Maximum resident" "$out.verify.time"
fi
