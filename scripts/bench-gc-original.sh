#!/usr/bin/env bash
# GC training steps per second, the original Python OPOF and opof-host side by side, on
# Maze2D[5] with GC's defaults (latent 512), 2 planner workers and one torch thread.
# Each side trains twice, to WARM + STEPS and to WARM + 2·STEPS planner results, and
# the difference of the two wall times is the time of STEPS training steps (one step
# per result once the 1000-result warm-up buffer is full); the start-up, the warm-up
# and the evaluations at both ends cancel out.
#
#   scripts/bench-gc-original.sh VENV [STEPS]
#
# VENV is a virtual environment with the original installed:
#   apt-get install swig; python3 -m venv VENV
#   VENV/bin/pip install opof opof-grid2d "numpy<2" "pandas<3" "setuptools<81" "ConfigSpace<1"
# opof-host is target/release/opof-host (cargo build --release). STEPS defaults to 1000.
set -euo pipefail

venv=${1:?usage: scripts/bench-gc-original.sh VENV [STEPS]}
steps=${2:-1000}
warm=1000
root="$(cd "$(dirname "$0")/.." && pwd)"
host="$root/target/release/opof-host"
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT

seconds() { # COMMAND...: the wall seconds it takes
    local start end
    start=$(date +%s.%N)
    "$@" >/dev/null 2>&1
    end=$(date +%s.%N)
    python3 -c "print($end - $start)"
}

original() { # ITERATIONS
    OPOF_CONCURRENCY=2 "$venv/bin/python" - "$1" <<'PY'
import sys, torch
from opof.algorithms import GC
from opof_grid2d.domains import Maze2D
torch.set_num_threads(1)
iterations = int(sys.argv[1])
GC(Maze2D(5), iterations=iterations, eval_interval=10**9)()
PY
}

ours() { # CALLS
    env -u LD_LIBRARY_PATH "$host" train --domain 'Maze2D[5]' --algo gc --calls "$1" \
        --workers 2 --eval-every 100000000 --quiet --out "$scratch/run-$1"
}

# The original counts training iterations; opof-host counts planner calls, warm-up
# included.
o1=$(seconds original "$steps")
o2=$(seconds original $((2 * steps)))
r1=$(seconds ours $((warm + steps)))
r2=$(seconds ours $((warm + 2 * steps)))
python3 - "$steps" "$o1" "$o2" "$r1" "$r2" <<'PY'
import sys
steps, o1, o2, r1, r2 = int(sys.argv[1]), *map(float, sys.argv[2:])
original, ours = steps / (o2 - o1), steps / (r2 - r1)
print(f"original OPOF: {original:.2f} steps/s ({o1:.1f} s and {o2:.1f} s)")
print(f"opof-host:     {ours:.2f} steps/s ({r1:.1f} s and {r2:.1f} s)")
print(f"ratio:         {ours / original:.2f}")
PY
