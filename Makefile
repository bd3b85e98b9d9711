# papa-analysis — every target creates the virtual environment first when it is missing or
# older than the lock file, so `make report` and `make test` work on a fresh clone.
SHELL := /bin/bash
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed
JOBS ?= 2
REPORT_DATA ?= reports/default-study/data
REPORT_SEED ?= 2019

.DEFAULT_GOAL := help
.PHONY: help install browser test lint format report report-pdf simulate bench notebooks lock clean

help: ## list every target with one line each
	@grep -E '^[a-z-]+:.*## ' $(MAKEFILE_LIST) | awk -F':.*## ' '{printf "  make %-10s %s\n", $$1, $$2}'

$(STAMP): requirements.lock pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --no-deps --require-hashes -r requirements.lock
	$(BIN)/python -m pip install --quiet --no-deps -e .
	$(BIN)/papa compile --jobs $(JOBS) --no-progress
	touch $(STAMP)

install: $(STAMP) ## create or refresh .venv from requirements.lock and compile the kernels (papa compile)

# The browser tests drive Debian's chromium with its chromium-driver. Installed when missing
# and apt-get can (root, or passwordless sudo); otherwise those tests skip and say why (-rs).
browser: ## install chromium and chromium-driver with apt-get when missing (the browser tests)
	@if command -v chromium >/dev/null && command -v chromedriver >/dev/null; then \
		exit 0; \
	elif ! command -v apt-get >/dev/null; then \
		echo "make browser: no apt-get here; install Chromium and chromedriver yourself," \
			"or the browser tests are skipped"; \
	elif [ "$$(id -u)" = 0 ] || sudo -n true 2>/dev/null; then \
		SUDO=$$([ "$$(id -u)" = 0 ] || echo sudo -n); \
		$$SUDO apt-get update -qq && DEBIAN_FRONTEND=noninteractive $$SUDO apt-get install \
			-y -qq chromium chromium-driver >/dev/null \
		|| echo "make browser: apt-get could not install chromium chromium-driver;" \
			"the browser tests are skipped"; \
	else \
		echo "make browser: not root and no passwordless sudo; run" \
			"'sudo apt-get install chromium chromium-driver', or the browser tests are skipped"; \
	fi

# Bytecode is written even where the environment sets PYTHONDONTWRITEBYTECODE: every test
# worker, notebook kernel, Dask worker and CLI subprocess would otherwise compile the package
# (and pytest rewrite every test module) from source again.
test: $(STAMP) browser ## run every test (unit, reference values, notebooks, browser) on 2 cores
	PYTHONDONTWRITEBYTECODE= $(BIN)/python -m pytest -n $(JOBS) --dist worksteal -q -rs

lint: $(STAMP) ## ruff format check and lint
	$(BIN)/ruff format --check .
	$(BIN)/ruff check .

format: $(STAMP) ## apply ruff formatting and safe fixes
	$(BIN)/ruff format .
	$(BIN)/ruff check --fix .

report: $(STAMP) ## simulate the default study (cached) and write the report under reports/
	$(BIN)/papa report $(REPORT_DATA) --simulate-default --seed $(REPORT_SEED) --out reports/default-study

report-pdf: $(STAMP) browser ## the default study's report, also printed to reports/default-study/report.pdf
	$(BIN)/papa report $(REPORT_DATA) --simulate-default --seed $(REPORT_SEED) --out reports/default-study --pdf

simulate: $(STAMP) ## simulate the default study afresh into reports/default-study/data
	$(BIN)/papa simulate --out $(REPORT_DATA) --seed $(REPORT_SEED) --jobs $(JOBS) --overwrite

bench: $(STAMP) ## run every benchmark script and print figures beside their baselines
	@for b in benchmarks/bench_*.py; do echo "== $$b"; $(BIN)/python $$b || exit 1; done

notebooks: $(STAMP) ## open Jupyter Lab on the notebooks
	$(BIN)/python -m jupyter lab notebooks/

lock: ## re-resolve requirements.lock from pyproject.toml (needs network to the package index)
	rm -rf .lock-venv && $(PYTHON) -m venv .lock-venv
	.lock-venv/bin/python -m pip install --quiet --upgrade pip pip-tools
	.lock-venv/bin/pip-compile --quiet --generate-hashes --allow-unsafe --extra dev --extra dask \
		--strip-extras --output-file requirements.lock pyproject.toml
	rm -rf .lock-venv

clean: ## remove the environment, caches and generated reports
	rm -rf $(VENV) .pytest_cache .ruff_cache reports/*/ build *.egg-info
