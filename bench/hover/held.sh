#!/bin/sh
# The hover with held actions (bench/README.md, "Held actions"): quad-hover-safe-N solved with
# continuing goal nodes and --hold K, printing the FR volume, its level volumes, the sweeps,
# wall time and peak RSS against the memory estimate; with --verify, verified (--samples S).
#
#   bench/hover/held.sh N K OUT [--verify [S]]     e.g. bench/hover/held.sh 13 4 /tmp/h13
set -eu
[ $# -ge 3 ] || { echo "usage: $0 N K OUT [--verify [SAMPLES]]" >&2; exit 2; }
n=$1 k=$2 out=$3
root=$(cd "$(dirname "$0")/../.." && pwd)
/usr/bin/time -v "$root/build/frdp" solve quad-hover --grid "quad-hover-safe-$n" \
  --goal-nodes continue --hold "$k" -o "$out" -q --no-figures 2> "$out.solve.time"
/usr/bin/python3 - "$out" <<'PY'
import json, sys
r = json.load(open(sys.argv[1] + "/result.json"))
s = r["sets"]
levels = " / ".join(f"{l['volume']:.4f}" for l in s["levels"])
print(f"FR volume {s['fr']['volume']:.4f}, levels {levels}, sweeps {r['solver']['sweeps']}, "
      f"estimate {r['memory_estimate_bytes'] / 1e6:.1f} MB")
PY
grep -E "Elapsed|Maximum resident" "$out.solve.time"
if [ "${4:-}" = "--verify" ]; then
  /usr/bin/time -v "$root/build/frdp" verify "$out" -q --samples "${5:-1000}" \
    2> "$out.verify.time" || true
  grep -E "Elapsed|Maximum resident" "$out.verify.time"
fi
