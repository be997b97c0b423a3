#!/usr/bin/env bash
# Fuzzes the targets of fuzz/ (every one, or those named after SECONDS) for SECONDS
# each (default 60), starting from the seeds in fuzz/seeds/TARGET and keeping the
# corpus in fuzz/corpus/TARGET. Needs cargo-fuzz (cargo install cargo-fuzz) and a
# nightly toolchain, or the stable one with RUSTC_BOOTSTRAP=1 where no nightly is
# installed. Prints, per target, the inputs tried and whether it found a crash (saved
# under fuzz/artifacts/TARGET).
set -euo pipefail
seconds="${1:-60}"
shift || true
cd "$(dirname "$0")/../fuzz"
if cargo +nightly --version >/dev/null 2>&1; then
    cargo=(cargo +nightly)
else
    export RUSTC_BOOTSTRAP=1
    cargo=(cargo)
fi
# No sanitizer: the targets look for panics in safe code, and AddressSanitizer's
# one-definition-rule check trips on the plugin root-module symbol.
"${cargo[@]}" fuzz build -s none
targets=("$@")
if [ "${#targets[@]}" -eq 0 ]; then
    mapfile -t targets < <("${cargo[@]}" fuzz list)
fi
status=0
for target in "${targets[@]}"; do
    mkdir -p "corpus/$target"
    log="$(mktemp)"
    if "${cargo[@]}" fuzz run -s none "$target" "corpus/$target" "seeds/$target" -- \
        -max_total_time="$seconds" -print_final_stats=1 >"$log" 2>&1; then
        verdict="no crash"
    else
        verdict="CRASH (see fuzz/artifacts/$target)"
        status=1
    fi
    runs="$(grep -m1 -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo '?')"
    echo "$target: $runs inputs in ${seconds} s, $verdict"
    rm -f "$log"
done
exit "$status"
