# Quick start: `make run` and `make test` on a fresh machine with Python 3.11+ and make.
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed

.PHONY: run test lint figures bench paper-report clean

$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e ".[test,mujoco]"
	touch $(STAMP)

run: $(STAMP)
	$(BIN)/prr-run

test: $(STAMP)
	$(BIN)/lint-imports
	$(BIN)/python -m pytest -q -n auto --dist loadgroup

lint: $(STAMP)
	$(BIN)/lint-imports
	$(BIN)/ruff check prr_experiments hydra_plugins tests scripts notebooks
	$(BIN)/ruff format --check prr_experiments hydra_plugins tests scripts notebooks

bench: $(STAMP)
	$(BIN)/prr-bench

paper-report: $(STAMP)
	$(BIN)/prr-paper-report --out reports/paper

figures: $(STAMP)
	$(BIN)/python scripts/plot_geometry.py docs/figures/geometry.png

clean:
	rm -rf $(VENV) .pytest_cache
