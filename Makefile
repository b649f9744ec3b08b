# Talus: thin wrapper around CMake. `make demo` and `make test` do all the set-up.
BUILD   ?= build
JOBS    ?= $(shell nproc)
TALUS   := $(BUILD)/study/talus
PYTHON  := /usr/bin/python3

.PHONY: all deps configure build test demo bench bench-threads figures movie clean

all: build

deps:
	@tools/deps.sh

$(BUILD)/CMakeCache.txt: | deps
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release

configure: $(BUILD)/CMakeCache.txt

build: deps configure
	cmake --build $(BUILD) -j $(JOBS)

test: build
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS) --timeout 900

demo: build
	$(TALUS) run campaigns/demo.yaml
	$(TALUS) summary results/demo.h5

bench: build
	TALUS=$(TALUS) bench/lammps_side_by_side.sh

# two threads against two one-thread copies at once: the machine's own ceiling (docs/performance.md)
bench-threads: build
	TALUS=$(TALUS) bench/thread_scaling.sh

# make figures RUN=run.h5 | STORE=results/x.h5 | CONVERGENCE=results/convergence.h5
# (the last draws the speed-accuracy chart and prints its table; it is what plain `make figures` does)
CONVERGENCE ?= $(if $(RUN)$(STORE),,results/convergence.h5)
figures: deps
	$(if $(RUN)$(STORE),$(PYTHON) analysis/plots/figures.py $(if $(RUN),--run $(RUN)) $(if $(STORE),--store $(STORE)) --out docs/figures)
	$(if $(CONVERGENCE),$(PYTHON) analysis/plots/speed_accuracy.py $(CONVERGENCE) --out docs/figures --table)

# make movie RUN=run.h5 [COLOR=fragment|height] [OUT=file.mp4|file.gif]: the run's snapshots as a movie
# (MP4 where ffmpeg is installed, GIF otherwise; analysis/plots/movie.py)
COLOR ?= fragment
movie: deps
	@test -n "$(RUN)" || { echo "make movie: name a run file with snapshots, e.g. make movie RUN=run.h5 (talus simulate --set snapshots=100 --out run.h5)"; exit 2; }
	$(PYTHON) analysis/plots/movie.py $(RUN) --color $(COLOR) $(if $(OUT),--out $(OUT))

clean:
	rm -rf $(BUILD)
