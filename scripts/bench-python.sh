#!/usr/bin/env bash
# Python domains under opof-host: planner calls per CPU-second of the Python
# RandomWalk2D[5] and of a planner that returns at once, with 1 and 2 workers (the
# CPU counts the host and its Python processes). Run from the repository after
# `cargo build --release`; python3 (or OPOF_PYTHON) needs NumPy.
#   scripts/bench-python.sh [CALLS]
set -euo pipefail
cd "$(dirname "$0")/.."
calls=${1:-100000}
host=target/release/opof-host
cd examples/python-domain
for domain in 'py[instant:Instant]' 'py[random_walk:RandomWalk2D, 5]'; do
    for workers in 1 2; do
        "../../$host" probe --domain "$domain" --calls "$calls" --workers "$workers" --json --quiet |
            python3 -c '
import json, sys
r = json.load(sys.stdin)
print("%-36s workers %d  %9.0f calls/s  %9.0f calls/CPU-s  %6.1f CPU-us/call" % (
    r["domain"], r["workers"], r["calls_per_s"], r["calls_per_cpu_s"], 1e6 / r["calls_per_cpu_s"]))'
    done
done
