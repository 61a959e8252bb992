# armsim — convenience entry points around CMake/CTest. Quick start: `make demo`, `make test`.
#
# Variables you may override: BUILD_DIR, BUILD_TYPE, JOBS, OUT_DIR, DEMO_SCENARIO, CLANG_FORMAT.

BUILD_DIR     ?= build
BUILD_TYPE    ?= Release
JOBS          ?= $(shell nproc 2>/dev/null || echo 2)
OUT_DIR       ?= out
DEMO_SCENARIO ?= scenarios/paper_square.yaml
DEMO_OUT      ?= $(OUT_DIR)/demo
CLANG_FORMAT  ?= clang-format
ASAN_DIR      ?= build-asan
FUZZ_DIR      ?= build-fuzz
FUZZ_SECONDS  ?= 600

ARMSIM        := $(BUILD_DIR)/bin/armsim
ARMSIM_BENCH  := $(BUILD_DIR)/bin/armsim_bench
# C++ sources under version control (plus new, not-ignored files), for format/format-check.
FORMAT_FILES   = $(shell git ls-files --cached --others --exclude-standard -- '*.h' '*.cc' 2>/dev/null)

.DEFAULT_GOAL := help
MAKEFLAGS += --no-print-directory
.PHONY: help deps configure build demo test test-slurm test-asan fuzz bench format format-check clean

help:
	@echo "armsim make targets:"
	@echo "  make demo          build, run $(DEMO_SCENARIO) into $(DEMO_OUT)/, list the results"
	@echo "  make test          build, run every CTest test (unit tests + scenario regressions)"
	@echo "  make test-slurm    build, start a local 1-node Slurm (root), sweep through it, stop it"
	@echo "  make test-asan     every CTest test built with ASan + UBSan in $(ASAN_DIR)/"
	@echo "  make fuzz          clang + libFuzzer build in $(FUZZ_DIR)/, fuzz each parser $(FUZZ_SECONDS) s"
	@echo "  make bench         build, run the Google Benchmark programs"
	@echo "  make build         install missing deps (if root), configure once, build ($(BUILD_TYPE))"
	@echo "  make deps          check/install the Debian packages in tools/debian-packages.txt"
	@echo "  make configure     cmake -S . -B $(BUILD_DIR) (only if not configured yet)"
	@echo "  make format        clang-format -i all tracked *.h/*.cc"
	@echo "  make format-check  clang-format --dry-run --Werror on the same files"
	@echo "  make clean         remove $(BUILD_DIR)/ and $(OUT_DIR)/"

deps:
	@tools/install-deps.sh

# Configure only once; afterwards CMake's own re-run logic picks up CMakeLists changes.
configure: $(BUILD_DIR)/CMakeCache.txt

$(BUILD_DIR)/CMakeCache.txt: | deps
	cmake -S . -B $(BUILD_DIR) -DCMAKE_BUILD_TYPE=$(BUILD_TYPE)

build: deps configure
	cmake --build $(BUILD_DIR) -j$(JOBS)

# The demo: run one scenario, render its video and plots (off-screen, docs/rendering.md), then
# say where its results are.
demo: build
	$(ARMSIM) run $(DEMO_SCENARIO) -o $(DEMO_OUT)
	$(ARMSIM) render $(DEMO_OUT) -o $(DEMO_OUT)/video.mp4
	$(ARMSIM) plot $(DEMO_OUT)
	@echo ""
	@echo "Demo results in $(abspath $(DEMO_OUT))/:"
	@find $(DEMO_OUT) -type f | sort | sed 's|^|  |'
	@echo "  video.mp4: the true arm (opaque) and the tracker's estimate (cyan ghost), trails,"
	@echo "  target square, errors; plots/: position and orientation error, Table 2, wrist path"

test: build
	ctest --test-dir $(BUILD_DIR) --output-on-failure -j$(JOBS) --timeout 600

