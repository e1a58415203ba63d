#!/usr/bin/env python3
"""One line of a hover run's result.json (bench/hover/held.sh, xz.sh): FR volume and nodes,
the gamma^N level volumes, sweeps and the memory estimate.

    /usr/bin/python3 bench/hover/summary.py RUN
"""
import json
import sys

r = json.load(open(sys.argv[1] + "/result.json"))
s = r["sets"]
levels = " / ".join(f"{l['volume']:.4f}" for l in s["levels"])
print(f"FR volume {s['fr']['volume']:.4f}, FR nodes {s['fr']['count']}, levels {levels}, "
      f"sweeps {r['solver']['sweeps']}, estimate {r['memory_estimate_bytes'] / 1e9:.3f} GB")
