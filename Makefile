# sitenav — the two commands: `make demo` and `make test`. Everything installs itself.
JOBS ?= $(shell nproc 2>/dev/null || echo 2)
FUZZ_SECONDS ?= 5
CMAKE_COMMON := -DCMAKE_EXPORT_COMPILE_COMMANDS=ON

PREFIX ?= /usr/local

.PHONY: all deps build demo readme-images install test test-release test-embed test-asan test-tsan test-fuzz bench bench-deps clean

all: build

deps:
	@bash scripts/install-deps.sh

build: deps
	cmake -S . -B build/release -DCMAKE_BUILD_TYPE=Release $(CMAKE_COMMON) > /dev/null
	cmake --build build/release -j $(JOBS) -- --no-print-directory
	@echo "CLI: build/release/bin/sitenav"

demo: build
	mkdir -p out
	build/release/bin/sitenav demo --out-dir out

# The pictures of README.md and docs/TRAJECTORY.md (docs/img/), made by the CLI.
readme-images: build
	bash scripts/readme-images.sh build/release/bin/sitenav

# Installs the headers, libraries, the CLI, the CMake package (lib/cmake/sitenav) and the Python
# module (lib/python3/dist-packages) into PREFIX.
install: build
	cmake --install build/release --prefix $(PREFIX)

test: test-release test-embed test-asan test-tsan test-fuzz

test-release: build
	ctest --test-dir build/release --output-on-failure -j $(JOBS) --timeout 900

# examples/embed built against a temporary install prefix (find_package(sitenav)); its plan must
# be the CLI's, to the millimetre; examples/embed_core finds the core alone (Eigen only).
test-embed: build
	rm -rf build/embed-prefix build/embed build/embed-core
	cmake --install build/release --prefix build/embed-prefix > /dev/null
	cmake -S examples/embed -B build/embed -DCMAKE_PREFIX_PATH=$(CURDIR)/build/embed-prefix > /dev/null
	cmake --build build/embed -- --no-print-directory > /dev/null
	@bash scripts/check-embed.sh build/embed/plan_once build/embed-prefix/bin/sitenav
	@bash scripts/check-embed-core.sh build/embed-prefix build/embed-core
	PYTHONPATH=build/embed-prefix/lib/python3/dist-packages /usr/bin/python3 -c \
	  'import sitenav; print("embed: python module", sitenav.__version__, "from the prefix")'

# Unit tests again under AddressSanitizer + UndefinedBehaviorSanitizer (tests labelled `slow` skipped).
test-asan: deps
	cmake -S . -B build/asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSITENAV_SANITIZE=ON -DSITENAV_BUILD_APPS=OFF $(CMAKE_COMMON) > /dev/null
	cmake --build build/asan -j $(JOBS)
	ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 LSAN_OPTIONS=suppressions=$(CURDIR)/tests/lsan.supp \
	  ctest --test-dir build/asan --output-on-failure -j $(JOBS) -LE slow --timeout 900

# The tests of code called from several threads at once (tests/<stage>/threads_*.cpp, label
# `threads`: one planner shared by threads, the batch's work queue) under ThreadSanitizer; only
# those tests and the core library are built (at -O1: half the compile time of -O2). The
# script scripts/run-tsan.sh turns address-space randomisation off where the kernel's is too
# wide for the sanitizer.
test-tsan: deps
	cmake -S . -B build/tsan -DCMAKE_BUILD_TYPE=None "-DCMAKE_CXX_FLAGS=-O1 -g1" -DSITENAV_TSAN=ON -DSITENAV_BUILD_APPS=OFF -DSITENAV_BUILD_PYTHON=OFF $(CMAKE_COMMON) > /dev/null
	bash scripts/run-tsan.sh cmake --build build/tsan -j $(JOBS) --target threaded_tests
	TSAN_OPTIONS=halt_on_error=1:second_deadlock_stack=1 bash scripts/run-tsan.sh \
	  ctest --test-dir build/tsan --output-on-failure -j $(JOBS) -L threads --timeout 900

# libFuzzer targets for every parser, a few seconds each from the seed corpus in fuzz/corpus.
test-fuzz: deps
	CC=clang CXX=clang++ cmake -S . -B build/fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSITENAV_FUZZ=ON $(CMAKE_COMMON) > /dev/null
	cmake --build build/fuzz -j $(JOBS) --target fuzzers
	bash scripts/run-fuzzers.sh build/fuzz/fuzz $(FUZZ_SECONDS)

bench-deps:
	@bash scripts/install-deps.sh --bench

bench: bench-deps
	cmake -S . -B build/bench -DCMAKE_BUILD_TYPE=Release -DSITENAV_BUILD_BENCH=ON $(CMAKE_COMMON) > /dev/null
	cmake --build build/bench -j $(JOBS)
	bash scripts/run-bench.sh build/bench

clean:
	rm -rf build out
