#!/bin/sh
# The hover with its z axis graded towards the goal (bench/README.md, "z graded towards the
# goal"): quad-hover-safe-N with `grade = {at = 0.0, ratio = R}` added to the z axis, solved
# with continuing goal nodes and, with --verify, verified.
#
#   bench/hover/graded_z.sh N R OUT [--verify]     e.g. bench/hover/graded_z.sh 13 3 /tmp/z13
set -eu
[ $# -ge 3 ] || { echo "usage: $0 N RATIO OUT [--verify]" >&2; exit 2; }
n=$1 ratio=$2 out=$3
root=$(cd "$(dirname "$0")/../.." && pwd)
src="$root/grids/quad-hover-safe-$n.toml"
[ -f "$src" ] || { echo "$0: no grid $src" >&2; exit 2; }
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
grid="$dir/quad-hover-safe-$n-z-graded-$ratio.toml"
# The z axis is the second [[axis]]: its grade line goes after its `n = ` line.
awk -v r="$ratio" '/^\[\[axis\]\]/ { k++ } { print } k == 2 && /^n = / { print "grade = {at = 0.0, ratio = " r "}" }' \
  "$src" > "$grid"
/usr/bin/time -v "$root/build/frdp" solve quad-hover --grid "$grid" --goal-nodes continue \
  -o "$out" -q --no-figures 2> "$out.solve.time"
grep -E "Elapsed|Maximum resident" "$out.solve.time"
if [ "${4:-}" = "--verify" ]; then
  /usr/bin/time -v "$root/build/frdp" verify "$out" -q 2> "$out.verify.time" || true
  grep -E "Elapsed|Maximum resident" "$out.verify.time"
fi
