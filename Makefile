# Two commands for a fresh Debian 12 machine:
#   make demo   installs what is missing, builds the tool (Release) and runs the demo
#   make test   installs what is missing, builds and runs the whole test suite
BUILD ?= build
ASAN_BUILD ?= build-asan
JOBS ?= $(shell nproc)
CMAKE_FLAGS ?=

.PHONY: all deps build test demo sanitize fuzz format format-check bench clean

all: build

deps:
	@bash scripts/install-deps.sh

$(BUILD)/build.ninja: CMakeLists.txt | deps
	cmake -S . -B $(BUILD) -G Ninja -DCMAKE_BUILD_TYPE=Release $(CMAKE_FLAGS)

build: deps $(BUILD)/build.ninja
	cmake --build $(BUILD) -j $(JOBS)

test: build
	ctest --test-dir $(BUILD) --output-on-failure -j $(JOBS)

# The demo needs the tool alone: not the tests and benchmarks.
demo: deps $(BUILD)/build.ninja
	cmake --build $(BUILD) -j $(JOBS) --target spheremorph_cli
	bash scripts/demo.sh $(BUILD)

# BENCH_ARGS=--quick limits the sphere-map table to meshes of at most 15k vertices (a minute or
# two instead of about 20 on 2 cores) and leaves out the 1M + 1M overlay pair and morph.
BENCH_ARGS ?=
# The benchmarks call the library in their own process: they run with sleeping idle threads, as
# the command does (app/wait_policy.cpp), unless OMP_WAIT_POLICY says otherwise.
bench: export OMP_WAIT_POLICY ?= passive
bench: build
	$(BUILD)/bench/bench_io
	$(BUILD)/bench/bench_prepare
	$(BUILD)/bench/bench_sphere_map $(BENCH_ARGS)
	$(BUILD)/bench/bench_overlay $(BENCH_ARGS)
	$(BUILD)/bench/bench_correspondence $(BENCH_ARGS)
	$(BUILD)/bench/bench_interpolation $(BENCH_ARGS)
	$(BUILD)/bench/bench_render
	$(BUILD)/bench/bench_morph $(BENCH_ARGS)

# The whole test suite under AddressSanitizer and UndefinedBehaviorSanitizer.
# The whole-corpus sphere-map matrices (the laplace initial map's included), the ground-truth
# feature morphs, the moved-copy morph and the progress-printing morphs run in `make test` only,
# and so do the tests of the same bits for any thread count, the coarse-to-fine equiareal run,
# the remap and landmark sweeps, every ordered pair of morphs, the in-between self-intersections,
# the overlay drawing, the byte-identical reruns and the once-subdivided armadillo's default map
# (a minute or more each under the sanitizers; the same code runs under them on smaller cases).
# Every other test runs, each stage on its smaller cases.
SANITIZE_SKIP = ^(SphereMapLaplace|SphereMapTutte|SphereMapThermal)\.|^LaplaceInit\.SharedMeshes$$|EveryUsableSharedMesh|MillionVertex|SubdividedTwice|FeatureMorphGroundTruth|^FeatureMorph\.AMovedAndRescaledCopy|^CliLimits\.ProgressIs|SameB(its|ytes)(For|With)|CoarseToFine|^FeatureMap\.LandmarksAloneRemapB|^Remap\.TurnsAndBends|^MorphPairs\.EveryOrderedPair|^SelfIntersections\.InBetweenShapesOfAMorph|^CliRender\.DrawsTheOverlay|ThreadsDoNotChange|SameInputs?Gives?ByteIdentical|SubdividedOnce
sanitize: deps
	cmake -S . -B $(ASAN_BUILD) -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSPHEREMORPH_SANITIZE=ON -DSPHEREMORPH_BUILD_BENCH=OFF
	cmake --build $(ASAN_BUILD) -j $(JOBS)
	ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
	  ctest --test-dir $(ASAN_BUILD) --output-on-failure -j $(JOBS) -E '$(SANITIZE_SKIP)'

FORMAT_FILES = $(shell git ls-files '*.cpp' '*.h')
format:
	clang-format -i $(FORMAT_FILES)

format-check:
	clang-format --dry-run --Werror $(FORMAT_FILES)

clean:
	rm -rf $(BUILD) $(ASAN_BUILD) $(FUZZ_BUILD) out

# libFuzzer run of every fuzz target (clang), FUZZ_SECONDS each, seeded with its corpus.
# FUZZ_RUNS=N instead makes a reproducible run from a fixed seed (what CI does): N inputs for
# the readers and the predicates, N / 10 for the repairs, FUZZ_PIPELINE_RUNS whole morphs.
FUZZ_BUILD ?= build-fuzz
FUZZ_SECONDS ?= 60
FUZZ_RUNS ?=
FUZZ_PIPELINE_RUNS ?= 300
FUZZ_TARGETS = read repair predicates pipeline
fuzz_limit = $(if $(FUZZ_RUNS),-runs=$(if $(filter pipeline,$(1)),$(FUZZ_PIPELINE_RUNS),$(if $(filter repair,$(1)),$(shell expr $(FUZZ_RUNS) / 10),$(FUZZ_RUNS))) -seed=1,-max_total_time=$(FUZZ_SECONDS))
fuzz_seeds = $(if $(filter read repair,$(1)),tests/corpus,fuzz/corpus/$(1)) $(wildcard fuzz/regressions/$(1))
# Only the fuzz targets are built there (and the library they link), not the command.
fuzz: deps
	CXX=clang++ cmake -S . -B $(FUZZ_BUILD) -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSPHEREMORPH_FUZZ=ON -DSPHEREMORPH_BUILD_BENCH=OFF
	cmake --build $(FUZZ_BUILD) -j $(JOBS) --target $(addprefix fuzz_,$(FUZZ_TARGETS))
	$(foreach t,$(FUZZ_TARGETS),rm -rf $(FUZZ_BUILD)/corpus-$(t) && mkdir -p $(FUZZ_BUILD)/corpus-$(t) && \
	  $(FUZZ_BUILD)/fuzz/fuzz_$(t) $(call fuzz_limit,$(t)) -max_len=65536 -rss_limit_mb=2048 -timeout=20 \
	  -artifact_prefix=$(FUZZ_BUILD)/$(t)- $(FUZZ_BUILD)/corpus-$(t) $(call fuzz_seeds,$(t)) &&) true
