#!/usr/bin/env bash
# Times AVL 3.52 (through optvl) and formation_drag on the same cases in one
# run, on this machine. Needs a Python with optvl: set AVL_PYTHON to a
# venv's python (`python3 -m venv V && V/bin/pip install optvl numpy`).
set -euo pipefail
cd "$(dirname "$0")/../.."
py=${AVL_PYTHON:?set AVL_PYTHON to a python with optvl (python3 -m venv V && V/bin/pip install optvl numpy)}
out=$(mktemp -d)
# optvl copies its library into a temporary package next to sys.path[0]:
# run it from a directory of its own.
(cd "$out" && "$py" "$OLDPWD/tests/avl/avl_reference.py" --out "$out/avl.json" > /dev/null 2>&1)
"$py" - "$out/avl.json" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
for k in ("e_timing_1x120", "e_timing_5x100_V"):
    t = d[k]
    print(f"AVL {k[9:]}: first solve {1e3*t['median_solve_only_first_s']:.2f} ms "
          f"(+ {1e3*t['median_load_s']:.1f} ms load), new alpha {1e3*t['median_new_alpha_s']:.2f} ms")
PY
cargo bench --bench solve 2>&1 | awk '/^[0-9]x/ {name=$0} /time:/ {sub(/^ +/, "", name); sub(/ +time:.*/, "", name); print "formation_drag " name ": " $0}' | sed 's/ \+/ /g'
rm -rf "$out"
