# bonepose: the user's entry point.  A thin front end over CMake.
#
#   make              build everything (installs missing Debian packages)
#   make check        build and run every test through ctest
#   make check SANITIZE=1   the same under AddressSanitizer and UBSan
#   make check-slurm  tools/sweep on a real single-node Slurm (root; ~20 s)
#   make paper        the paper's study, end to end (see README.md)
#   make install PREFIX=/usr/local DESTDIR=...
#   make bench        benchmarks (not part of check)
#   make fuzz FUZZ_SECONDS=600   libFuzzer harnesses under ASan + UBSan
#   make clean

PREFIX ?= /usr/local
SANITIZE ?= 0
WERROR ?= 0
JOBS ?= $(shell nproc 2>/dev/null || echo 2)
ifeq ($(SANITIZE),1)
BUILD ?= build-sanitize
else
BUILD ?= build
endif
CMAKE_FLAGS = -DCMAKE_INSTALL_PREFIX=$(PREFIX) \
	-DBONEPOSE_SANITIZE=$(if $(filter 1,$(SANITIZE)),ON,OFF) \
	-DBONEPOSE_WERROR=$(if $(filter 1,$(WERROR)),ON,OFF)

FUZZ_SECONDS ?= 60

.PHONY: all deps configure build check check-slurm check-valgrind test paper install bench fuzz clean distclean

all: build

deps:
	@tools/install-deps --check >/dev/null 2>&1 || tools/install-deps

$(BUILD)/CMakeCache.txt: | deps
	cmake -S . -B $(BUILD) $(CMAKE_FLAGS)

configure: deps
	cmake -S . -B $(BUILD) $(CMAKE_FLAGS)

build: configure
	cmake --build $(BUILD) -j $(JOBS)

check: build
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

test: check

# tools/sweep's Slurm job array on a single-node Slurm that the test starts
# and stops itself (tests/slurm/slurm.sh; root, Debian's slurm-wlm).
check-slurm: build
	@tools/install-deps --check --slurm >/dev/null 2>&1 || tools/install-deps --slurm
	BP_BIN=$(CURDIR)/$(BUILD) BP_SRC=$(CURDIR) bash tests/slurm/slurm.sh

# The end-to-end tests with every program under valgrind memcheck.
check-valgrind: build
	cd $(BUILD) && BP_VALGRIND=1 ctest --output-on-failure -j $(JOBS) -R '^cli\.'

paper: build
	tools/paper-study --bindir $(BUILD) $(PAPER_FLAGS)

install: build
	DESTDIR=$(DESTDIR) cmake --install $(BUILD)

bench: build
	tools/bench --bindir $(BUILD)

fuzz: deps
	tools/fuzz --seconds $(FUZZ_SECONDS)

clean:
	rm -rf build build-sanitize build-fuzz

distclean: clean
