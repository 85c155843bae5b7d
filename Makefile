# SPDX-License-Identifier: MIT
# vrc: a thin wrapper around CMake and CTest. Every entry point is here.
#
#   make / make build
#                   configure and build everything; installs nothing: says which
#                   packages are missing and stops when the build needs one
#   make deps       install the Debian packages (scripts/install-deps.sh; DEPS=minimal
#                   for only what vrc needs to build and run)
#   make demo       install what the demo needs (install-deps.sh demo), build vrc with
#                   the model the demo uses first (on a fresh build folder: the
#                   others come with make build or make test), render the paper's
#                   sphere in RTL and software
#   make test       install everything (install-deps.sh full), build, fetch the real
#                   volumes (make data) and run the test suite; without the volumes
#                   their tests are skipped, and it says why in one line
#   make data       the real volumes (walnut, nucleon, hydrogen atom) into $(BUILD)/data
#                   by their content links (tests/data/), from VRC_DATA_STORE
#                   (default ../shared/data when it is there), else their public
#                   sources; every file's sha256 checked, a wrong one refused
#   make install PREFIX=DIR
#                   vrc, its OpenImageIO module, libraries, headers, CMake package,
#                   GTKWave save file and docs under DIR (default /usr/local)
#   make package    a Debian package, $(BUILD)/package/vrc_VERSION_ARCH.deb
#   make test-data  only the tests on the real volumes (make data must have them)
#   make bench      speed and error figures of every engine
#   make bench-peer vrc beside VTK 9.1's fixed-point ray caster on the walnut CT, warm,
#                   1 and 2 threads, and the two pictures' difference (scripts/bench_peer.py;
#                   installs Debian's VTK and Xvfb, install-deps.sh peer; not in make test;
#                   PEER_FLAGS=... for the script, e.g. "--map bone --renders 31")
#   make compat VERILATOR_ROOT=DIR
#                   build against another Verilator in build-verilator-VERSION/
#                   and run the RTL, board, engine and bit-exact tests there
#   make lint       verilator -Wall and Yosys synthesis checks of rtl/, and that
#                   nothing names Verilator's generated internals
#   make formal     yosys-smtbmc (z3) proofs of the datapath: BMC and induction;
#                   the shading stage for every input (ABC and z3)
#   make cross-sim  the RTL under Icarus Verilog against the C++ model, sample by sample;
#                   the whole ray-casting core against Verilator, one frame bit for bit
#   make coverage   Verilator line, branch, toggle coverage of every rtl/ module, per
#                   file (not in `make test`: some 15 minutes) -> $(BUILD)/coverage
#   make mutate     single mutations of rtl/ and host/core/datapath.*, each against the
#                   fast tests that should kill it -> $(BUILD)/mutate/report.json
#   make fpga       synthesis, place and route on an iCE40 HX8K board; build/fpga/report.json,
#                   then make fpga-raycast
#   make fpga-raycast  one pipeline of the ray-casting core on the iCE40 UP5K, else the
#                   HX8K; build/fpga/raycast/report.json
#   make fuzz       the parsers, the viewer's request reader and the slice-stack
#                   reader under libFuzzer, FUZZ_SECONDS each (FUZZ_SEED=N replays)
#   make board      the SystemC/TLM board: the 1998 board against the improved one
#   make clean

BUILD ?= build
JOBS  ?= $(shell nproc)
VRC   := $(BUILD)/host/vrc
OUT   ?= out
PREFIX ?= /usr/local
# Which packages `deps` installs (scripts/install-deps.sh): demo builds vrc
# and runs the demo, minimal builds and runs vrc, full also tests it. Extra CMake options: CMAKE_FLAGS=...
DEPS  ?= full
CMAKE_FLAGS ?=
FUZZ_SECONDS ?= 60

# The object store of the real volumes (cmake/data.cmake): a relative one
# (.ci/run passes ../shared/data) is taken from where make runs.
ifneq ($(strip $(VRC_DATA_STORE)),)
CMAKE_FLAGS += -DVRC_DATA_STORE=$(abspath $(VRC_DATA_STORE))
endif
# vrc bench reads VRC_DATA_DIR, the folder of the real volumes: absolute, and
# by default make data's.
ifneq ($(strip $(VRC_DATA_DIR)),)
export VRC_DATA_DIR := $(abspath $(VRC_DATA_DIR))
endif

# The widths of the RTL models (a model a width, flavour and core, each a
# Verilator run and a compile): every one for make build and make test; on
# a fresh build folder, make demo builds the single core at DEMO_WIDTHS only
# (and no interleaved core: the demo renders with the single one).
ALL_WIDTHS  := 8;9;10;11;12;13;14;15;16
ALL_SC_WIDTHS := 8;12;16
DEMO_WIDTHS ?= 12

.PHONY: all deps check-deps configure build test test-data data demo bench bench-peer lint formal \
        cross-sim coverage mutate fpga fpga-raycast fuzz board clean compat install package

# The targets that run tests need them built (-DVRC_BUILD_TESTS=ON) and the
# full set of packages; demo, install and package only the minimal one (the
# tests are then built when GoogleTest happens to be installed).
# (The coverage models too: a folder first configured without tests, by
# make demo say, has them cached off.)
test test-data cross-sim coverage mutate board: CMAKE_FLAGS += -DVRC_BUILD_TESTS=ON \
  -DVRC_REGRESS_COVERAGE=ON
install package bench-peer: DEPS = minimal
demo: DEPS = demo
# Plain make and make build install nothing (DEPS_STEP = check); these do.
DEPS_STEP = check
demo test test-data install package bench bench-peer cross-sim coverage mutate board: DEPS_STEP = $(DEPS)

