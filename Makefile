# primer: the two set-up commands of a fresh machine.
#   make demo   install missing Debian packages, build Release into build/, run `build/primer demo`
#   make test   the same, then the whole test suite (ctest)
# `make test-sanitize`: the suite once more under ASan + UBSan (not in CI for now: .ci/run says why).
.PHONY: demo test deps build test-sanitize bench

PACKAGES := cmake make g++ libeigen3-dev libboost-dev libyaml-cpp-dev nlohmann-json3-dev \
            libcli11-dev libgtest-dev libbenchmark-dev libglpk-dev gnuplot-nox
JOBS ?= $(shell nproc)
# ccache, where the machine has it, only shortens rebuilds; a fresh machine builds without it.
LAUNCHER := $(if $(shell command -v ccache),-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)

deps:
	@missing=""; \
	for p in $(PACKAGES); do \
	  dpkg-query -W -f='$${Status}' $$p 2>/dev/null | grep -q "install ok installed" || missing="$$missing $$p"; \
	done; \
	if [ -n "$$missing" ]; then \
	  if [ "$$(id -u)" != 0 ]; then \
	    echo "primer needs Debian packages that are not installed. Run as root:"; \
	    echo "  apt-get update && apt-get install -y --no-install-recommends$$missing"; \
	    exit 1; \
	  fi; \
	  apt-get update && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends $$missing; \
	fi

build: deps
	cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DPRIMER_BUILD_TESTS=ON $(LAUNCHER)
	cmake --build build -j$(JOBS)

demo: build
	./build/primer demo

test: build
	ctest --test-dir build --output-on-failure -j$(JOBS)

# The suite once more under AddressSanitizer + UndefinedBehaviorSanitizer, with a twentieth of the
# randomised trials (PRIMER_TEST_SCALE). Built at -O0 without debug information: with -g the
# template-heavy sources take 4 times longer to compile. It takes much longer than the Release
# suite (its tests alone 27 min on 2 cores, session 5); CI ran it after `make test` until session 6
# (.ci/run says why it is out for now).
# Left out under the sanitizers: the three command-line tests that solve every example again
# (the demo and the example sweeps; the first two took 221 s and 229 s under ASan in session 5); each example's
# solver is a library test here, and the command-line paths have their own, smaller tests. And two
# that passed ctest's 600 s limit under ASan at -O0 in session 10: the nonlinear departure search
# with its 24-solve brute-force grid (4.4 s in Release; valgrind memcheck ran it clean in session
# 8) and the command-line fuel closed loop (1.8 s in Release; its solver's closed-loop tests,
# ClosedLoop.*, pass under the sanitizers).
SANITIZE_EXCLUDE := Cli\.DemoWritesTheReport|Cli\.EveryAttitudeExampleSolves|CliOrbits\.EveryTransferAndThrustExampleSolves|TransferDeparture\.NonlinearScanFindsAMinimumFarFromEveryLinearMinimum|Cli\.FuelClosedLoop
test-sanitize: deps
	cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=None -DCMAKE_CXX_FLAGS=-O0 -DPRIMER_SANITIZE=ON -DPRIMER_BUILD_TESTS=ON $(LAUNCHER)
	cmake --build build-asan -j$(JOBS)
	PRIMER_TEST_SCALE=0.05 ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 \
	  ctest --test-dir build-asan --output-on-failure -j$(JOBS) -E '$(SANITIZE_EXCLUDE)'

bench: deps
	cmake -S . -B build-bench -DCMAKE_BUILD_TYPE=Release -DPRIMER_BUILD_BENCHMARKS=ON $(LAUNCHER)
	cmake --build build-bench -j$(JOBS)
	for b in build-bench/bench/bench_*; do $$b; done
