# bonepose: the user's entry point.  A thin front end over CMake.
#
#   make              build everything into build/ (programs in build/bin)
#   make check        build and run every test through ctest
#   make check SANITIZE=1   the same under AddressSanitizer and UBSan
#   make check-slurm  tools/sweep on a real single-node Slurm (root; ~20 s)
#   make check-ssh    tools/sweep over real ssh logins to this machine (root)
#   make check-external BP_TRC_DIR=DIR   the tests of recordings not in the
#                     tree (tests/external: the OpenSim Rajagopal TRC trials)
#   make paper        the paper's study, end to end, with 10 artifact
#                     realisations per driver model (see README.md)
#   make paper-full   the same with 400 realisations per driver model,
#                     through tools/sweep (13 minutes on 2 cores: bonepose(7))
#   make install      install (PREFIX=/usr/local by default; DESTDIR=...)
#   make bench        benchmarks (not part of check)
#   make check-valgrind   the end-to-end tests under valgrind memcheck
#   make fuzz FUZZ_SECONDS=600   libFuzzer harnesses under ASan + UBSan
#                         (FUZZ=c3d: one harness; see doc/fuzzing.md)
#   make fuzz-smoke       every harness briefly on its corpus (CI)
#   make clean        the build directories
#   make distclean    everything generated: builds, out/, bench-results/
#
# Missing Debian packages are installed as root (tools/install-deps) or
# named otherwise: make, make install and make paper need the build
# packages only (make paper gnuplot too for its figures), make check the
# test tools too.  Check is for the unit tests alone: configured without
# it, a build says the unit tests are off, and its ctest fails on a test
# that says why; make check installs Check before it configures.
#
# PREFIX is given to CMake only when set on the command line or in the
# environment, so "make PREFIX=/opt/bp" then "make install" installs into
# /opt/bp: the build directory keeps the prefix it was configured with.

SANITIZE ?= 0
WERROR ?= 0
JOBS ?= $(shell nproc 2>/dev/null || echo 2)
ifeq ($(SANITIZE),1)
BUILD ?= build-sanitize
else
BUILD ?= build
endif
CMAKE_FLAGS = -DBONEPOSE_SANITIZE=$(if $(filter 1,$(SANITIZE)),ON,OFF) \
	-DBONEPOSE_WERROR=$(if $(filter 1,$(WERROR)),ON,OFF)
ifdef PREFIX
CMAKE_FLAGS += -DCMAKE_INSTALL_PREFIX=$(PREFIX)
endif
BIN = $(CURDIR)/$(BUILD)/bin

FUZZ_SECONDS ?= 60
FUZZ_SMOKE_SECONDS ?= 20
FUZZ ?=
FUZZ_JOBS ?= 1

.PHONY: all deps deps-test deps-plot configure build check \
	check-slurm check-ssh check-external check-valgrind test paper paper-full paper-frequencies install bench fuzz \
	fuzz-smoke clean distclean

all: build

deps:
	@tools/install-deps --check --build >/dev/null 2>&1 || tools/install-deps --build

deps-test:
	@tools/install-deps --check --test >/dev/null 2>&1 || tools/install-deps --test

# gnuplot draws the figures only: without it they are left out.
deps-plot:
	@tools/install-deps --check --plot >/dev/null 2>&1 || tools/install-deps --plot \
		|| echo "make: gnuplot could not be installed: no figures"

$(BUILD)/CMakeCache.txt: | deps
	cmake -S . -B $(BUILD) $(CMAKE_FLAGS)

# The goals that run tests have their packages (Check) installed before
# the configure that looks for them, also under make -j.
CHECK_GOALS = check test check-valgrind check-slurm check-ssh check-external
configure: deps $(if $(filter $(CHECK_GOALS),$(MAKECMDGOALS)),deps-test)
	cmake -S . -B $(BUILD) $(CMAKE_FLAGS)

build: configure
	cmake --build $(BUILD) -j $(JOBS)

check: deps-test build
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

test: check

# tools/sweep's Slurm job array on a single-node Slurm that the test starts
# and stops itself (tests/slurm/slurm.sh; root, Debian's slurm-wlm).
check-slurm: deps-test build
	@tools/install-deps --check --slurm >/dev/null 2>&1 || tools/install-deps --slurm
	BP_BIN="$(BIN)" BP_SRC="$(CURDIR)" bash tests/slurm/slurm.sh; st=$$?; [ $$st = 0 ] || [ $$st = 77 ]

# tools/sweep run-local --sshlogin through a real OpenSSH server that the
# test starts and stops itself (tests/ssh/ssh.sh; root, openssh-server).
# A skip (77: not root, or no sshd can run here) is not a failure.
check-ssh: deps-test build
	@tools/install-deps --check --ssh >/dev/null 2>&1 || tools/install-deps --ssh \
		|| echo "check-ssh: openssh-server could not be installed: the test skips"
	BP_BIN="$(BIN)" BP_SRC="$(CURDIR)" bash tests/ssh/ssh.sh; st=$$?; [ $$st = 0 ] || [ $$st = 77 ]

# The tests of recordings that cannot be in the tree, their licence being
# unstated (tests/external): BP_TRC_DIR must name the folder of the OpenSim
# Rajagopal trials (rajagopal-static_walk_1.trc,
# rajagopal-motion_capture_walk.trc); each test fails, saying so, when it
# does not.  Not part of make check, whose every test has its data here.
check-external: deps-test build
	@st=0; for t in tests/external/*.sh; do \
		case $$t in */lib.sh) continue ;; esac; \
		BP_BIN="$(BIN)" BP_SRC="$(CURDIR)" BP_TRC_DIR="$(BP_TRC_DIR)" bash $$t \
			&& echo "PASS: $$t" || { echo "FAIL: $$t"; st=1; }; \
	done; exit $$st

# The end-to-end tests with every program under valgrind memcheck
# (tests/tools/vgrun): a memory error fails a test on any path, a definite
# leak when the program succeeds.
check-valgrind: deps-test build
	cd $(BUILD) && BP_VALGRIND=1 ctest --output-on-failure -j $(JOBS) -R '^cli\.'

# PAPER_FLAGS: more options of tools/paper-study (for both goals).
paper: deps-plot build
	tools/paper-study --bindir "$(BIN)" $(PAPER_FLAGS)

# The full realisation study: every frequency known to +-0.05 (400
# realisations per driver model), as tools/sweep tasks on GNU parallel
# (PAPER_FLAGS='--sweep slurm' for a Slurm cluster), progress on standard
# error; an interrupted run goes on where it stopped.
paper-full: deps-plot deps-test build
	tools/paper-study --bindir "$(BIN)" --realisations 400 --sweep local --out out/paper-full $(PAPER_FLAGS)

# (its former name)
paper-frequencies: paper-full

install: build
	DESTDIR="$(DESTDIR)" cmake --install $(BUILD)

bench: build
	tools/bench --bindir "$(BIN)"

fuzz: deps
	tools/fuzz --seconds $(FUZZ_SECONDS) --jobs $(FUZZ_JOBS) $(FUZZ)

fuzz-smoke: deps
	tools/fuzz --seconds $(FUZZ_SMOKE_SECONDS) $(FUZZ)

clean:
	rm -rf build build-sanitize build-fuzz

# Everything a build, a test or a study leaves in the tree (bench-results/
# holds this machine's measurements: ignored by git, removed here).
distclean: clean
	rm -rf build-* out bench-results fuzz-*.log
