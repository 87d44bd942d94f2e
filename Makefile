# Two commands for a fresh machine:
#   make demo   installs what is missing, builds Release, runs scenes/cube_pull.json and
#               renders it off screen (prints the contact sheet's path)
#   make test   installs what is missing, builds, runs the whole suite via ctest
BUILD_DIR ?= build
JOBS ?= $(shell nproc 2>/dev/null || echo 2)
SCENE ?= scenes/cube_pull.json
DEMO_OUT ?= out/cube_pull
# Debian's python3, where install-deps.sh puts python3-matplotlib (a python3
# earlier on PATH, e.g. from pyenv, would not see it).
PYTHON ?= $(shell test -x /usr/bin/python3 && echo /usr/bin/python3 || echo python3)

.PHONY: all deps configure build demo test bench stress soak fuzz test-asan clean

all: build

deps:
	@bash scripts/install-deps.sh

$(BUILD_DIR)/build.ninja:
	cmake -S . -B $(BUILD_DIR) -G Ninja -DCMAKE_BUILD_TYPE=Release

configure: deps $(BUILD_DIR)/build.ninja

build: configure
	cmake --build $(BUILD_DIR) -j $(JOBS)

demo: build
	./$(BUILD_DIR)/csmfrac run $(SCENE) --out $(DEMO_OUT)
	@./$(BUILD_DIR)/csmfrac render $(SCENE) --out $(DEMO_OUT)/render --every 10 --quiet || \
	  echo "make demo: rendering skipped (see the error above); the run's output is in $(DEMO_OUT)"

test: build
	cd $(BUILD_DIR) && ctest --output-on-failure -j $(JOBS)

# Benchmarks (timings, never part of `make test`): the micro-benchmarks to
# $(BUILD_DIR)/bench.json, the thesis scenes with both sweeps to
# $(BUILD_DIR)/bench_scenes.json, and the sweep plot to docs/img/.
bench: build
	@bash scripts/install-deps.sh --plot
	./$(BUILD_DIR)/csmfrac_bench --benchmark_repetitions=3 --benchmark_report_aggregates_only=true \
	  --benchmark_out=$(BUILD_DIR)/bench.json --benchmark_out_format=json
	./$(BUILD_DIR)/csmfrac bench --json $(BUILD_DIR)/bench_scenes.json
	$(PYTHON) scripts/plot-bench.py $(BUILD_DIR)/bench.json docs/img/bench_sweeps.png

# The stress suite of the robust-fracture issue (scenes/stress/README.md):
# minutes, a benchmark, never part of `make test`. The table goes to stdout
# and to $(BUILD_DIR)/stress.md, the measurements to $(BUILD_DIR)/stress.json.
stress: build
	$(PYTHON) scripts/stress.py --csmfrac $(BUILD_DIR)/csmfrac --out out/stress --json $(BUILD_DIR)/stress.json | tee $(BUILD_DIR)/stress.md

# The soak run (bench/soak.cpp; csmfrac_soak --help says what it asserts
# and what it only reports): 10,000 frames of cube_pull with seeded random
# drags and a bar of about 100k tets pulled to pieces, checked every 100
# frames. About 30 minutes on 2 cores (the dragged cube grows to 24k tets);
# its short version runs in `make test`.
soak: build
	./$(BUILD_DIR)/csmfrac_soak --frames 10000 --big-tets 100000 --big-frames 300

# Fuzzing (fuzz/README.md): the libFuzzer targets, built with clang, ASan and
# UBSan in build-fuzz/, each run FUZZ_SECONDS on a copy of its corpus; fails
# on a finding. Never part of `make test`, which replays the corpora instead.
FUZZ_SECONDS ?= 60
fuzz:
	@bash scripts/install-deps.sh --fuzz
	FUZZ_SECONDS=$(FUZZ_SECONDS) JOBS=$(JOBS) bash fuzz/run-fuzzers.sh

# The whole project and test suite built with ASan and UBSan in build-asan/,
# then ctest there (scripts/sanitizers/test-asan.sh: options, suppressions).
test-asan:
	@bash scripts/install-deps.sh --fuzz
	JOBS=$(JOBS) bash scripts/sanitizers/test-asan.sh

clean:
	rm -rf $(BUILD_DIR) out
