#!/usr/bin/env bash
# The GPU check of gc[device=cuda], for a machine with an NVIDIA GPU (about 8 minutes):
#
#   1. installs the CUDA build of libtorch (scripts/install-libtorch.sh --cuda) and
#      builds the release against it;
#   2. the same seed's first training steps on the GPU and the CPU (equal to float
#      tolerance; the losses are printed);
#   3. the train_step and bare_network benches at latent 512, on the GPU then the CPU;
#   4. a 3-minute Maze2D[5] run at latent 512 on each, with its training steps per
#      second.
#
# It prints a summary at the end; results go under ${OUT:-gpu-check}/. Afterwards,
# scripts/install-libtorch.sh (without --cuda) puts the CPU build back.
set -euo pipefail

root="$(cd "$(dirname "$0")/.." && pwd)"
out="${OUT:-$root/gpu-check}"
mkdir -p "$out"
cd "$root"

nvidia-smi --query-gpu=name,memory.total --format=csv,noheader | tee "$out/gpu.txt"
scripts/install-libtorch.sh --cuda
cargo clean --release -p torch-sys -p opof-gc >/dev/null 2>&1 || true
cargo build --release --workspace 2>&1 | tail -n 2

echo "== the first steps on the GPU and the CPU"
cargo test --release -p opof-gc --lib -- --ignored --nocapture the_first_steps_on_the_gpu \
    2>&1 | tee "$out/first-steps.txt" | grep -E "round|test result"

bench() { # device, bench, filter
    OPOF_GC_BENCH_DEVICE="$1" cargo bench -p opof-gc --bench "$2" -- "$3" \
        --warm-up-time 2 --measurement-time 5 2>&1 | grep -E "^$3|time:|thrpt:" | tee -a "$out/benches-$1.txt"
}
for device in cuda cpu; do
    echo "== benches at latent 512 on $device"
    : > "$out/benches-$device.txt"
    bench "$device" train_step "gc_train_step/512"
    bench "$device" bare_network "bare_network_step/512"
done

steps_per_second() { # run directory
    python3 -c "
import json, sys
s = json.load(open(sys.argv[1] + '/summary.json'))
steps = dict(s['diagnostics'])['steps']
print(f'{steps / s[\"wall_s\"]:.1f} steps/s ({steps:.0f} steps in {s[\"wall_s\"]:.0f} s, {s[\"calls\"]} calls)')
" "$1"
}
for device in cuda cpu; do
    echo "== Maze2D[5], latent 512, 3 minutes on $device"
    rm -rf "$out/maze-$device"
    target/release/opof-host train --domain 'Maze2D[5]' --algo "gc[latent=512, device=$device]" \
        --calls 1000000 --minutes 3 --seed 0 --quiet --out "$out/maze-$device" | tail -n 1
done

echo "== summary ($(cat "$out/gpu.txt"))"
for device in cuda cpu; do
    echo "$device: Maze2D[5] $(steps_per_second "$out/maze-$device")"
    sed 's/^/    /' "$out/benches-$device.txt"
done
