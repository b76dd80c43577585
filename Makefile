# hertzshock: set-up and the README's commands.
# `make demo` and `make test` each do the whole set-up on a fresh machine, then run.
# Set-up is skipped when already done (the stamp file records it).

SHELL := /bin/bash
.SHELLFLAGS := -eo pipefail -c

PYTHON  ?= python3
VENV    := .venv
BIN     := $(VENV)/bin
STAMP   := $(VENV)/.installed
OUT     ?= out

.PHONY: setup demo test test-all bench lint clean browser docs

setup: $(STAMP)

# The CF checker (tests of fields.nc) goes into a folder of its own, $(VENV)/cfchecker:
# its netCDF4 must not become xarray's default NetCDF engine for the package.

$(STAMP): pyproject.toml
	@command -v gfortran >/dev/null 2>&1 || { \
	  echo "installing gfortran (clawpack builds from source)"; \
	  apt-get update -qq && apt-get install -y -qq gfortran; }
	@ldconfig -p | grep -q libudunits2 || { \
	  echo "installing udunits2 (the CF checker's units library)"; \
	  apt-get update -qq && apt-get install -y -qq libudunits2-0; }
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install -q --upgrade pip setuptools wheel
	$(BIN)/python -m pip install -q -e '.[dev,docs]'
	$(BIN)/python -m pip install -q --upgrade --target $(VENV)/cfchecker cfchecker
	touch $(STAMP)

# Chromium opens report.html in the tests; checked on every run, not behind the stamp,
# so a machine set up before the browser test existed gets it too.
browser:
	@command -v chromium >/dev/null 2>&1 || { \
	  echo "installing chromium (tests open report.html headless)"; \
	  apt-get update -qq && apt-get install -y -qq chromium; }

# --force: a rerun replaces the demo's own files and keeps anything else in $(OUT)
# (a `hertzshock run ... --out $(OUT)/mine` folder, notes): nothing of yours is deleted.
demo: $(STAMP)
	$(BIN)/hertzshock reproduce --quick --out $(OUT) --force

test: $(STAMP) browser
	$(BIN)/python -m pytest -n 2 -q

test-all: $(STAMP) browser
	$(BIN)/python -m pytest -n 2 -q -m ''

# Every target's ratio side by side, against benchmarks/baseline.json (~4 min here);
# `make bench BENCH_ARGS=--quick` for the smoke run (~2 min). Raw records: $(OUT)/bench-*.jsonl.
# The benchmarks package is the checkout's (not installed): the repository on the path.
bench: $(STAMP)
	PYTHONPATH=$(CURDIR) $(BIN)/hertzshock bench all --out $(OUT)/bench.json $(BENCH_ARGS)

# The documentation: docs/*.md and the API reference from the docstrings, into
# $(OUT)/docs/index.html; any warning is an error.
docs: $(STAMP)
	$(BIN)/python -m sphinx -b html -W --keep-going -q docs $(OUT)/docs

lint: $(STAMP)
	$(BIN)/ruff check lattice continuum compare benchmarks tests

clean:
	rm -rf $(VENV) $(OUT) *.egg-info .pytest_cache
