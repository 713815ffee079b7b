# keyray: the two commands of the README's Quick start, and a few helpers.
#   make demo            installs what is missing, builds, renders the default scene into output/
#   make test            installs what is missing, builds, runs the whole test suite
#   make test-sanitize   the whole test suite again, built with AddressSanitizer and UBSan in build-sanitize/
#   make lint            clang-tidy (the checks in .clang-tidy) over src/, with build/'s compile commands
#   make test-slurm      the farm path on a real one-node Slurm started here (root; installs slurm-wlm and munge)
#   make test-fuzz       the libFuzzer targets built with Clang in build-fuzz/, each run FUZZ_SECONDS (45), JOBS at a time

BUILD ?= build
JOBS ?= $(shell nproc)
CMAKE_FLAGS ?= -DCMAKE_BUILD_TYPE=Release
SANITIZE_BUILD ?= build-sanitize
# -O1 keeps the golden renders quick under the sanitizers; no -DNDEBUG, so assert() runs (and KEYRAY_DCHECK, on in every sanitizer build)
SANITIZE_FLAGS ?= -DKEYRAY_SANITIZE=address,undefined -DCMAKE_BUILD_TYPE=RelWithDebInfo \
	-DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g" -DKEYRAY_BUILD_BENCHMARKS=OFF

FUZZ_BUILD ?= build-fuzz
# fuzz_assimp too: Assimp 5.2's own crashes (tests/bad/assimp/crash-*) happen in the child process that
# parses a model first, and are answers, not findings (docs/SECURITY.md)
FUZZ_CI_TARGETS ?= fuzz_scene fuzz_obj fuzz_bpt fuzz_gltf fuzz_assimp fuzz_frames fuzz_compare
FUZZ_SECONDS ?= 45
# -O1 -g as the sanitizer build; only the libraries the targets need, no tests or man page
FUZZ_FLAGS ?= -DKEYRAY_FUZZ=ON -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo \
	-DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g" -DKEYRAY_BUILD_TESTS=OFF -DKEYRAY_BUILD_BENCHMARKS=OFF -DKEYRAY_BUILD_MAN_PAGE=OFF

.PHONY: all deps build binary demo test test-sanitize test-slurm test-fuzz lint bench clean

all: build

deps:
	@scripts/install-deps.sh

$(BUILD)/CMakeCache.txt:
	cmake -S . -B $(BUILD) $(CMAKE_FLAGS)

build: deps $(BUILD)/CMakeCache.txt
	cmake --build $(BUILD) -j $(JOBS)

# Only the keyray binary: what the demo needs
binary: deps $(BUILD)/CMakeCache.txt
	cmake --build $(BUILD) -j $(JOBS) --target keyray

demo: binary
	$(BUILD)/keyray video scenes/turntable.yaml -o output/turntable.mp4

test: build
	ctest --test-dir $(BUILD) --output-on-failure -j $(JOBS)

$(SANITIZE_BUILD)/CMakeCache.txt:
	cmake -S . -B $(SANITIZE_BUILD) $(SANITIZE_FLAGS)

# The sanitizer runtimes' options come from the build folder (cmake/Sanitizers.cmake)
test-sanitize: deps $(SANITIZE_BUILD)/CMakeCache.txt
	cmake --build $(SANITIZE_BUILD) -j $(JOBS)
	ctest --test-dir $(SANITIZE_BUILD) --output-on-failure -j $(JOBS)

# A one-node Slurm (scripts/slurm-local.sh): job arrays of chunks, scancel and requeue, SIGUSR1, a bad
# scene; stops what it started; fails (not skips) where Slurm cannot start. At most 10 minutes.
test-slurm: binary
	timeout 600 scripts/test-slurm.sh $(BUILD)

$(FUZZ_BUILD)/CMakeCache.txt:
	cmake -S . -B $(FUZZ_BUILD) $(FUZZ_FLAGS)

# Each target FUZZ_SECONDS on one core, JOBS of them at a time; a finding fails (docs/testing.md, "Fuzzing")
test-fuzz: deps
	@scripts/install-deps.sh fuzz
	$(MAKE) $(FUZZ_BUILD)/CMakeCache.txt
	cmake --build $(FUZZ_BUILD) -j $(JOBS) --target fuzz_targets
	FUZZ_PARALLEL=$(JOBS) scripts/fuzz.sh $(FUZZ_BUILD) $(FUZZ_SECONDS) $(FUZZ_CI_TARGETS)

# compile_commands.json is written when build/ is configured: nothing needs compiling first
lint: $(BUILD)/CMakeCache.txt
	@scripts/install-deps.sh lint
	JOBS=$(JOBS) scripts/lint.sh $(BUILD)

bench: build
	$(BUILD)/bench_spline --benchmark_filter='/10000$$'
	scripts/bench-renderer.sh

clean:
	rm -rf $(BUILD) $(SANITIZE_BUILD) $(FUZZ_BUILD)
