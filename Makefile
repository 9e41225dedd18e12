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
	cmake -S . -B $(BUILD_DIR) -DCMAKE_BUILD_TYPE=$(BUILD_TYPE) -DLRFCAL_WERROR=$(WERROR)

configure: $(BUILD_DIR)/CMakeCache.txt

build: configure
	cmake --build $(BUILD_DIR) -j $(JOBS)

# Simulates 100 sweeps of the paper's 180-degree LRF at its true pose on the
# asymmetric map, then calibrates from the paper's scenario A guess.
demo: deps
	$(MAKE) build
	@mkdir -p demo
	$(LRFCAL) simulate --map=experiments/maps/asymmetric.csv --pose=75,0,90 \
	  --sensor=sim180 --scans=100 --seed=1 --out=demo/scans.csv
	$(LRFCAL) calibrate --map=experiments/maps/asymmetric.csv --scans=demo/scans.csv \
	  --sensor=sim180 --x=73.55 --y=-5.28 --theta_deg=73 --truth=75,0,90 --out=demo/result.json \
	  --plot=demo/plot.png
	@echo "report: demo/result.json, plot: demo/plot.png"

# Calibrates the four sensors of experiments/network/network.yaml at once;
# one has no valid return and fails alone, the others find their poses.
.PHONY: network-demo
network-demo: deps
	$(MAKE) build
	@mkdir -p demo
	$(LRFCAL) network --config=experiments/network/network.yaml \
	  --out=demo/network.json --plot_dir=demo/network
	@echo "report: demo/network.json, plots: demo/network/<name>.png and demo/network/network.png"

test: deps
	$(MAKE) build
	cd $(BUILD_DIR) && ctest --output-on-failure -j $(JOBS)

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

# make fuzz [FUZZ_SECONDS=N]: builds a libFuzzer target per file reader
# (fuzz/; clang, ASan and UBSan, in build-fuzz) and runs each for
# FUZZ_SECONDS (default 30) from the example files; a crash fails it and
# leaves its input in build-fuzz/fuzz/artifacts/ (fuzz/run.sh).
FUZZ_BUILD_DIR ?= build-fuzz
FUZZ_SECONDS ?= 30

$(FUZZ_BUILD_DIR)/CMakeCache.txt:
	@bash scripts/install_deps.sh clang libclang-rt-dev
	CC=clang CXX=clang++ cmake -S . -B $(FUZZ_BUILD_DIR) \
	  -DCMAKE_BUILD_TYPE=RelWithDebInfo -DLRFCAL_FUZZ=ON \
	  -DLRFCAL_BUILD_TESTS=OFF -DLRFCAL_BUILD_EXPERIMENTS=OFF -DLRFCAL_WERROR=$(WERROR)

fuzz: deps $(FUZZ_BUILD_DIR)/CMakeCache.txt
	cmake --build $(FUZZ_BUILD_DIR) --target lrfcal_fuzzers -j $(JOBS)
	bash fuzz/run.sh $(FUZZ_BUILD_DIR) $(FUZZ_SECONDS)
