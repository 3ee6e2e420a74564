# The commands users run. CMake presets do the real work (CMakePresets.json).
PRESET ?= release
JOBS   ?= 2
BUILD_DIR := $(if $(filter sanitize,$(PRESET)),build-sanitize,$(if $(filter debug,$(PRESET)),build-debug,$(if $(filter tsan,$(PRESET)),build-tsan,build)))

.PHONY: deps configure build test run bench sanitize tsan fuzz clean

deps:
	@scripts/install-deps.sh

configure: deps
	@cmake --preset $(PRESET) >/dev/null

build: configure
	@cmake --build --preset $(PRESET) -j $(JOBS)

# CTEST_ARGS: e.g. -E Behaviour to leave out the slow behaviour runs (the sanitizer build does).
test: build
	@ctest --preset $(PRESET) -j $(JOBS) $(CTEST_ARGS)

# The main job: the paper's experiments (every controller x 1 and 2 robots), with statistics, into results/.
run: build
	./$(BUILD_DIR)/stigmergy reproduce --scenario data/scenarios/paper.toml --jobs $(JOBS) --out results

bench: build
	./$(BUILD_DIR)/stigmergy_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
	./$(BUILD_DIR)/stigmergy bench --controller random --robots 2

sanitize:
	@$(MAKE) test PRESET=sanitize CTEST_ARGS="-E Behaviour"

# ThreadSanitizer on the tests of the parallel reproduce runner (in process and through the binary).
tsan:
	@$(MAKE) test PRESET=tsan CTEST_ARGS="-R Reproduce"

clean:
	rm -rf build build-debug build-sanitize build-tsan build-fuzz

# Bounded libFuzzer runs of the scenario and network parsers (FUZZ_SECONDS per target, default 60).
fuzz: deps
	@scripts/fuzz.sh
