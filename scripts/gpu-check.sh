#!/usr/bin/env bash
# The GPU backend's check on a machine with a real GPU (docs/gpu.md): builds
# csmfrac with -DCSMFRAC_VULKAN=ON, lists the Vulkan devices, runs the GPU
# tests and `csmfrac bench --backend vulkan` on one device, and writes one
# JSON report. Needs no network: the build's packages must be there already
# (scripts/install-deps.sh on a machine with Debian's archive). Aims at
# under 5 minutes on a machine with 8 or more cores.
#
#   scripts/gpu-check.sh [REPORT.json]       (default: gpu-check.json)
#
# Environment: CSMFRAC_GPU_CHECK_DEVICE=N picks the device (default: the
# first one that is not a CPU); CSMFRAC_GPU_CHECK_BUILD=DIR the build folder
# (default: build-gpu-check); JOBS=N the build's parallel jobs.
# Exits 0 when the tests and the bench ran and passed, 1 when one failed or
# the tests could not be built (the report says which), 2 when it could not
# build the tool or find Vulkan. The logs go beside the report
# (REPORT-logs/).
set -uo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
report=${1:-gpu-check.json}
case "$report" in /*) ;; *) report="$root/$report" ;; esac
build=${CSMFRAC_GPU_CHECK_BUILD:-build-gpu-check}
jobs=${JOBS:-$(nproc 2>/dev/null || echo 4)}
work="${report%.json}-logs"
rm -rf "$work" && mkdir -p "$work" || { echo "gpu-check: cannot make $work" >&2; exit 2; }
start=$(date +%s)
say() { echo "gpu-check: $*" >&2; }
json_string() {  # $1 as a JSON string (control characters but tabs and newlines dropped)
  local text
  text=$(printf '%s' "$1" | tr -d '\000-\010\013-\037' | sed -e 's/\\/\\\\/g' -e 's/"/\\"/g' -e 's/\t/\\t/g' |
    awk 'BEGIN{ORS=""} NR>1{print "\\n"} {print}')
  printf '"%s"' "$text"
}
fail_early() {  # $1: what failed; $2: the log
  say "$1 (log: $2)"
  {
    printf '{"ok": false, "stage": %s, "log_tail": %s}\n' "$(json_string "$1")" "$(json_string "$(tail -n 30 "$2")")"
  } >"$report"
  say "report written to $report"
  exit 2
}

for tool in cmake c++ ninja; do
  command -v "$tool" >/dev/null || {
    echo "missing: $tool" >"$work/tools.log"
    fail_early "$tool is not installed (run scripts/install-deps.sh where Debian's archive is reachable)" "$work/tools.log"
  }
done

say "configuring $build (Vulkan on, tests on)"
tests_built=true
if ! cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DCSMFRAC_VULKAN=ON -DCSMFRAC_BUILD_PYTHON=OFF \
  -DCSMFRAC_BUILD_EXAMPLES=OFF -DCSMFRAC_BUILD_BENCH=OFF >"$work/configure.log" 2>&1; then
  # The test suite needs the renderer and the viewer too: without their
  # packages, the tool alone still runs the benchmarks.
  say "the full configure failed; trying the tool alone (no tests) in $build-tool"
  tests_built=false
  build="$build-tool"
  cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DCSMFRAC_VULKAN=ON -DCSMFRAC_BUILD_PYTHON=OFF \
    -DCSMFRAC_BUILD_EXAMPLES=OFF -DCSMFRAC_BUILD_BENCH=OFF -DCSMFRAC_BUILD_TESTS=OFF -DCSMFRAC_BUILD_VIEWER=OFF \
    -DCSMFRAC_BUILD_RENDER=OFF >>"$work/configure.log" 2>&1 || fail_early "cmake could not configure" "$work/configure.log"
fi
say "building the tool with $jobs jobs"
cmake --build "$build" -j "$jobs" --target csmfrac_cli >"$work/build.log" 2>&1 ||
  fail_early "the tool's build failed" "$work/build.log"
if $tests_built; then
  say "building the tests"
  if ! cmake --build "$build" -j "$jobs" --target csmfrac_tests >>"$work/build.log" 2>&1; then
    say "the tests' build failed (see $work/build.log); going on with the bench"
    tests_built=false
  fi
fi
build_seconds=$(($(date +%s) - start))
cli="$build/csmfrac"

"$cli" gpu list >"$work/devices.txt" 2>&1 || fail_early "csmfrac gpu list found no Vulkan device" "$work/devices.txt"
cat "$work/devices.txt" >&2
device=${CSMFRAC_GPU_CHECK_DEVICE:-}
if [ -n "$device" ] && ! [[ "$device" =~ ^[0-9]+$ ]]; then
  echo "CSMFRAC_GPU_CHECK_DEVICE=$device" >"$work/device.log"
  fail_early "CSMFRAC_GPU_CHECK_DEVICE must be a device number of csmfrac gpu list" "$work/device.log"
fi
if [ -z "$device" ]; then
  device=$(grep -v ' (cpu, ' "$work/devices.txt" | sed -n 's/^\([0-9][0-9]*\): .*/\1/p' | head -n 1)
  hardware=true
  if [ -z "$device" ]; then
    device=0
    hardware=false
    say "no hardware GPU listed: running on device 0, a CPU (the timings are not a GPU's)"
  fi
