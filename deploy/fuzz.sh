#!/usr/bin/env bash
# Fuzzes every parser of outside input (tests/fuzz: config text and --set, actor files, checkpoint files, the MEMG
# CSV loader, every DDS sample type, tfevents) with libFuzzer under AddressSanitizer + UBSan, in a clang build tree
# beside build/ (run by .ci/run after the sanitizers):
#   deploy/fuzz.sh                   every target for LCERL_FUZZ_SECONDS (default 30) each
#   deploy/fuzz.sh config_fuzz ...   only these targets
# Each run starts from the committed seeds (tests/fuzz/corpus/<target>/) and the inputs earlier runs here found
# (build-fuzz/corpus/<target>/). A crash, a sanitizer report or a failed invariant stops the script with the input
# in build-fuzz/crashes/<target>/: fix the cause, then add the input to tests/fuzz/corpus/<target>/, where the
# ordinary build's ctest replays it (fuzz_corpus.<target>).
set -euo pipefail
repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
dir="${LCERL_FUZZ_BUILD_DIR:-$repo/build-fuzz}"
seconds=${LCERL_FUZZ_SECONDS:-30}
targets=(config_fuzz actor_fuzz memg_csv_fuzz tfevents_fuzz checkpoint_fuzz dds_sample_fuzz)
(($#)) && targets=("$@")

# clang and its libFuzzer runtime (Debian 12: clang-14 and libclang-rt-14-dev), besides setup.sh's packages.
bash "$repo/deploy/install_packages.sh" clang libclang-rt-14-dev

CC=clang CXX=clang++ cmake -S "$repo" -B "$dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DLCERL_FUZZ=ON \
  -DLCERL_SANITIZE=address,undefined > /dev/null
cmake --build "$dir" -j "$(nproc)" --target "${targets[@]}"

export ASAN_OPTIONS=abort_on_error=1:detect_leaks=1 UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
for target in "${targets[@]}"; do
  mkdir -p "$dir/corpus/$target" "$dir/crashes/$target"
  echo "fuzz: $target for ${seconds} s" >&2
  # New inputs go to the first corpus directory (the build tree's), never into the source tree.
  "$dir/bin/fuzz/$target" -max_total_time="$seconds" -rss_limit_mb=2048 -timeout=10 -print_final_stats=1 \
    -artifact_prefix="$dir/crashes/$target/" "$dir/corpus/$target" "$repo/tests/fuzz/corpus/$target" \
    2> "$dir/$target.log" || { tail -50 "$dir/$target.log" >&2; echo "fuzz: $target failed; its input is in $dir/crashes/$target/" >&2; exit 1; }
  grep -E "stat::number_of_executed_units|stat::peak_rss_mb" "$dir/$target.log" | sed "s/^/fuzz: $target: /" >&2
done
echo "fuzz: clean (${#targets[@]} targets, ${seconds} s each)" >&2
