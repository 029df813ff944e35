#!/usr/bin/env bash
# Builds the 10,000-leaf trees of `tests/src/scale.rs` in both shapes side by side, in one
# run: nested (groups of up to ten under four subtrees) and flat (one root `sequence` of
# 5,000 `fallback { c(i) a(i) }` pairs), debug and release, each a clean build of the
# crate alone (its dependencies built before) under `/usr/bin/time`: wall time and the peak
# memory of the largest process (rustc). Prints one table row per build and the ratios.
#
#   bash tests/flat_vs_nested.sh
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build -q --release -p bt-tests --bin gen_scale
nested=$(./target/release/gen_scale --write 10000 | tail -1)
flat=$(./target/release/gen_scale --write --flat 10000 | tail -1)
# One target directory for both, so the dependencies build once per profile: the flat
# crate gets a name of its own.
sed -i 's/^name = "scale_10000"/name = "flat_10000"/' "$flat/Cargo.toml"
target=/tmp/bt-scale-ratio-target
declare -A seconds memory
for profile in debug release; do
    flag=$([ "$profile" = release ] && echo --release || true)
    (cd "$nested" && CARGO_TARGET_DIR=$target cargo build -q $flag -p bt-runtime)
    for shape in nested flat; do
        dir=${!shape}
        crate=$([ "$shape" = flat ] && echo flat_10000 || echo scale_10000)
        (cd "$dir" && CARGO_TARGET_DIR=$target cargo clean -q $flag -p "$crate")
        out=$( (cd "$dir" && CARGO_TARGET_DIR=$target /usr/bin/time -f '%e %M' cargo build -q $flag) 2>&1 | tail -1)
        seconds[$shape-$profile]=${out% *}
        memory[$shape-$profile]=$(( ${out#* } / 1024 ))
        echo "| $shape | $profile | ${seconds[$shape-$profile]} s | ${memory[$shape-$profile]} MB |"
    done
done
for profile in debug release; do
    echo "$profile: flat/nested time $(echo "scale=2; ${seconds[flat-$profile]} / ${seconds[nested-$profile]}" | bc)," \
         "peak memory $(echo "scale=2; ${memory[flat-$profile]} / ${memory[nested-$profile]}" | bc)"
done
