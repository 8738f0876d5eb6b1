# slidechain: the two commands a new user types are `make run` and `make test`.
# `make run CONFIG=FILE` / `make dry CONFIG=FILE` run another scene. CONFIG and JOBS reach the
# recipes only through the environment (SLIDECHAIN_SCENE_FILE, SLIDECHAIN_JOBS), taken verbatim
# ($(value ...): no make expansion) and always quoted, so no file name is ever parsed by a shell;
# the Snakefile reads the scene with slidechain/core/scene.py (plain YAML), never with Snakemake's loader.
# `make run` after any interruption continues: a lock that no running Snakemake holds is removed
# (slidechain/core/resume.py) and --rerun-incomplete redoes the jobs the interruption left unfinished.
SHELL := /bin/bash
include tools.env
export $(shell sed -n 's/^\([A-Z_][A-Z0-9_]*\)=.*/\1/p' tools.env)
FF_INCLUDEPATH := $(CURDIR)/freefem/include
FF_LOADPATH := $(CURDIR)/build/freefem;/usr/lib/freefem++
VENV := .venv/bin
CONFIG ?= config/config.yaml
JOBS ?= 2
export SLIDECHAIN_SCENE_FILE := $(value CONFIG)
export SLIDECHAIN_JOBS := $(value JOBS)
# make would export the command-line CONFIG and JOBS themselves, expanding them (a file name
# holding $(shell ...) would run it): only the verbatim copies above go to the recipes.
unexport CONFIG JOBS

.PHONY: setup run test dry clean
setup:
	@bash tools/setup.sh

run: setup
	@[[ "$$SLIDECHAIN_JOBS" =~ ^[1-9][0-9]*$$ ]] || { echo "make: JOBS = '$$SLIDECHAIN_JOBS': must be a positive integer" >&2; exit 2; }
	@"$(VENV)/python" -m slidechain resume
	"$(VENV)/snakemake" --cores "$$SLIDECHAIN_JOBS" --rerun-incomplete
	@"$(VENV)/python" -m slidechain headline

test: setup
	"$(VENV)/python" -m pytest -q tests

dry: setup
	"$(VENV)/snakemake" -n --rerun-incomplete

clean:
	rm -rf results logs benchmarks/*/*.tsv .snakemake
