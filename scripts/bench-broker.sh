#!/usr/bin/env bash
# Benchmarks brokered planner calls on this machine, with a nats-server of its own on
# 127.0.0.1 and worker processes started here:
#  1. throughput: a fixture planner that sleeps 50 ms (I/O-bound, so that many worker
#     slots fit on few cores), with 1 to 64 slots over 1 to 4 worker processes,
#     against the ideal slots / 0.05 s;
#  2. overhead: RandomWalk2D[5] with one call in flight, through the broker against
#     --isolate (the same worker process per call, reached by pipes);
#  3. the learner: GC and SMAC training on the sleeping fixture with 64 slots;
#  4. latency: the sleeping fixture at 8 and 32 slots, with the host and the workers
#     behind a proxy that delays every byte by 10 ms each way (a 20 ms round trip;
#     scripts/lib/delay_proxy.py), against the same without the proxy.
# Prints a Markdown report; with "latency" as the second argument, only part 4. Needs the release build of the host, grid2d, the fixture,
# random, smac and gc:
#   cargo build --release -p opof-host -p opof-grid2d -p opof-fixture-faulty \
#       -p opof-random -p opof-smac -p opof-gc
#   scripts/bench-broker.sh [SECONDS_PER_MEASUREMENT] [latency]
set -euo pipefail
seconds="${1:-10}"
only="${2:-}"
root="$(cd "$(dirname "$0")/.." && pwd)"
host="$root/target/release/opof-host"
[ -x "$host" ] || { echo "build the release host first (see the header)" >&2; exit 1; }
server="$(command -v nats-server || echo /usr/sbin/nats-server)"
work="$(mktemp -d)"
workers=()
cleanup() {
    for pid in "${workers[@]}"; do kill "$pid" 2>/dev/null || true; done
    [ -f "$work/pid" ] && kill "$(cat "$work/pid")" 2>/dev/null || true
    rm -rf "$work"
}
trap cleanup EXIT
"$server" -a 127.0.0.1 -p -1 -js -sd "$work/store" --ports_file_dir "$work" -P "$work/pid" \
    >"$work/server.log" 2>&1 &
