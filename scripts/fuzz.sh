#!/usr/bin/env bash
# Fuzzes every target of fuzz/ for SECONDS each (default 60), starting from the seeds
# in fuzz/seeds/TARGET and keeping the corpus in fuzz/corpus/TARGET. Needs a nightly
# toolchain and cargo-fuzz (cargo install cargo-fuzz). Prints, per target, the inputs
# tried and whether it found a crash (saved under fuzz/artifacts/TARGET).
set -euo pipefail
seconds="${1:-60}"
cd "$(dirname "$0")/../fuzz"
# No sanitizer: the targets look for panics in safe code, and AddressSanitizer's
# one-definition-rule check trips on the plugin root-module symbol.
cargo +nightly fuzz build -s none
status=0
for target in $(cargo +nightly fuzz list); do
    mkdir -p "corpus/$target"
    log="$(mktemp)"
    if cargo +nightly fuzz run -s none "$target" "corpus/$target" "seeds/$target" -- \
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
