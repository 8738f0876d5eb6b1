# slidechain: the two commands a new user types are `make run` and `make test`.
SHELL := /bin/bash
include tools.env
export $(shell sed -n 's/^\([A-Z_][A-Z0-9_]*\)=.*/\1/p' tools.env)
FF_INCLUDEPATH := $(CURDIR)/freefem/include
FF_LOADPATH := $(CURDIR)/build/freefem;/usr/lib/freefem++
VENV := .venv/bin
CONFIG ?= config/config.yaml
JOBS ?= 2

.PHONY: setup run test dry clean
setup:
	@bash scripts/setup.sh

run: setup
	$(VENV)/snakemake -j$(JOBS) --configfile $(CONFIG)

test: setup
	$(VENV)/python -m pytest -q tests

dry: setup
	$(VENV)/snakemake -n --configfile $(CONFIG)

clean:
	rm -rf results logs benchmarks/*/*.tsv .snakemake
