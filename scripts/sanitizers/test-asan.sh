#!/usr/bin/env bash
# `make test-asan`: the whole project and its test suite built with
# AddressSanitizer (with LeakSanitizer) and UndefinedBehaviorSanitizer by
# the normal compiler (gcc) in build-asan/, then ctest there. A report fails
# the test it comes from: ASan and LSan make the process exit non-zero,
# UBSan too (halt_on_error). The suppression files next to this script
# silence only reports traced to libraries, each with why.
#
# Environment: ASAN_BUILD_DIR (default build-asan), JOBS (build and ctest
# parallelism), CTEST_ARGS (e.g. "-R Scene" for a part of the suite).
set -euo pipefail
cd "$(dirname "$0")/../.."

build=${ASAN_BUILD_DIR:-build-asan}
jobs=${JOBS:-$(nproc 2>/dev/null || echo 2)}
here="$PWD/scripts/sanitizers"
# gcc's "undefined" leaves out float-cast-overflow (clang's includes it): a
# double beyond the integer's range cast to it, the PLY reader's fuzz
# finding (fuzz/regressions/ply), which the replay then catches here too.
flags="-fsanitize=address,undefined,float-cast-overflow -fno-omit-frame-pointer"

# Exported before the build as well: gtest_discover_tests runs the test
# binary at build time to list its tests.
export ASAN_OPTIONS="detect_leaks=1:check_initialization_order=1:strict_init_order=1:detect_stack_use_after_return=1:suppressions=$here/asan.supp"
export LSAN_OPTIONS="suppressions=$here/lsan.supp:print_suppressions=1"
export UBSAN_OPTIONS="suppressions=$here/ubsan.supp:print_stacktrace=1:halt_on_error=1"

# keep_libraries_loaded.c: why Mesa's driver must not be unloaded under LSan.
mkdir -p "$build"
keep="$(cd "$build" && pwd)/keep_libraries_loaded.o"
cc -O1 -c "$here/keep_libraries_loaded.c" -o "$keep"
link_flags="$flags $keep -Wl,--export-dynamic-symbol=dlclose"

# soak_short takes about 11 s in a release build and 3 to 5 minutes under
# ASan on 2 busy cores: its limit is raised to 30 minutes here. No Python
# module: an instrumented one cannot be loaded by Debian's plain python3.
cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCSMFRAC_SOAK_TEST_TIMEOUT=1800 -DCSMFRAC_BUILD_PYTHON=OFF \
  -DCMAKE_CXX_FLAGS="$flags" -DCMAKE_EXE_LINKER_FLAGS="$link_flags" -DCMAKE_SHARED_LINKER_FLAGS="$flags"
cmake --build "$build" -j "$jobs"
cd "$build"
# Left out: TetGen's memory budget is an address-space limit on its child,
# and ASan's shadow memory (terabytes of address space, reserved before the
# limit is set) makes it no limit (docs/reliability.md, "TetGen"); TetGen
# then runs into its time budget and the test's message check fails.
# Also left out: the install tests, which build an outside project against
# the library with the plain compiler flags: an instrumented libcsmfrac.a
# does not link without the sanitizer runtimes, and packaging is no memory
# question.
excluded='TetGenBudget.TetGenIsStoppedAtItsMemoryBudget|install_package|library_only_build'
# shellcheck disable=SC2086
ctest --output-on-failure -j "$jobs" -E "$excluded" ${CTEST_ARGS:-}
