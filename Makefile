# acfbt: `make demo` serves the drink with the scanned YCB objects and the shipped acfnet-general perception and writes a video; `make test` runs the tests.
# Every target installs what it needs first (`make setup`, idempotent).
SHELL := /bin/bash
PYTHON ?= $(shell command -v python3.11 || command -v python3)
VENV := .venv
PY := $(VENV)/bin/python
STAMP := $(VENV)/.installed
OUT := out

.PHONY: setup system venv test test-all demo bench lint format clean

setup: system $(STAMP)
	@$(PY) scripts/check-render.py
	@$(PY) -m compileall -q acfbt  # bytecode, as pip writes for installed packages: commands start faster

system:
	@bash scripts/install-system.sh

$(STAMP): pyproject.toml
	@$(PYTHON) -c 'import sys; v=sys.version_info; sys.exit(0 if (3,10)<=v[:2]<=(3,12) else "acfbt needs Python 3.10-3.12 (mplib 0.1.1 and the torch 2.13 CPU wheel); found %d.%d" % v[:2])'
	@test -x $(PY) || $(PYTHON) -m venv $(VENV)
	$(PY) -m pip install -q --upgrade pip
	$(PY) -m pip install -q -e '.[dev,ray]'
	$(PY) -m pip check
	@touch $(STAMP)

test: setup
	$(PY) -m pytest -q

test-all: setup
	$(PY) -m pytest -q -m "slow or not slow"

# exit 0 whether or not the task succeeded (the outcome is printed); invalid input fails
demo: setup
	@mkdir -p $(OUT)
	@$(VENV)/bin/acfbt run acfbt/trees/library/ycb_drink_serve.yaml --perception acfnet-general --seed 0 \
		--video $(OUT)/ycb_drink_serve.mp4 \
		--trace $(OUT)/ycb_drink_serve.trace.jsonl --report $(OUT)/ycb_drink_serve.html --json > $(OUT)/ycb_drink_serve.json; rc=$$?; \
	cat $(OUT)/ycb_drink_serve.json; echo "video: $(OUT)/ycb_drink_serve.mp4  trace: $(OUT)/ycb_drink_serve.trace.jsonl  report: $(OUT)/ycb_drink_serve.html"; \
	test $$rc -le 1

bench: setup
	$(VENV)/bin/acfbt bench

lint: setup
	$(VENV)/bin/ruff check acfbt tests
	$(VENV)/bin/ruff format --check acfbt tests

format: setup
	$(VENV)/bin/ruff format acfbt tests
	$(VENV)/bin/ruff check --fix acfbt tests

clean:
	rm -rf $(VENV) $(OUT) .pytest_cache .ruff_cache
