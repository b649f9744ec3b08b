# Talus: thin wrapper around CMake. `make demo` and `make test` do all the set-up.
BUILD   ?= build
JOBS    ?= $(shell nproc)
TALUS   := $(BUILD)/study/talus
PYTHON  := /usr/bin/python3

.PHONY: all deps configure build test demo bench bench-threads bench-scaling bench-campaign figures paper paper-numbers movie clean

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

# make bench [WHOLE=0] [BASELINE=older/talus]: the kernel side by side with LAMMPS (a few minutes; with
# BASELINE, that binary too, in the same rounds), then one whole N = 10 000 run from release to rest in both
# codes, LAMMPS with pair granular (about 50 minutes more; WHOLE=0 leaves it out)
WHOLE ?= 1
BASELINE ?=
bench: build
	TALUS=$(TALUS) BASELINE=$(BASELINE) bench/lammps_side_by_side.sh
	$(if $(filter-out 0,$(WHOLE)),TALUS=$(TALUS) bench/whole_run_side_by_side.sh)

# two threads against two one-thread copies at once: the machine's own ceiling (docs/performance.md)
bench-threads: build
	TALUS=$(TALUS) bench/thread_scaling.sh

# the kernel at N = 10^3 .. 10^6 on one and two threads: rate, working set, cache level, peak memory
# (docs/performance.md, "How the cost grows"; each N's first call settles its column: 10^6 takes hours)
bench-scaling: build
	TALUS=$(TALUS) bench/scaling.sh
	$(PYTHON) analysis/plots/bench_scaling.py build/bench/scaling.tsv

# a fixed small campaign end to end: its wall, the core-time busy, the same runs one by one (docs/performance.md)
bench-campaign: build
	$(PYTHON) bench/campaign_bench.py --talus $(TALUS)

# make figures RUN=run.h5 | STORE=results/x.h5 | CONVERGENCE=results/convergence.h5 | STOP_RULE=results/stop-rule.h5
#              [OUT=DIR] [FORCE=1]
# CONVERGENCE draws the speed-accuracy chart and prints its table (what plain `make figures` does); STOP_RULE
# draws the tail of the held runs and prints the stop rule's table (docs/stop_rule.md).
# PNG and PDF into OUT (default docs/figures); a file git tracks is overwritten only with FORCE=1.
OUT_FIGURES := $(if $(OUT),$(OUT),docs/figures)
FORCE_FLAG  := $(if $(filter-out 0,$(FORCE)),--force)
CONVERGENCE ?= $(if $(RUN)$(STORE)$(STOP_RULE),,results/convergence.h5)
figures: deps
	$(if $(RUN)$(STORE),$(PYTHON) analysis/plots/figures.py $(if $(RUN),--run $(RUN)) $(if $(STORE),--store $(STORE)) --out $(OUT_FIGURES) $(FORCE_FLAG))
	$(if $(CONVERGENCE),$(PYTHON) analysis/plots/speed_accuracy.py $(CONVERGENCE) --out $(OUT_FIGURES) --table $(FORCE_FLAG))
	$(if $(STOP_RULE),$(PYTHON) analysis/plots/stop_rule_tail.py $(STOP_RULE) --out $(OUT_FIGURES) --table $(FORCE_FLAG))

# make paper STORE="results/paper.h5 docs/paper/late-summary.csv ..." [OUT=docs/paper] [FORCE=1]: Figs. 3-9, Phi(Bo),
# Bo_c(a), the energy shares, Tables 2 and 4 and the fits, from stores and/or their summary CSVs (every run of
# every source counts; the time-series and deposit figures need a store). analysis/plots/paper.py
# make paper-numbers [SOURCES="..."]: every number docs/paper.md quotes (analysis/plots/paper_numbers.py), by
# default from the summaries kept in git (the seeds' too, once docs/paper/seeds-summary.csv exists).
PAPER_SOURCES := docs/paper/summary.csv docs/paper/late-summary.csv $(wildcard docs/paper/seeds-summary.csv)
SOURCES ?= $(PAPER_SOURCES)
paper: deps
	$(if $(STORE),,$(error make paper needs STORE=results/paper.h5 (stores written by talus run, or their summary CSVs)))
	$(PYTHON) analysis/plots/paper.py $(STORE) --out $(if $(OUT),$(OUT),docs/paper) $(FORCE_FLAG)

paper-numbers: deps
	$(PYTHON) analysis/plots/paper_numbers.py $(SOURCES)

# make movie RUN=run.h5 [COLOR=fragment|height] [OUT=file.mp4|file.gif]: the run's snapshots as a movie
# (MP4 where ffmpeg is installed, GIF otherwise; analysis/plots/movie.py)
COLOR ?= fragment
movie: deps
	@test -n "$(RUN)" || { echo "make movie: name a run file with snapshots, e.g. make movie RUN=run.h5 (talus simulate --set snapshots=100 --out run.h5)"; exit 2; }
	$(PYTHON) analysis/plots/movie.py $(RUN) --color $(COLOR) $(if $(OUT),--out $(OUT))

clean:
	rm -rf $(BUILD)