all: build

deps:
	@bash scripts/install-deps.sh $(DEPS)

check-deps:
	@bash scripts/install-deps.sh check

configure:
	@bash scripts/install-deps.sh $(DEPS_STEP)
	@mkdir -p $(BUILD)
	@echo "== configure $(BUILD) (log: $(BUILD)/configure.log)"
	@cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release "-DVRC_RTL_WIDTHS=$(ALL_WIDTHS)" \
	  "-DVRC_IL_WIDTHS=$(ALL_WIDTHS)" "-DVRC_SC_WIDTHS=$(ALL_SC_WIDTHS)" $(CMAKE_FLAGS) > $(BUILD)/configure.log 2>&1 || \
	  { cat $(BUILD)/configure.log; exit 1; }

build: configure
	@bash scripts/build.sh $(BUILD) -j $(JOBS)

# The real volumes: one line, and exit 1 when they are not had (make test
# goes on without them: their tests are skipped, with the line's reason).
data: configure
	@bash scripts/data.sh $(BUILD)

# Every test but label `slow` (verif_coverage: `make coverage`). The data
# tests run when make data had the volumes; otherwise ctest shows them as
# skipped, and data.sh's line says why.
# DATA_REQUIRED=1 (.ci/run with the store beside it): no volumes, no test.
test: build
	@bash scripts/data.sh $(BUILD) || [ -z "$(DATA_REQUIRED)" ]
	@cd $(BUILD) && ctest --output-on-failure -j $(JOBS) -LE slow

test-data: build
	@bash scripts/data.sh $(BUILD)
	@cd $(BUILD) && ctest --output-on-failure -j $(JOBS) -L data

# The demo: on a fresh build folder, vrc with the demo's widths only (a few
# minutes on two cores); make build or make test adds the other widths to
# the same folder later, keeping what the demo built. On a folder already
# configured, the widths it has.
demo:
	@bash scripts/install-deps.sh $(DEPS_STEP)
	@mkdir -p $(BUILD)
	@if [ ! -f $(BUILD)/CMakeCache.txt ]; then \
	  echo "== configure $(BUILD) for the demo: the single core at $(DEMO_WIDTHS) bits (make build adds the rest; log: $(BUILD)/configure.log)"; \
	  cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release "-DVRC_RTL_WIDTHS=$(DEMO_WIDTHS)" \
	    -DVRC_IL_WIDTHS= "-DVRC_SC_WIDTHS=$(DEMO_WIDTHS)" -DVRC_REGRESS_COVERAGE=OFF $(CMAKE_FLAGS) > $(BUILD)/configure.log 2>&1 || \
	    { cat $(BUILD)/configure.log; exit 1; }; \
	fi
	@echo "== build vrc ($(JOBS) jobs; the percentage is of the vrc target's steps)"
	@bash scripts/build.sh $(BUILD) -j $(JOBS) --target vrc
	@bash scripts/demo.sh $(VRC) $(OUT)

install: build
	@cmake --install $(BUILD) --prefix $(PREFIX)

package: build
	@bash scripts/build.sh $(BUILD) --target package
	@ls $(BUILD)/package/*.deb

bench: build
	@if [ -z "$$VRC_DATA_DIR" ] && [ -f $(BUILD)/data/READY ]; then export VRC_DATA_DIR=$(abspath $(BUILD))/data; fi; \
	  $(VRC) bench --out $(OUT)/bench

# The module, the walnut (make data) and VTK; the script runs under the
# Python the module was built for, and under xvfb-run without a display.
PEER_FLAGS ?=
bench-peer: configure
	@bash scripts/install-deps.sh peer
	@bash scripts/build.sh $(BUILD) --target vrc_python -j $(JOBS)
	@bash scripts/data.sh $(BUILD)
	@python3 scripts/bench_peer.py --build $(BUILD) $(PEER_FLAGS)

compat: deps
	@bash scripts/compat.sh "$(VERILATOR_ROOT)"

lint: deps
	@bash scripts/lint.sh

formal: deps
	@bash scripts/formal.sh $(BUILD)/formal

cross-sim: configure
	@bash scripts/build.sh $(BUILD) --target gen_vectors rc_xsim_record -j $(JOBS)
	@bash scripts/cross_sim.sh $(BUILD)/tests/cross_sim/gen_vectors $(BUILD)/cross_sim
	@bash scripts/rc_cross_sim.sh $(BUILD)/tests/cross_sim/rc_xsim_record $(BUILD)/cross_sim/raycast

coverage: configure
	@bash scripts/coverage.sh $(BUILD)

# Slow (minutes): not part of `make test`, which runs one mutant as a check.
mutate: configure
	@bash scripts/build.sh $(BUILD) --target gen_vectors rc_xsim_record -j $(JOBS)
	@python3 scripts/mutate.py --out $(BUILD)/mutate --gen $(BUILD)/tests/cross_sim/gen_vectors

fpga: deps
	@bash scripts/fpga.sh
	@bash scripts/fpga_raycast.sh

fpga-raycast: deps
	@bash scripts/fpga_raycast.sh

board: build
	@cd $(BUILD) && ctest --output-on-failure -V -R 'Systemc|BusTiming' | \
	  grep -E 'board,|kernel mode|tests passed|Failed'

fuzz: deps
	@bash tests/fuzz/run.sh $(FUZZ_SECONDS)

clean:
	rm -rf $(BUILD) $(BUILD).configure.log $(OUT)