else
  hardware=unknown
fi
say "device $device: $(sed -n "s/^$device: //p" "$work/devices.txt")"

ok=true
tests_json=null
if $tests_built; then
  say "GPU tests on device $device"
  # The tests' device is CSMFRAC_TEST_GPU (tests/gpu/test_gpu.hpp).
  if CSMFRAC_TEST_GPU=$device OMP_WAIT_POLICY=passive timeout 300 "$build/csmfrac_tests" \
    --gtest_filter='Gpu*:AppsCli.Gpu*:AppsCli.AGpu*:AppsCli.BenchOnTheGpu*' \
    --gtest_output="json:$work/tests.json" >"$work/tests.log" 2>&1; then
    say "GPU tests passed"
  else
    ok=false
    say "GPU tests FAILED (see the report's tests, and $work/tests.log)"
  fi
  [ -s "$work/tests.json" ] && tests_json=$(cat "$work/tests.json")
else
  ok=false
fi

bench_args=(bench --backend vulkan --gpu "$device" --json "$work/bench.json")
if [ "$hardware" = false ]; then
  # A CPU running the shaders takes minutes a scene: fewer frames, no 1M grid.
  bench_args+=(--frames 60 --grids 10000,100000)
fi
say "csmfrac ${bench_args[*]}"
bench_json=null
if timeout 600 "$cli" "${bench_args[@]}" >"$work/bench.txt" 2>"$work/bench.err"; then
  cat "$work/bench.txt" >&2
else
  ok=false
  say "the bench FAILED: $(tail -n 3 "$work/bench.err")"
fi
[ -s "$work/bench.json" ] && bench_json=$(cat "$work/bench.json")

seconds=$(($(date +%s) - start))
commit=$(git rev-parse HEAD 2>/dev/null || echo unknown)
{
  printf '{\n"ok": %s,\n"commit": "%s",\n"date": "%s",\n"host": %s,\n' "$ok" "$commit" "$(date -u +%FT%TZ)" \
    "$(json_string "$(uname -a)")"
  printf '"cores": %s,\n"devices": %s,\n"device": %s,\n"hardware_gpu": "%s",\n' "$(nproc 2>/dev/null || echo 0)" \
    "$(json_string "$(cat "$work/devices.txt")")" "$device" "$hardware"
  printf '"build_seconds": %s,\n"seconds": %s,\n"tests_built": %s,\n' "$build_seconds" "$seconds" "$tests_built"
  printf '"tests_log_tail": %s,\n"bench_errors_tail": %s,\n' "$(json_string "$(tail -n 20 "$work/tests.log" 2>/dev/null)")" \
    "$(json_string "$(tail -n 20 "$work/bench.err" 2>/dev/null)")"
  printf '"tests": %s,\n"bench": %s,\n"bench_table": %s\n}\n' "$tests_json" "$bench_json" \
    "$(json_string "$(cat "$work/bench.txt" 2>/dev/null)")"
} >"$report"
say "report written to $report ($seconds s)"
$ok || exit 1
