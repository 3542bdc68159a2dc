# Hindsight: `make compile SPEC=specs/x.spec` and `make test` on a fresh machine with Python >= 3.11.
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
READY  := $(VENV)/.ready
SPEC   ?= specs/firefighting.spec
NAME    = $(basename $(notdir $(SPEC)))
SCENARIO ?= specs/search_and_rescue.scenario.yaml

.PHONY: compile run test golden fuzz bench lint format clean

# The virtualenv is created and filled only when it is missing.
$(READY):
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install -q --upgrade pip
	$(BIN)/python -m pip install -q -e '.[test]'
	touch $(READY)

compile: $(READY)
	$(BIN)/hindsight compile $(SPEC) -o build/$(NAME) --synth

run: $(READY)
	$(BIN)/hindsight run $(SCENARIO)

test: $(READY)
	$(BIN)/ruff check .
	$(BIN)/ruff format --check .
	$(BIN)/mypy
	$(BIN)/python -m pytest

golden: $(READY)
	$(BIN)/python -m tests.golden_update

fuzz: $(READY)
	HINDSIGHT_FUZZ=1 $(BIN)/python -m pytest -m fuzz -p no:cacheprovider

bench: $(READY)
	$(BIN)/python bench/compile.py
	$(BIN)/python bench/solver.py

lint: $(READY)
	$(BIN)/ruff check .
	$(BIN)/mypy

format: $(READY)
	$(BIN)/ruff format .

clean:
	rm -rf build
