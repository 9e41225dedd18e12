# lrfcal: thin wrapper over CMake. `make demo` and `make test` are the two
# commands a new user runs; both install missing Debian packages first.
BUILD_DIR ?= build
BUILD_TYPE ?= Release
JOBS ?= $(shell nproc)
# Warnings are errors in CI (CI=true is set there).
WERROR := $(if $(CI),ON,OFF)
LRFCAL := $(BUILD_DIR)/apps/lrfcal
# Where make install puts the libraries, headers, CMake package and command.
PREFIX ?= /usr/local

.PHONY: all deps configure build demo test bench install format format-check clean
.PHONY: fuzz

all: build

deps:
	@bash scripts/install_deps.sh

$(BUILD_DIR)/CMakeCache.txt:
	cmake -S . -B $(BUILD_DIR) -DCMAKE_BUILD_TYPE=$(BUILD_TYPE) -DLRFCAL_WERROR=$(WERROR) \
	  -DLRFCAL_WITH_MRPT=$(if $(filter 1,$(LRFCAL_WITH_MRPT)),ON,OFF)

configure: $(BUILD_DIR)/CMakeCache.txt

build: configure
	cmake --build $(BUILD_DIR) -j $(JOBS)

# Simulates 100 sweeps of the paper's 180-degree LRF at its true pose on the
# asymmetric map, then calibrates from the paper's scenario A guess.
demo: deps
	$(MAKE) build
	@mkdir -p demo
	$(LRFCAL) simulate --map=data/maps/asymmetric.csv --pose=75,0,90 \
	  --sensor=sim180 --sweeps=100 --seed=1 --out=demo/scans.csv
	$(LRFCAL) calibrate --map=data/maps/asymmetric.csv --scans=demo/scans.csv \
	  --sensor=sim180 --x=73.55 --y=-5.28 --theta_deg=73 --truth=75,0,90 --out=demo/result.json \
	  --plot=demo/plot.png
	@echo "report: demo/result.json, plot: demo/plot.png"

# Calibrates the four sensors of data/network/network.yaml at once;
# one has no valid return and fails alone, the others find their poses.
.PHONY: network-demo
network-demo: deps
	$(MAKE) build
	@mkdir -p demo
	$(LRFCAL) network --config=data/network/network.yaml \
	  --out=demo/network.json --plot_dir=demo/network
	@echo "report: demo/network.json, plots: demo/network/<name>.png and demo/network/network.png"

# make test: the suite in BUILD_DIR. With CI set (CI=true in CI) it then
# also runs make test-asan and make fuzz (every fuzz target FUZZ_SECONDS),
# so that CI covers the tests, ASan + UBSan and the fuzzers with this one
# command (.ci/run).
test: deps
	$(MAKE) build
	cd $(BUILD_DIR) && ctest --output-on-failure -j $(JOBS)
ifneq ($(CI),)
	$(MAKE) test-asan
	$(MAKE) fuzz
endif

bench: deps
	$(MAKE) build
	$(BUILD_DIR)/experiments/lrfcal_bench
	$(BUILD_DIR)/experiments/lrfcal_peer_bench

format:
	clang-format -i $$(git ls-files '*.h' '*.cc')

format-check:
	clang-format --dry-run --Werror $$(git ls-files '*.h' '*.cc')

clean:
	rm -rf $(BUILD_DIR) demo

# make install [PREFIX=DIR]: lib/, include/lrfcal/, lib/cmake/lrfcal/ (for
# find_package(lrfcal)) and bin/lrfcal under PREFIX.
install: build
	cmake --install $(BUILD_DIR) --prefix $(PREFIX)

# make test-asan: the whole suite built with clang, AddressSanitizer and
# UndefinedBehaviorSanitizer in ASAN_BUILD_DIR (CMakeLists.txt:
# LRFCAL_SANITIZE; every report is fatal), run with LeakSanitizer on. The
# same tree holds the libFuzzer targets (LRFCAL_FUZZ), so CI builds once
# for both; there ctest replays each target over its seeds. Left out under
# ASan (labels, ASAN_EXCLUDE): install, which builds a consumer against
# the installed, instrumented libraries without the sanitizer runtime, and
# heavy, tests that take minutes under ASan (tests/CMakeLists.txt says
# which and why); make test runs both.
ASAN_BUILD_DIR ?= build-asan
ASAN_EXCLUDE ?= install|heavy
# detect_leaks: LeakSanitizer (on by default on x86_64 Linux; said here so
# it stays on); detect_stack_use_after_return: a pointer into a returned
# frame; check_initialization_order/strict_init_order: static
# initialisation order across files. UBSan: a stack with each report.
# scripts/lsan.supp: third-party leaks, each with its reason (not listed
# when used: the suite checks that an error is one stderr line).
ASAN_ENV := ASAN_OPTIONS=detect_leaks=1:detect_stack_use_after_return=1:check_initialization_order=1:strict_init_order=1:halt_on_error=1 \
  LSAN_OPTIONS=suppressions=$(CURDIR)/scripts/lsan.supp:print_suppressions=0 \
  UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
# -gline-tables-only: stacks with file:line, without full debug info that
# would slow the compile.
ASAN_FLAGS := -O2 -gline-tables-only -DNDEBUG

$(ASAN_BUILD_DIR)/CMakeCache.txt:
	@bash scripts/install_deps.sh clang libclang-rt-dev
	CC=clang CXX=clang++ cmake -S . -B $(ASAN_BUILD_DIR) \
	  -DCMAKE_BUILD_TYPE=RelWithDebInfo \
	  -DCMAKE_C_FLAGS_RELWITHDEBINFO="$(ASAN_FLAGS)" \
	  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="$(ASAN_FLAGS)" \
	  -DLRFCAL_SANITIZE=ON -DLRFCAL_FUZZ=ON \
	  -DLRFCAL_BUILD_EXPERIMENTS=OFF -DLRFCAL_WERROR=$(WERROR)

.PHONY: test-asan
test-asan: deps $(ASAN_BUILD_DIR)/CMakeCache.txt
	cmake --build $(ASAN_BUILD_DIR) -j $(JOBS)
	cd $(ASAN_BUILD_DIR) && $(ASAN_ENV) \
	  ctest --output-on-failure -j $(JOBS) -LE '$(ASAN_EXCLUDE)'

# make fuzz [FUZZ_SECONDS=N]: builds a libFuzzer target per file reader
# (fuzz/; clang, ASan and UBSan, in ASAN_BUILD_DIR) and runs each for
# FUZZ_SECONDS (default 30), JOBS at a time, from the example files; a
# crash fails it and leaves its input in build-asan/fuzz/artifacts/
# (fuzz/run.sh). Copy such an input into fuzz/seeds/<name>/: ctest replays
# it from then on.
FUZZ_SECONDS ?= 30

fuzz: deps $(ASAN_BUILD_DIR)/CMakeCache.txt
	cmake --build $(ASAN_BUILD_DIR) --target lrfcal_fuzzers -j $(JOBS)
	bash fuzz/run.sh $(ASAN_BUILD_DIR) $(FUZZ_SECONDS) $(JOBS)
