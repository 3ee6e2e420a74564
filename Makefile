# The commands users run. CMake presets do the real work (CMakePresets.json).
PRESET ?= release
JOBS   ?= 2
BUILD_DIR := $(if $(filter sanitize,$(PRESET)),build-sanitize,$(if $(filter debug,$(PRESET)),build-debug,$(if $(filter tsan,$(PRESET)),build-tsan,build)))

.PHONY: deps configure build app test run study calibrate bench sanitize tsan fuzz clean

deps:
	@scripts/install-deps.sh

configure: deps
	@cmake --preset $(PRESET) >/dev/null

# TARGETS: build only these (the sanitizer builds build what their tests run, and no more).
build: configure
	@cmake --build --preset $(PRESET) -j $(JOBS) $(if $(TARGETS),--target $(TARGETS))

# The command line alone, without the test suite and benchmarks (what `make run` and `make study` need).
app: configure
	@cmake --build --preset $(PRESET) -j $(JOBS) --target stigmergy

# CTEST_ARGS: e.g. -E Behaviour to leave out the slow behaviour runs (the sanitizer build does).
test: build
	@ctest --preset $(PRESET) -j $(JOBS) $(CTEST_ARGS)

# The main job: the paper's experiments (every controller x 1 and 2 robots, 100 runs each), with statistics,
# into results/.
run: app
	./$(BUILD_DIR)/stigmergy reproduce --scenario data/scenarios/paper.toml --jobs $(JOBS) --out results

# The studies of docs/sensitivity.md: swarm size, a Morris screening of the reconstruction and its
# one-at-a-time follow-up, the paper's claims across the most influential unknowns, and the default model's
# robustness to each unknown and to the discretisation (results/study-*).
STUDIES := robots sensitivity sensitivity-oat claims robustness
study: app
	@for s in $(STUDIES); do \
	  ./$(BUILD_DIR)/stigmergy sweep data/experiments/$$s.toml --jobs $(JOBS) --out results/study-$$s --resume || exit $$?; \
	done

# The paper calibration of docs/calibration.md: ABC-SMC over the reconstruction's unknowns against the paper's whole
# pattern (data/calibrations/paper.toml), into results/calibration-paper; --resume continues it after a stop.
calibrate: app
	./$(BUILD_DIR)/stigmergy calibrate data/calibrations/paper.toml --jobs $(JOBS) --out results/calibration-paper --resume

bench: build
	./$(BUILD_DIR)/stigmergy_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
	./$(BUILD_DIR)/stigmergy bench --controller random --robots 2

# Without the slow behaviour runs, the report's browser tests (their cost is the browser, not our code) and
# the tests `make tsan` runs under ThreadSanitizer (many workers, kills and resumes: the slowest under ASan,
# 320 s of the suite's 640); the sanitize preset leaves out the window, whose model is still tested.
# SANITIZE_SKIP: end-to-end runs of the binary that `make test` also runs and whose code the sanitizer suite
# still meets in other tests (reproduce, shards and their merge, a run of a sweep, the full disk's journal,
# a second identical command): 197 s of the sanitizer suite's 744 s of test time (CI log of 721be34). And
# calibrate's two calibrations of one file (--jobs 1 and 2, with figures): past ctest's 600 s under ASan at -O0
# (2026-12-22); the other CalibrateCli and calibration tests still run there.
SANITIZE_SKIP := CalibrateCli.WritesItsFilesAndFiguresTheSameForOneAndTwoWorkers|FullDisk.ReproduceKeeps|PaperTomlGivesReproducesFiles|AnArrayOfShardsAndItsMerge|SameCommandTwice|EveryFileExistsWithItsHeader|ARunOfASweepIsExactlyStigmergyRun|AFactorTheModelNeverReads
# The sanitizer builds leave out the test files none of whose tests they run (CMakeLists.txt lists them).
sanitize:
	@$(MAKE) test PRESET=sanitize TARGETS="stigmergy_tests fuzz_replay_scenario fuzz_replay_network fuzz_replay_experiment fuzz_replay_calibration fuzz_replay_journal" \
	  CTEST_ARGS="-E 'Behaviour|ReportBrowser|SwarmCli|TwoThousand|$(TSAN_TESTS)|$(SANITIZE_SKIP)'"

# ThreadSanitizer on the tests where several threads share a sweep: the in-process runner, and the binary with
# 2 and 8 workers, killed and resumed (reproduce and sweep).
TSAN_TESTS := RankRunner|ReproduceThreads|ReproduceResume|FilesAreByteIdenticalForOneAndTwoWorkers|PinnedHash|KilledPartWay|StepThreads|SwarmCli
tsan:
	@$(MAKE) test PRESET=tsan TARGETS=stigmergy_tests CTEST_ARGS="-R '$(TSAN_TESTS)'"

clean:
	rm -rf build build-debug build-sanitize build-tsan build-fuzz

# Bounded libFuzzer runs of the scenario, network and experiment parsers and the journal's reader (FUZZ_SECONDS per
# target, default 60; FUZZ_MERGE=1 adds new inputs to fuzz/corpus/).
fuzz: deps
	@scripts/fuzz.sh
