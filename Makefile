# vrc: a thin wrapper around CMake and CTest. Every entry point is here.
#
#   make demo       set up what vrc needs to build and run (install-deps.sh minimal),
#                   render the paper's sphere in RTL and software
#   make test       set up everything (install-deps.sh full) and run the test suite
#                   (data tests too when VRC_DATA_DIR points at the real volumes)
#   make install PREFIX=DIR
#                   vrc, its OpenImageIO module, libraries, headers, CMake package,
#                   GTKWave save file and docs under DIR (default /usr/local)
#   make package    a Debian package, $(BUILD)/package/vrc_VERSION_ARCH.deb
#   make test-data  only the tests on the real volumes (needs VRC_DATA_DIR)
#   make bench      speed and error figures of every engine
#   make compat VERILATOR_ROOT=DIR
#                   build against another Verilator in build-verilator-VERSION/
#                   and run the RTL, board, engine and bit-exact tests there
#   make lint       verilator -Wall and Yosys synthesis checks of rtl/, and that
#                   nothing names Verilator's generated internals
#   make formal     yosys-smtbmc (z3) proofs of the datapath: BMC and induction
#   make cross-sim  the RTL under Icarus Verilog against the C++ model, sample by sample
#   make coverage   Verilator line, branch, toggle coverage of every rtl/ module, per
#                   file (not in `make test`: some 15 minutes) -> $(BUILD)/coverage
#   make mutate     single mutations of rtl/ and host/core/datapath.*, each against the
#                   fast tests that should kill it -> $(BUILD)/mutate/report.json
#   make fpga       synthesis, place and route on an iCE40 HX8K board; build/fpga/report.json
#   make fuzz       the parsers, the viewer's request reader and the slice-stack
#                   reader under libFuzzer, FUZZ_SECONDS each (FUZZ_SEED=N replays)
#   make board      the SystemC/TLM board: the 1998 board against the improved one
#   make clean

BUILD ?= build
JOBS  ?= $(shell nproc)
VRC   := $(BUILD)/host/vrc
OUT   ?= out
PREFIX ?= /usr/local
# Which packages `deps` installs (scripts/install-deps.sh): minimal builds and
# runs vrc, full also tests it. Extra CMake options: CMAKE_FLAGS=...
DEPS  ?= full
CMAKE_FLAGS ?=
FUZZ_SECONDS ?= 60

# A relative VRC_DATA_DIR (.ci/run passes ../shared/data) means relative to
# where make runs; ctest runs each test in its own folder, so pass it on absolute.
ifneq ($(strip $(VRC_DATA_DIR)),)
export VRC_DATA_DIR := $(abspath $(VRC_DATA_DIR))
endif

.PHONY: all deps configure build test test-data demo bench lint formal cross-sim \
        coverage mutate fpga fuzz board clean compat install package

# The targets that run tests need them built (-DVRC_BUILD_TESTS=ON) and the
# full set of packages; demo, install and package only the minimal one (the
# tests are then built when GoogleTest happens to be installed).
test test-data cross-sim coverage mutate board: CMAKE_FLAGS += -DVRC_BUILD_TESTS=ON
demo install package: DEPS = minimal

all: build

deps:
	@bash scripts/install-deps.sh $(DEPS)

configure: deps
	@mkdir -p $(BUILD)
	@cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release $(CMAKE_FLAGS) > $(BUILD)/configure.log 2>&1 || \
	  { cat $(BUILD)/configure.log; exit 1; }

build: configure
	@cmake --build $(BUILD) -j $(JOBS)

# Data tests need the real volumes; without VRC_DATA_DIR they are left out
# (and said so), since the project's own tests must pass without them.
# Label `slow` (verif_coverage: `make coverage`) is never part of it.
test: build
	@if [ -n "$$VRC_DATA_DIR" ]; then \
	  [ -d "$$VRC_DATA_DIR" ] || { echo "VRC_DATA_DIR=$$VRC_DATA_DIR: no such folder"; exit 1; }; \
	  cd $(BUILD) && ctest --output-on-failure -j $(JOBS) -LE slow; \
	else \
	  echo "VRC_DATA_DIR is unset: the tests on real volumes (label 'data') are left out;"; \
	  echo "set it to the folder of the walnut, nucleon and hydrogen_atom volumes to run them."; \
	  cd $(BUILD) && ctest --output-on-failure -j $(JOBS) -LE 'data|slow'; \
	fi

test-data: build
	@[ -n "$$VRC_DATA_DIR" ] || { echo "VRC_DATA_DIR is unset: set it to the folder of the real volumes"; exit 1; }
	@[ -d "$$VRC_DATA_DIR" ] || { echo "VRC_DATA_DIR=$$VRC_DATA_DIR: no such folder"; exit 1; }
	@cd $(BUILD) && ctest --output-on-failure -j $(JOBS) -L data

demo: build
	@bash scripts/demo.sh $(VRC) $(OUT)

install: build
	@cmake --install $(BUILD) --prefix $(PREFIX)

package: build
	@cmake --build $(BUILD) --target package
	@ls $(BUILD)/package/*.deb

bench: build
	@$(VRC) bench --out $(OUT)/bench

compat: deps
	@bash scripts/compat.sh "$(VERILATOR_ROOT)"

lint: deps
	@bash scripts/lint.sh

formal: deps
	@bash scripts/formal.sh $(BUILD)/formal

cross-sim: configure
	@cmake --build $(BUILD) --target gen_vectors -j $(JOBS)
	@bash scripts/cross_sim.sh $(BUILD)/tests/cross_sim/gen_vectors $(BUILD)/cross_sim

coverage: configure
	@bash scripts/coverage.sh $(BUILD)

# Slow (minutes): not part of `make test`, which runs one mutant as a check.
mutate: configure
	@cmake --build $(BUILD) --target gen_vectors -j $(JOBS)
	@python3 scripts/mutate.py --out $(BUILD)/mutate --gen $(BUILD)/tests/cross_sim/gen_vectors

fpga: deps
	@bash scripts/fpga.sh

board: build
	@cd $(BUILD) && ctest --output-on-failure -V -R 'Systemc|BusTiming' | \
	  grep -E 'board,|kernel mode|tests passed|Failed'

fuzz: deps
	@bash tests/fuzz/run.sh $(FUZZ_SECONDS)

clean:
	rm -rf $(BUILD) $(BUILD).configure.log $(OUT)
