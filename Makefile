# Hindsight: `make compile SPEC=specs/firefighting.spec` and `make test` on a fresh machine with Python >= 3.11.
# Every version comes from uv.lock (docs/decisions/0001-one-lock-with-uv.md): pip installs the locked
# uv, hash-checked, into .venv-uv; uv then makes .venv hold exactly what the lock says.
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
UVENV  := .venv-uv
UV     := $(UVENV)/bin/uv
READY  := $(VENV)/.ready
SPEC   ?= specs/firefighting.spec
NAME    = $(basename $(notdir $(SPEC)))
SCENARIO ?= specs/search_and_rescue.scenario.yaml
# make test runs one pytest worker more than the cores it may use: many tests wait on a process of
# their own (Chromium, Studio, LTLMoP's JVM, Dask, the CLI), and the extra worker uses that time
# (bench/results/test-time.md: 162 s with 2 workers, 142 s with 3 on 2 cores).
WORKERS ?= $(shell $(PYTHON) -c "import os; print((len(os.sched_getaffinity(0)) if hasattr(os, 'sched_getaffinity') else os.cpu_count() or 1) + 1)")
export UV_PROJECT_ENVIRONMENT := $(VENV)
export UV_PYTHON_DOWNLOADS := never
# The suite starts about a thousand Python processes (every CLI test is a real `hindsight` process):
# the locked packages are byte-compiled once at install (--compile-bytecode), and our own modules once
# on first import, instead of every process compiling them anew when the caller's shell sets this.
unexport PYTHONDONTWRITEBYTECODE

.PHONY: compile run test golden fuzz bench lint format lock upgrade wheel wheel-smoke nox jscheck clean

$(UV): uv.lock
	$(PYTHON) -m venv --clear $(UVENV)
	$(PYTHON) tools/uvlock.py uv-requirement > $(UVENV)/uv-requirement.txt
	$(UVENV)/bin/python -m pip install -q --disable-pip-version-check --require-hashes \
		-r $(UVENV)/uv-requirement.txt
	touch $(UV)

# --locked: refuse to install when pyproject.toml and uv.lock disagree (`make lock` settles it).
$(READY): $(UV) uv.lock pyproject.toml
	$(UV) sync --locked --compile-bytecode --python $(PYTHON) --quiet
	touch $(READY)

compile: $(READY)
	$(BIN)/hindsight compile $(SPEC) -o build/$(NAME) --synth

run: $(READY)
	$(BIN)/hindsight run $(SCENARIO)

# mypy and the suite are independent: they run side by side (-j2), each line printed as it comes.
test: $(READY)
	$(UV) lock --check --quiet
	$(BIN)/ruff check .
	$(BIN)/ruff format --check .
	$(MAKE) --no-print-directory -j2 --output-sync=line test-types test-suite

.PHONY: test-types test-suite
test-types: $(READY)
	$(BIN)/mypy

test-suite: $(READY)
	$(BIN)/python -m pytest -n $(WORKERS) --dist worksteal -m "not slow"

golden: $(READY)
	$(BIN)/python -m tests.golden_update

# `make fuzz SEED=N` draws hypothesis's inputs from seed N (a run is repeatable); HINDSIGHT_FUZZ_SCALE=0.1 runs a tenth.
fuzz: $(READY)
	HINDSIGHT_FUZZ=1 $(BIN)/python -m pytest -m "fuzz or slow" -p no:cacheprovider $(if $(SEED),--hypothesis-seed=$(SEED))

bench: $(READY)
	$(BIN)/python bench/compile.py
	$(BIN)/python bench/solver.py
	$(BIN)/python bench/campaign.py
	HINDSIGHT_SLOW=1 $(BIN)/python -m pytest -p no:xdist -q tests/test_campaign_cluster.py

# Each family of ../shared/bench/slugs/ at growing sizes until LIMIT seconds a file, plotted against slugs.
LIMIT ?= 300
.PHONY: bench-scaling
bench-scaling: $(READY)
	env -u PYTHONDONTWRITEBYTECODE $(BIN)/python bench/scaling.py --limit $(LIMIT) --png bench/results/scaling.png

# LTLMoP both ways against real LTLMoP (ltlmop-verdict); EXAMPLES=DIR adds LTLMoP's src/examples.
.PHONY: ltlmop-sweep
ltlmop-sweep: $(READY)
	$(BIN)/python bench/ltlmop_round_trip.py $(if $(EXAMPLES),--examples $(EXAMPLES))

lint: $(READY)
	$(BIN)/ruff check .
	$(BIN)/mypy

format: $(READY)
	$(BIN)/ruff format .

# uv.lock follows pyproject.toml, keeping every pin it can; `make upgrade` takes the newest allowed.
lock: $(UV)
	$(UV) lock

upgrade: $(UV)
	$(UV) lock --upgrade

wheel: $(READY)
	rm -rf dist
	$(BIN)/python -m build --wheel --outdir dist --installer uv .

# The wheel installed in a fresh virtualenv in a temporary folder: --version, compile and studio there.
wheel-smoke: $(READY)
	$(BIN)/python tools/wheel_smoke.py --uv $(UV)

# The suite on each supported Python (3.11, 3.12, 3.13), each in its own locked virtualenv.
nox: $(READY)
	$(BIN)/nox

# Studio's and the VS Code extension's JavaScript (`// @ts-check`, JSDoc types) type-checked strictly by
# TypeScript's checker, which npm installs from tools/jscheck's lock. Needs Node and npm; using Hindsight
# does not (docs/decisions/0103-javascript-type-check.md). .ci/run runs it; make test does not.
JSCHECK := tools/jscheck
TSC     := $(JSCHECK)/node_modules/.bin/tsc

$(JSCHECK)/node_modules/.installed: $(JSCHECK)/package.json $(JSCHECK)/package-lock.json
	cd $(JSCHECK) && npm ci --no-audit --no-fund --silent
	touch $@

jscheck: $(JSCHECK)/node_modules/.installed
	$(TSC) -p $(JSCHECK)/tsconfig.studio.json
	$(TSC) -p $(JSCHECK)/tsconfig.vscode.json

clean:
	rm -rf build dist
