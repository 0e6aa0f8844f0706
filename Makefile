# camimu: two commands on a fresh Debian 12 machine: `make demo` and `make test`.
BUILD ?= build
JOBS ?= $(shell nproc 2>/dev/null || echo 2)
DEB_PACKAGES = cmake g++ make libeigen3-dev libceres-dev libyaml-cpp-dev libcli11-dev libgtest-dev libgmock-dev libssl-dev \
  libfmt-dev pkg-config libbz2-dev liblz4-dev libzstd-dev libsqlite3-dev nlohmann-json3-dev ninja-build
# Ninja compiles a target's sources while the libraries it links are still building; with Make a
# module waited for the ones below it, which left one of two cores idle in the unity build: a clean
# build of everything took 356 s with Make and 186 s with Ninja (docs/performance.md, "Ninth round").
# A build dir keeps the generator it was made with.
export CMAKE_GENERATOR ?= Ninja
SUDO = $(shell [ "$$(id -u)" = 0 ] || echo sudo)

.PHONY: all deps configure build demo test bench asan tsan fuzz clean

all: build

# Install only the Debian packages that are missing.
deps:
	@missing=""; for p in $(DEB_PACKAGES) $(EXTRA_PACKAGES); do \
	  dpkg-query -W -f='$${Status}' $$p 2>/dev/null | grep -q "install ok installed" || missing="$$missing $$p"; \
	done; \
	if [ -n "$$missing" ]; then \
	  echo "camimu: installing:$$missing"; \
	  $(SUDO) apt-get update -qq && DEBIAN_FRONTEND=noninteractive $(SUDO) apt-get install -y -qq $$missing; \
	fi

# Configure when build/ is new or CMAKE_ARGS differ from the last configure's (kept in a stamp).
configure:
	@mkdir -p $(BUILD); \
	if [ ! -f $(BUILD)/CMakeCache.txt ] || [ "$$(cat $(BUILD)/.cmake_args 2>/dev/null)" != "$(CMAKE_ARGS)" ]; then \
	  cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release $(CMAKE_ARGS) && printf '%s' "$(CMAKE_ARGS)" > $(BUILD)/.cmake_args; \
	fi

build: deps configure
	cmake --build $(BUILD) -j $(JOBS)

# The demo needs only the executable, not the test suite.
demo: deps configure
	cmake --build $(BUILD) -j $(JOBS) --target camimu
	@rm -rf $(BUILD)/demo
	./$(BUILD)/app/camimu calibrate --config data/calibrate.yaml --output-dir $(BUILD)/demo

# The suite also writes ROS recordings with pinned PyPI writers in a venv (tests/ros/make_recordings.sh).
test: EXTRA_PACKAGES += python3-venv
test: build
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

bench:
	$(MAKE) deps EXTRA_PACKAGES=libbenchmark-dev
	cmake -S . -B $(BUILD) -DCAMIMU_BUILD_BENCH=ON
	cmake --build $(BUILD) -j $(JOBS)
	./$(BUILD)/bench/camimu_bench
	python3 tools/any_rig/refusal_times.py --work $(BUILD)/bench-refusal --camimu $(BUILD)/app/camimu --repeat 3

# Unit tests under ASan+UBSan (docs/hardening.md) in build-asan. -O1 -g1 (line tables only)
# compiles about 3x faster than RelWithDebInfo's -O2 -g and keeps file:line in reports; NDEBUG
# as in Release. Configured on every run so the flags below always apply to build-asan.
# UBSan only reports by default: halt_on_error makes any `runtime error:` exit non-zero, so the
# test (or the camimu subprocess it runs) fails. Override e.g. `make asan UBSAN_OPTIONS=...`.
ASAN_BUILD ?= build-asan
# Left out under the sanitizers (each runs a dozen or more whole calibrations, ~20-50x slower
# under ASan; the same code stays covered by the lighter tests of each family, e.g.
# Readings.PhonePosesRankTheirConventionFirst, Step2FitEndToEnd.*, Cli.CalibrateBundledSample):
# the readings-variant tests (4-32 s natively), inspect's ranking of every reading (Cli.Inspect*,
# 3-16 s), the swapped-columns and every-flag CLI sweeps (6-7 s), the 300 s + 600 s drift
# simulations (7 s), the Chromium rendering (7 s, mostly Chromium, which is not instrumented), and
# the four shared misread recordings with their readings diagnosis (30 s; the simulated misread,
# Step2FitEndToEnd.TranslationOfTcamWorldReadAsCentreIsRefusedAndNamed, stays in), and the
# scale-misalignment simulation (three 60 s calibrations, 4 s natively; its Jacobians stay in
# through Preintegration.Intrinsics*, RotationCost.GyroMatrix*, VelocityElimination.Intrinsics*).
ASAN_CTEST_EXCLUDE ?= ^(Readings\.(EurocGroundTruth|TumviMocap|BundledSample)VariantsNameTheirFix|Cli\.Inspect.*|Cli\.SwappedImuColumnsAdviceIsTheSwapAlone|Cli\.EveryLayoutKeyHasAFlag|ClockDrift\.EstimatedAndTheOffsetRightAtBothEnds|ReportHtmlBrowser\..*|Step2FitEndToEnd\.SharedMisreadPositionsAreRefusedAndNamed|SimRecovery\.ScaleMisalignmentOfBothSensorsIsRecovered)$$
ASAN_CXX_FLAGS ?= -O1 -g1 -DNDEBUG
ASAN_OPTIONS ?= detect_leaks=1
UBSAN_OPTIONS ?= halt_on_error=1:print_stacktrace=1
asan: EXTRA_PACKAGES += python3-venv
asan: deps
	cmake -S . -B $(ASAN_BUILD) -DCMAKE_BUILD_TYPE=RelWithDebInfo \
	  "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=$(ASAN_CXX_FLAGS)" "-DCAMIMU_SANITIZERS=address;undefined" $(CMAKE_ARGS)
	cmake --build $(ASAN_BUILD) -j $(JOBS)
	cd $(ASAN_BUILD) && ASAN_OPTIONS="$(ASAN_OPTIONS)" UBSAN_OPTIONS="$(UBSAN_OPTIONS)" \
	  ctest --output-on-failure -j $(JOBS) -E '$(ASAN_CTEST_EXCLUDE)'

