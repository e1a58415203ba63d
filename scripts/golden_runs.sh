#!/usr/bin/env bash
# Golden runs for refactorings: every command on ACC, the quadrotor, FrozenLake and the model
# files, written under OUTDIR. Compare two binaries' outputs with scripts/compare_runs.py:
#   scripts/golden_runs.sh OLD/frdp /tmp/old; scripts/golden_runs.sh build/frdp /tmp/new
#   scripts/compare_runs.py /tmp/old /tmp/new        # every .npy bitwise, JSON/text but timings
set -u
f=$(realpath "$1"); o=$2; rm -rf "$o"; mkdir -p "$o"; o=$(realpath "$o")
cd "$(dirname "$0")/.."
"$f" solve acc --grid acc-fine -q -o "$o"/acc-fine >/dev/null 2>&1; echo "acc-fine $?"
"$f" solve acc --grid acc-coarse -q -o "$o"/acc-coarse >/dev/null 2>&1; echo "acc-coarse $?"
"$f" solve quad-hover --grid quad-hover-coarse -q -o "$o"/qh >/dev/null 2>&1; echo "qh $?"
"$f" solve quad-track --grid quad-track-coarse -q -o "$o"/qt >/dev/null 2>&1; echo "qt $?"
"$f" solve frozen-lake -q -o "$o"/fl >/dev/null 2>&1; echo "fl $?"
"$f" solve models/examples/unicycle.toml -q -o "$o"/uni >/dev/null 2>&1; echo "uni $?"
"$f" solve models/examples/acc.toml --grid acc-coarse -q -o "$o"/accfile >/dev/null 2>&1; echo "accfile $?"
"$f" frpi acc --grid acc-coarse -q -o "$o"/frpi >/dev/null 2>&1; echo "frpi $?"
"$f" frpi frozen-lake -q -o "$o"/frpi-fl >/dev/null 2>&1; echo "frpi-fl $?"
"$f" verify "$o"/acc-coarse > "$o"/verify-acc-coarse.txt 2>&1; echo "verify $?"
"$f" verify "$o"/fl > "$o"/verify-fl.txt 2>&1; echo "verify-fl $?"
"$f" check --truth "$o"/acc-coarse --learned "$o"/acc-coarse/F.npy --report "$o"/check.json > "$o"/check.txt 2>&1; echo "check $?"
"$f" learn frozen-lake --learner frpi --episodes 2000 --seed 3 -q -o "$o"/learn >/dev/null 2>&1; echo "learn $?"
"$f" plot "$o"/qh --slice xdot=0.1 --axes x,z -o "$o"/qh-plot > /dev/null 2>&1; echo "plot $?"
"$f" check --truth "$o"/qh --learned "$o"/qh/F.npy --slice xdot=0.1 --slice theta=0.1,zdot=0.2 --report "$o"/check2.json > "$o"/check2.txt 2>&1; echo "check2 $?"
