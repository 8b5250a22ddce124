#!/bin/sh
# Fuzzes the instance loader and load-then-solve for SECONDS each (default 300),
# starting from the committed seeds; crashes land in fuzz/artifacts/<target>/.
# Needs the nightly toolchain and cargo-fuzz (`cargo install cargo-fuzz`).
# An input that takes over 10 s counts as a crash: load-then-solve runs five
# planners with 0.5 s each, so only one that ignores its time limit gets there.
set -e
cd "$(dirname "$0")"
seconds=${1:-300}
for target in load_instance load_then_solve; do
    mkdir -p "corpus/$target"
    cargo +nightly fuzz run "$target" "corpus/$target" seeds -- \
        -max_total_time="$seconds" -max_len=4096 -timeout=10
done
