#!/usr/bin/env bash
# End-to-end runs over grid sizes: wall time, sweeps, peak memory (GNU time's max RSS) and the
# FR-region volume, for ACC (2-D, multilinear) and the quadrotor hover (6-D, simplex).
# Writes bench/results/scaling.csv and bench/results/scaling.svg, and prints the table.
#   bench/scaling.sh [--with-fine] [BUILD_DIR]
# --with-fine adds quad-hover on grids/quad-hover-fine (85.8 M nodes; ~3 min, ~5 GB).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
fine=0
if [ "${1:-}" = "--with-fine" ]; then fine=1; shift; fi
build=${1:-$here/../build}
frdp=$build/frdp
out=$here/results
mkdir -p "$out"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
csv=$out/scaling.csv
echo "model,grid,nodes,actions,successors_s,solve_s,total_s,sweeps,peak_rss_mb,fr_volume,fr_count" >"$csv"

run() {  # model grid_file label
  local model=$1 grid=$2 label=$3
  /usr/bin/time -f "%M" -o "$tmp/rss" "$frdp" solve "$model" --grid "$grid" --no-figures -q \
    --out "$tmp/run" >/dev/null
  /usr/bin/python3 - "$tmp/run/result.json" "$(cat "$tmp/rss")" "$model" "$label" >>"$csv" <<'PY'
import json, sys
j = json.load(open(sys.argv[1])); rss = int(sys.argv[2]) / 1024
t = j["timings"]; s = j["sets"]["fr"]
print(f'{sys.argv[3]},{sys.argv[4]},{j["grid"]["nodes"]},{len(j["actions"])},{t["successors_s"]:.3f},'
      f'{t["solve_s"]:.3f},{t["total_s"]:.3f},{j["solver"]["sweeps"]},{rss:.0f},{s["volume"]:.5g},{s["count"]}')
PY
}

for n in 101 201 401 1001 2001; do
  m=$(( (n - 1) / 2 + 1 ))
  printf 'model = "acc"\n[[axis]]\nname = "ds"\nn = %d\n[[axis]]\nname = "dv"\nn = %d\n' "$n" "$m" >"$tmp/g.toml"
  run acc "$tmp/g.toml" "acc-${n}x${m}"
done
for n in 5 7 9 11; do
  {
    echo 'model = "quad-hover"'; echo 'interpolation = "simplex"'
    for a in x z xdot zdot theta thetadot; do printf '[[axis]]\nname = "%s"\nn = %d\n' "$a" "$n"; done
  } >"$tmp/g.toml"
  run quad-hover "$tmp/g.toml" "quad-hover-${n}^6"
done
if ((fine)); then run quad-hover quad-hover-fine "quad-hover-fine"; fi
column -s, -t "$csv"
"$build/bench/frdp_scaling_plot" "$csv" "$out/scaling.svg"
echo "wrote $csv and $out/scaling.svg"