for _ in $(seq 100); do ls "$work"/*.ports >/dev/null 2>&1 && break; sleep 0.05; done
url="$(python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["nats"][0])' "$work"/*.ports)"
export OPOF_REGISTRY="$work/no-registry"

start_workers() { # processes slots-each [broker URL]
    workers=()
    for i in $(seq "$1"); do
        "$host" --quiet worker --broker "${3:-$url}" --slots "$2" >"$work/worker-$i.log" 2>&1 &
        workers+=("$!")
    done
    for i in $(seq "$1"); do
        for _ in $(seq 200); do grep -q "slot(s) for" "$work/worker-$i.log" && break; sleep 0.05; done
        grep -q "slot(s) for" "$work/worker-$i.log" || { cat "$work/worker-$i.log" >&2; exit 1; }
    done
}
stop_workers() {
    for pid in "${workers[@]}"; do kill "$pid" 2>/dev/null || true; done
    for pid in "${workers[@]}"; do wait "$pid" 2>/dev/null || true; done
    workers=()
}
field() { python3 -c 'import json,sys; d=json.loads(sys.stdin.read()); v=d
for k in sys.argv[1].split("."): v=v[k]
print(v)' "$1"; }

echo "# Brokered planner calls"
echo
echo "$(date -u +%Y-%m-%d), $(nproc) cores, $(uname -m), nats-server $("$server" --version | grep -oE 'v[0-9]+\.[0-9.]+'), commit $(git -C "$root" rev-parse --short HEAD)"
echo "Command: \`scripts/bench-broker.sh $seconds${only:+ $only}\`"
echo

latency() {
    echo "## Latency: a planner that sleeps 50 ms, behind a 20 ms round trip"
    echo
    echo "The host and the workers reach the server through a proxy that delays every byte"
    echo "by 10 ms each way; in flight, as by default, twice the slots."
    echo
    echo "| slots | round trip | calls | calls/s | of the same without delay |"
    echo "|---:|---|---:|---:|---:|"
    local port proxy slots calls report rate base
    port="$(python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')"
    python3 "$root/scripts/lib/delay_proxy.py" "$port" "${url#nats://}" 10 &
    proxy=$!
    sleep 0.5
    for slots in 8 32; do
        calls=$((slots * 20 * seconds))
        base=""
        for broker in "$url" "nats://127.0.0.1:$port"; do
            start_workers 1 "$slots" "$broker"
            report="$("$host" --quiet probe --domain 'Faulty[every=0, sleep_ms=50]' \
                --calls "$calls" --broker "$broker" --json)"
            stop_workers
            rate="$(field calls_per_s <<<"$report")"
            if [ -z "$base" ]; then
                base="$rate"
                python3 -c "print(f'| $slots | none | $calls | {$rate:.0f} | |')"
            else
                python3 -c "print(f'| $slots | 20 ms | $calls | {$rate:.0f} | {$rate / $base * 100:.1f} % |')"
            fi
        done
    done
    kill "$proxy" 2>/dev/null || true
    echo
}
if [ "$only" = latency ]; then
    latency
    exit 0
fi

echo "## Throughput: a planner that sleeps 50 ms"
echo
echo "In flight: twice the slots (a call running and one fetched ahead per slot). The last column is"
echo "the time a call spends outside the planner, waiting at the server for a slot included."
echo
echo "| slots | worker processes | calls | calls/s | ideal | of ideal | outside the planner, ms/call |"
echo "|---:|---:|---:|---:|---:|---:|---:|"
for setting in "1 1" "4 1" "4 4" "16 2" "16 4" "64 4" "64 1"; do
    read -r slots processes <<<"$setting"
    start_workers "$processes" $((slots / processes))
    calls=$((slots * 20 * seconds))
    report="$("$host" --quiet probe --domain 'Faulty[every=0, sleep_ms=50]' --calls "$calls" \
        --broker "$url" --json)"
    stop_workers
    rate="$(field calls_per_s <<<"$report")"
    overhead="$(field broker.overhead_ms <<<"$report")"
    python3 -c "s=$slots; r=$rate; print(f'| {s} | $processes | $calls | {r:.0f} | {s/0.05:.0f} | {r/(s/0.05)*100:.1f} % | {$overhead:.2f} |')"
done

echo
echo "## Overhead: RandomWalk2D[5], one call in flight"
echo
calls=$((300 * seconds))
isolated="$("$host" --quiet probe --domain 'RandomWalk2D[5]' --calls "$calls" --workers 1 --isolate --json)"
start_workers 1 1
brokered="$("$host" --quiet probe --domain 'RandomWalk2D[5]' --calls "$calls" --workers 1 --broker "$url" --json)"
stop_workers
python3 - "$isolated" "$brokered" "$calls" <<'EOF'
import json, sys
isolated, brokered, calls = json.loads(sys.argv[1]), json.loads(sys.argv[2]), int(sys.argv[3])
per = lambda r: r["wall_s"] / r["calls"] * 1e3
print("| path | calls | ms per call | calls/s |")
print("|---|---:|---:|---:|")
print(f"| --isolate (pipes to a worker process) | {calls} | {per(isolated):.3f} | {isolated['calls_per_s']:.0f} |")
print(f"| --broker (one worker slot, its own worker process) | {calls} | {per(brokered):.3f} | {brokered['calls_per_s']:.0f} |")
print()
print(f"Broker round trip beyond --isolate: {per(brokered) - per(isolated):.3f} ms per call; "
      f"time outside the planner as the host measures it: {brokered['broker']['overhead_ms']:.3f} ms per call.")
EOF

echo
echo "## The learner at 64 slots (about 1,280 results a second offered)"
echo
echo "| algorithm | calls | seconds | calls/s | failed calls | duplicates |"
echo "|---|---:|---:|---:|---:|---:|"
start_workers 4 16
for algo in "smac" "gc[latent=128]" "random"; do
    out="$work/run-${algo%%[*}"
    "$host" --quiet train --domain 'Faulty[every=0, sleep_ms=50]' --algo "$algo" \
        --minutes "$(python3 -c "print($seconds * 3 / 60)")" --calls 10000000 --eval-every 2000 \
        --broker "$url" --workers 72 --out "$out" >/dev/null
    python3 - "$out/summary.json" "$algo" <<'EOF'
import json, sys
s = json.load(open(sys.argv[1]))
print(f"| {sys.argv[2]} | {s['calls']} | {s['wall_s']:.1f} | {s['calls_per_s']:.0f} | {s['failed_calls']} | {s['broker']['duplicates']} |")
EOF
done
stop_workers

echo
latency
