#!/usr/bin/env python3
"""Fails if a folder includes a header of a folder it may not use (src/README.md's layers).

    check_layers.py SOURCE_DIR
"""
import os
import re
import sys

# Direct uses per folder (include path prefix); what a used folder uses is allowed too.
USES = {
    "common": [],
    "grid": ["common"],
    "model": ["grid"],
    "models": ["model"],
    "dynamics": ["model", "grid"],
    "solve": ["dynamics"],
    "regions": ["common"],
    "frpi": ["solve", "regions"],
    "baselines": ["solve"],
    "learn": ["model"],
    "control": ["dynamics"],
    "sound": ["model", "grid", "dynamics"],
    "plots": ["model", "grid"],
    "io": ["common"],
    "safety": ["common"],
    "check": ["plots", "regions", "io"],
    "verify": ["frpi", "solve", "regions", "control", "sound"],
    "analysis": ["check", "verify", "frpi", "baselines", "learn", "control", "plots", "io",
                 "models", "sound", "safety"],
    "distributed": ["analysis"],
    "cli": ["analysis", "distributed"],
    "python": ["analysis"],
}
FOLDER_OF = {name: os.path.join("src", name) for name in USES}
FOLDER_OF.update({"models": "models", "plots": "plots", "verify": "verify",
                  "python": os.path.join("python", "src")})


def closure(name, seen=None):
    seen = set() if seen is None else seen
    for u in USES[name]:
        if u not in seen:
            seen.add(u)
            closure(u, seen)
    return seen


root = sys.argv[1]
include = re.compile(r'#include "([a-z_]+)/')
bad = []
for name, folder in FOLDER_OF.items():
    allowed = closure(name) | {name}
    for dirpath, _, files in os.walk(os.path.join(root, folder)):
        for f in files:
            if not f.endswith((".h", ".cpp", ".inc")):
                continue
            path = os.path.join(dirpath, f)
            for n, line in enumerate(open(path, encoding="utf-8"), 1):
                m = include.match(line.strip())
                if m and m.group(1) in USES and m.group(1) not in allowed:
                    bad.append(f"{os.path.relpath(path, root)}:{n}: {name}/ includes "
                               f"{m.group(1)}/ (allowed: {', '.join(sorted(allowed))})")
for b in bad:
    print(b)
print(f"layers: {len(bad)} includes against the layering of src/README.md")
sys.exit(1 if bad else 0)
