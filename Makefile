# animix - the README's commands.
#   make test      build everything with -Werror and run the whole test suite
#   make demo      build and run the main job
#   make sanitize  the test suite built with ASan + UBSan
#   make bench     build the benchmarks in Release and run them (docs/performance.md)
#   make install   install headers, libraries, CMake package and pkg-config file (PREFIX=/usr/local)
#   make clean
BUILD    ?= build
ASAN     ?= build-asan
PREFIX   ?= /usr/local
JOBS     ?= $(shell nproc 2>/dev/null || echo 2)
CMAKE_FLAGS ?=

.PHONY: all deps configure build test demo sanitize install clean

all: build

deps:
	@sh scripts/ensure-deps.sh

configure: deps
	@cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DAMX_WERROR=ON \
	    -DCMAKE_INSTALL_PREFIX=$(PREFIX) $(CMAKE_FLAGS) >/dev/null

build: configure
	@cmake --build $(BUILD) -j $(JOBS)

test: build
	@cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

demo: build
	@$(BUILD)/tools/animix demo

sanitize: deps
	@cmake -S . -B $(ASAN) -DCMAKE_BUILD_TYPE=Debug -DAMX_WERROR=ON -DAMX_SANITIZE=ON $(CMAKE_FLAGS) >/dev/null
	@cmake --build $(ASAN) -j $(JOBS)
	@cd $(ASAN) && ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1 \
	    ctest --output-on-failure -j $(JOBS)

install: build
	@cmake --install $(BUILD)

clean:
	@rm -rf $(BUILD) $(ASAN)

# make bench: the benchmarks in a Release build (-O3, as CMake's Release type gives;
# BENCH_FLAGS passes extra bench_anim options, e.g. BENCH_FLAGS="--only mix3_model").
# Results and method: docs/performance.md.
BENCH_BUILD ?= build-bench
BENCH_FLAGS ?=
.PHONY: bench
bench: deps
	@cmake -S . -B $(BENCH_BUILD) -DCMAKE_BUILD_TYPE=Release $(CMAKE_FLAGS) >/dev/null
	@cmake --build $(BENCH_BUILD) -j $(JOBS) --target bench_anim bench_load bench_ik
	@uptime
	@$(BENCH_BUILD)/bench/bench_anim $(BENCH_FLAGS)
	@$(BENCH_BUILD)/bench/bench_load --runs 11
	@$(BENCH_BUILD)/bench/bench_ik
