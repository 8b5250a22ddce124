#!/bin/sh
# Fuzzes the instance loader and load-then-solve for SECONDS each (default 300),
# starting from the committed seeds; crashes land in fuzz/artifacts/<target>/.
# Needs the nightly toolchain and cargo-fuzz (`cargo install cargo-fuzz`).
set -e
cd "$(dirname "$0")"
seconds=${1:-300}
for target in load_instance load_then_solve; do
    mkdir -p "corpus/$target"
    cargo +nightly fuzz run "$target" "corpus/$target" seeds -- \
        -max_total_time="$seconds" -max_len=4096
done