# `armsim sweep` through a real single-node Slurm (tools/slurm-local.sh installs and starts
# munge, slurmctld and slurmd; root). The cluster is stopped afterwards whatever the test did;
# the status is the test's (77: skipped), or start's if the cluster did not come up.
test-slurm: build
	@tools/slurm-local.sh start </dev/null; st=$$?; \
	if [ $$st -eq 0 ] || [ $$st -eq 77 ]; then \
	  bash tests/apps/slurm_test.sh $(ARMSIM) $(CURDIR); st=$$?; \
	fi; \
	tools/slurm-local.sh stop; exit $$st

# The whole test suite under AddressSanitizer + UndefinedBehaviorSanitizer (docs/fuzzing.md): a
# separate -O1 build in ASAN_DIR; any report fails the test it happens in. Mesa's llvmpipe (the
# off-screen renderer) is not instrumented; tools/asan.supp lists the leaks it keeps by design.
# use_tls=0: LeakSanitizer's scan of the threads' dynamic TLS reads a stale DTV entry that glibc
# 2.36 leaves after the dlopen of libOSMesa and crashes its own tracer (signal 11, "DTLS 8 at
# 0x17a8"; seen on `armsim render --camera follow`); without TLS roots, the loader's dlopen
# bookkeeping (add_to_global_resize) is the one block that then looks leaked, and is suppressed.
test-asan: deps
	@test -f $(ASAN_DIR)/CMakeCache.txt || cmake -S . -B $(ASAN_DIR) -DCMAKE_BUILD_TYPE=Debug \
	  -DCMAKE_CXX_FLAGS="-O1 -g" -DARMSIM_SANITIZE=address,undefined -DARMSIM_BUILD_BENCH=OFF
	cmake --build $(ASAN_DIR) -j$(JOBS)
	ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 LSAN_OPTIONS=suppressions=$(CURDIR)/tools/asan.supp:print_suppressions=0:use_tls=0 \
	  UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
	  ctest --test-dir $(ASAN_DIR) --output-on-failure -j$(JOBS) --timeout 1800

# libFuzzer targets for the scenario, sweep and IMU CSV readers and the line reader under them
# (docs/fuzzing.md): a separate
# clang build with AddressSanitizer and UndefinedBehaviorSanitizer, only the fuzz programs and
# the libraries under them; each target fuzzed FUZZ_SECONDS (CI: 30) after replaying
# fuzz/regressions/. Exit 1 on a finding.
FUZZ_PACKAGES := clang libclang-rt-14-dev
fuzz:
	@ARMSIM_EXTRA_PACKAGES="$(FUZZ_PACKAGES)" tools/install-deps.sh
	@test -f $(FUZZ_DIR)/CMakeCache.txt || cmake -S . -B $(FUZZ_DIR) -DCMAKE_BUILD_TYPE=RelWithDebInfo \
	  -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ -DARMSIM_FUZZ=ON \
	  -DARMSIM_SANITIZE=address,undefined -DARMSIM_BUILD_TESTS=OFF -DARMSIM_BUILD_BENCH=OFF
	cmake --build $(FUZZ_DIR) -j$(JOBS) --target fuzz_scenario fuzz_sweep fuzz_imu_csv fuzz_chunked_reader
	tools/fuzz.sh $(FUZZ_DIR)/bin $(FUZZ_SECONDS)

bench: build
	$(ARMSIM_BENCH) --benchmark_min_time=1

format:
	@test -n "$(strip $(FORMAT_FILES))" || { echo "format: no *.h/*.cc files found"; exit 0; }
	$(CLANG_FORMAT) -i $(FORMAT_FILES)

format-check:
	@test -n "$(strip $(FORMAT_FILES))" || { echo "format-check: no *.h/*.cc files found"; exit 0; }
	$(CLANG_FORMAT) --dry-run --Werror $(FORMAT_FILES)

clean:
	rm -rf $(BUILD_DIR) $(OUT_DIR) $(FUZZ_DIR) $(ASAN_DIR)
