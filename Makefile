# Two commands for a newcomer: `make run` and `make test`.
# Both create the virtual environment in .venv on first use, from the lock (requirements/dev.txt):
# exactly the versions CI tested, checked against their hashes. `make lock` moves the lock forward.
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed
LOCK := requirements/dev.txt
# Parallel test workers (pytest-xdist): two a core (at most 8), since the suite waits on
# servers, browsers and the robot's pace more than it computes (three a core was slower on 2
# cores: 597 s against 481 s). `PYTEST_WORKERS=0`: one process.
PYTEST_WORKERS ?= $(shell $(PYTHON) -c "import os; print(min(8, 2 * (os.cpu_count() or 1)))")
PYTEST := $(BIN)/pytest -n $(PYTEST_WORKERS) --dist worksteal
# uv only compiles the lock (one lock valid on every supported Python); installing needs only pip.
LOCK_TOOL := .venv-lock
UV := $(LOCK_TOOL)/bin/uv
COMPILE = $(UV) pip compile --quiet --universal --python-version 3.11 --generate-hashes

.PHONY: run test test-quick lint typecheck unit lock upgrade clean

$(STAMP): $(LOCK) pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/pip install --quiet --require-hashes --no-deps -r $(LOCK)
	$(BIN)/pip install --quiet --no-deps --no-build-isolation -e .
	$(BIN)/pip check
	touch $(STAMP)

run: $(STAMP)
	$(BIN)/comptine serve

lint: $(STAMP)
	$(BIN)/ruff check .
	$(BIN)/ruff format --check .
	$(BIN)/lint-imports --no-cache

typecheck: $(STAMP)
	$(BIN)/mypy

unit: $(STAMP)
	$(PYTEST)

# The type check runs beside the tests (the suite waits more than it computes).
test: lint
	$(MAKE) --no-print-directory -j2 typecheck unit

# Leaves out the slow browser and qi-process tests (CI runs them all).
test-quick: $(STAMP)
	$(PYTEST) -m "not browser and not qi_process"

$(UV): requirements/tools.txt
	$(PYTHON) -m venv $(LOCK_TOOL)
	$(LOCK_TOOL)/bin/pip install --quiet --require-hashes --no-deps -r requirements/tools.txt
	touch $(UV)

# `make upgrade`: re-resolve the locks from pyproject.toml's ranges, moving every pin to the newest
# release that fits. `make lock`: the same, keeping each pin that still fits (after a range was
# edited or a dependency added). Both rebuild .venv from the new locks and run the whole suite:
# commit the locks only if it passes.
upgrade: UPGRADE := --upgrade
lock upgrade: $(UV)
	$(COMPILE) $(UPGRADE) --all-extras -o $(LOCK) pyproject.toml requirements/build.in
	$(COMPILE) $(UPGRADE) --extra naoqi --extra postgres -c $(LOCK) -o requirements/runtime.txt \
		pyproject.toml requirements/build.in
	$(COMPILE) $(UPGRADE) -o requirements/tools.txt requirements/tools.in
	rm -rf $(VENV)
	$(MAKE) test

clean:
	rm -rf $(VENV) $(LOCK_TOOL) .mypy_cache .ruff_cache .pytest_cache
