# keyray: the two commands of the README's Quick start, and a few helpers.
#   make demo   installs what is missing, builds, renders the default scene into output/
#   make test   installs what is missing, builds, runs the whole test suite

BUILD ?= build
JOBS ?= $(shell nproc)
CMAKE_FLAGS ?= -DCMAKE_BUILD_TYPE=Release

.PHONY: all deps build binary demo test bench clean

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

bench: build
	$(BUILD)/bench_spline --benchmark_filter='/10000$$'
	scripts/bench-renderer.sh

clean:
	rm -rf $(BUILD)
