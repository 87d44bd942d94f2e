#!/usr/bin/env bash
# `make fuzz`: builds the libFuzzer targets with clang, ASan and UBSan in
# build-fuzz/ and runs each for FUZZ_SECONDS on a copy of its seed and
# regression corpora (so the corpora in the repository are not flooded with
# the thousands of inputs a run adds). One fuzzer at a time, each on one
# core. Exits 1 when any target found a crash, a hang (-timeout), an
# out-of-memory (-rss_limit_mb) or a leak; the input that did it is in
# build-fuzz/fuzz-work/<target>/artifacts/, to be fixed and then added to
# fuzz/regressions/<target>/.
#
# Environment: FUZZ_SECONDS (default 60), FUZZ_TARGETS (default all),
# FUZZ_BUILD_DIR (default build-fuzz), JOBS (build parallelism).
set -uo pipefail
cd "$(dirname "$0")/.."

seconds=${FUZZ_SECONDS:-60}
build=${FUZZ_BUILD_DIR:-build-fuzz}
targets=${FUZZ_TARGETS:-obj stl ply tetgen gmsh scene overrides}
jobs=${JOBS:-$(nproc 2>/dev/null || echo 2)}

# Tests and benchmarks stay off: only the fuzz targets are built here, and
# the library they link is instrumented for coverage.
mkdir -p "$build"
cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++-14 \
  -DCSMFRAC_FUZZ=ON -DCSMFRAC_BUILD_TESTS=OFF -DCSMFRAC_BUILD_BENCH=OFF >"$build/configure.log" 2>&1 ||
  { cat "$build/configure.log"; exit 1; }
cmake --build "$build" --target csmfrac_fuzzers -j "$jobs" || exit 1

failed=()
for target in $targets; do
  work="$build/fuzz-work/$target"
  rm -rf "$work"
  mkdir -p "$work/corpus" "$work/artifacts"
  cp fuzz/corpus/"$target"/* fuzz/regressions/"$target"/* "$work/corpus/"
  echo "== fuzz_$target: ${seconds} s on $(ls "$work/corpus" | wc -l) inputs"
  # -timeout: an input that takes 10 s is a hang; -rss_limit_mb and
  # -malloc_limit_mb: 2 GB is out of memory for files of a few KB.
  "$build/fuzz/fuzz_$target" "$work/corpus" -dict="fuzz/dict/$target.dict" -max_total_time="$seconds" \
    -timeout=10 -rss_limit_mb=2048 -malloc_limit_mb=2048 -print_final_stats=1 \
    -artifact_prefix="$work/artifacts/" >"$work/log" 2>&1
  status=$?
  # The last status line holds the final coverage (cov: edges, ft: features).
  grep -E '^#[0-9]+.* cov: ' "$work/log" | tail -1 | sed 's/^/   /'
  grep -E 'stat::number_of_executed_units|stat::peak_rss_mb' "$work/log" | sed 's/^/   /'
  if [ $status -ne 0 ] || [ -n "$(ls -A "$work/artifacts")" ]; then
    failed+=("$target")
    echo "   FINDING (exit $status): $(ls "$work/artifacts" | tr '\n' ' ')" >&2
    grep -E 'ERROR: |SUMMARY: |fuzz: ' "$work/log" | head -5 | sed 's/^/   /' >&2
    echo "   full log: $work/log" >&2
  fi
done

if [ ${#failed[@]} -ne 0 ]; then
  echo "make fuzz: findings in ${failed[*]}" >&2
  exit 1
fi
echo "make fuzz: no findings ($targets, ${seconds} s each)"
