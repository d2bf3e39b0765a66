# animix - the README's commands.
#   make test      build everything with -Werror and run the whole test suite
#                  (REQUIRE_ALL=1: a skipped test is a failure, as in CI)
#   make demo      build the library and the tool (build/tools/animix) and run the main job
#   make sanitize  the test suite built with ASan + UBSan
#   make install   install headers, libraries, CMake package and pkg-config file (PREFIX=/usr/local)
#   make bench     build the benchmarks in Release and run them (docs/performance.md)
#   make fuzz      build the libFuzzer targets with clang and run each for FUZZ_SECONDS (default 60)
#   make fuzz-corpus  regenerate the seed corpus fuzz/corpus/ (regression inputs are kept)
#   make clean
BUILD    ?= build
ASAN     ?= build-asan
PREFIX   ?= /usr/local
JOBS     ?= $(shell nproc 2>/dev/null || echo 2)
CMAKE_FLAGS ?=
FUZZ_BUILD ?= build-fuzz
FUZZ_SECONDS ?= 60

.PHONY: all deps configure build test demo sanitize install clean fuzz fuzz-corpus

all: build

deps:
	@sh scripts/ensure-deps.sh

configure: deps
	@cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DAMX_WERROR=ON \
	    -DCMAKE_INSTALL_PREFIX=$(PREFIX) $(CMAKE_FLAGS) >/dev/null

build: configure
	@cmake --build $(BUILD) -j $(JOBS)

test: build
	@cd $(BUILD) && ctest --output-on-failure -j $(JOBS) --output-log ctest.log
	@if [ -n "$(REQUIRE_ALL)" ] && grep -q '\*\*\*Skipped' $(BUILD)/ctest.log; then \
	    echo "animix: tests were skipped, which REQUIRE_ALL forbids:"; grep '\*\*\*Skipped' $(BUILD)/ctest.log; exit 1; fi

demo: configure
	@cmake --build $(BUILD) -j $(JOBS) --target animix_cli
	@$(BUILD)/tools/animix demo

sanitize: deps
	@cmake -S . -B $(ASAN) -DCMAKE_BUILD_TYPE=Debug -DAMX_WERROR=ON -DAMX_SANITIZE=ON $(CMAKE_FLAGS) >/dev/null
	@cmake --build $(ASAN) -j $(JOBS)
	@cd $(ASAN) && ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1 \
	    ctest --output-on-failure -j $(JOBS)

fuzz: deps
	@FUZZ_BUILD=$(FUZZ_BUILD) sh scripts/ci-fuzz-smoke.sh $(FUZZ_SECONDS)

# Seeds are regenerated; files named regress-* (inputs that found bugs) stay.
fuzz-corpus: build
	@rm -rf $(BUILD)/fuzz/corpus-fresh
	@$(BUILD)/fuzz/fuzz_gen_corpus $(BUILD)/fuzz/corpus-fresh
	@for d in $(BUILD)/fuzz/corpus-fresh/*; do \
	    t=$$(basename $$d); mkdir -p fuzz/corpus/$$t; \
	    find fuzz/corpus/$$t -type f ! -name 'regress-*' -delete; cp $$d/* fuzz/corpus/$$t/; done

install: build
	@cmake --install $(BUILD)

clean:
	@rm -rf $(BUILD) $(ASAN) $(FUZZ_BUILD)

# make bench: the benchmarks in a Release build (-O3, as CMake's Release type gives;
# BENCH_FLAGS passes extra bench_anim options, e.g. BENCH_FLAGS="--only mix3_model").
# Results and method: docs/performance.md.
BENCH_BUILD ?= build-bench
BENCH_FLAGS ?=
.PHONY: bench
bench: deps
	@cmake -S . -B $(BENCH_BUILD) -DCMAKE_BUILD_TYPE=Release $(CMAKE_FLAGS) >/dev/null
	@cmake --build $(BENCH_BUILD) -j $(JOBS) --target bench_anim bench_load bench_ik bench_compress
	@uptime
	@$(BENCH_BUILD)/bench/bench_anim $(BENCH_FLAGS)
	@$(BENCH_BUILD)/bench/bench_load --runs 11
	@$(BENCH_BUILD)/bench/bench_ik
	@$(BENCH_BUILD)/bench/bench_compress