# ThreadSanitizer (docs/hardening.md "Threads") over the tests that run work on threads: batch
# workers, the parallel loops, the per-thread log level, the two-thread IMU reader and a full
# calibration (its std::async input hash and length check). In .ci/run after asan; only the
# executables holding those tests are built (TSAN_TARGETS), which keeps CI inside its budget.
TSAN_BUILD ?= build-tsan
TSAN_TARGETS ?= camimu test_batch test_core test_imu test_io test_pipeline
TSAN_CTEST_REGEX ?= ^(BatchSim\..*|BatchRun\..*|Parallel.*|Log\..*|ImuCsvParallelTest\..*|GyroOrientation\..*|RealData\.BundledSample|ClockDrift\.NoneInTheDataIsHeld|SimRecovery\.OrientationNoiseAgainstWeakMotionCarriesTheScaleBias)$$
TSAN_OPTIONS ?= halt_on_error=1:second_deadlock_stack=1
tsan: deps
	cmake -S . -B $(TSAN_BUILD) -DCMAKE_BUILD_TYPE=RelWithDebInfo \
	  "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g1 -DNDEBUG" "-DCAMIMU_SANITIZERS=thread" $(CMAKE_ARGS)
	cmake --build $(TSAN_BUILD) -j $(JOBS) --target $(TSAN_TARGETS)
	cd $(TSAN_BUILD) && TSAN_OPTIONS="$(TSAN_OPTIONS)" ctest --output-on-failure --no-tests=error -j $(JOBS) -R '$(TSAN_CTEST_REGEX)'

# libFuzzer targets (fuzz/, docs/hardening.md), built with clang in build-fuzz, each run for
# FUZZ_SECONDS on a copy of its seed corpus fuzz/corpus/{imu,trajectory,config} (never written to).
# Installs clang and the fuzzer runtime itself when missing. CI: `make fuzz FUZZ_SECONDS=20`.
FUZZ_SECONDS ?= 60
FUZZ_TARGETS = imu_csv trajectory config recording
fuzz:
	$(MAKE) deps EXTRA_PACKAGES="clang libclang-rt-14-dev"
	@[ -f build-fuzz/CMakeCache.txt ] || CC=clang CXX=clang++ cmake -S . -B build-fuzz \
	  -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCAMIMU_BUILD_FUZZ=ON -DCAMIMU_BUILD_TESTS=OFF
	cmake --build build-fuzz -j $(JOBS) --target $(addsuffix _fuzz,$(FUZZ_TARGETS))
	@failed=""; for t in $(FUZZ_TARGETS); do \
	  mkdir -p build-fuzz/corpus/$$t build-fuzz/artifacts/$$t; \
	  cp -n fuzz/corpus/$${t%_csv}/* build-fuzz/corpus/$$t/ || exit 1; \
	  echo "camimu: fuzzing $${t}_fuzz for $(FUZZ_SECONDS) s"; \
	  ./build-fuzz/fuzz/$${t}_fuzz -max_total_time=$(FUZZ_SECONDS) -timeout=10 -rss_limit_mb=2048 \
	    -max_len=65536 -print_final_stats=1 -artifact_prefix=build-fuzz/artifacts/$$t/ \
	    build-fuzz/corpus/$$t > build-fuzz/$${t}_fuzz.log 2>&1; rc=$$?; \
	  grep -E "INITED|DONE|stat::number_of_executed_units|stat::average_exec_per_sec" build-fuzz/$${t}_fuzz.log; \
	  [ $$rc = 0 ] || { grep -A 12 -E "ERROR|runtime error" build-fuzz/$${t}_fuzz.log | head -n 30; failed="$$failed $$t"; }; \
	done; \
	[ -z "$$failed" ] || { echo "camimu: fuzz findings in:$$failed (inputs in build-fuzz/artifacts/)"; exit 1; }

clean:
	rm -rf $(BUILD) build-asan build-fuzz build-tsan
