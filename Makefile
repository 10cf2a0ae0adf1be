# Every target creates .venv on first use from the pinned requirements.lock.
PY ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed

.PHONY: demo test test-slow bench latency schemas figures sweep clean-venv

$(STAMP): requirements.lock pyproject.toml
	test -x $(BIN)/python || $(PY) -m venv $(VENV)
	$(BIN)/python -m pip install -q --upgrade pip >/dev/null 2>&1 || true
	$(BIN)/python -m pip install -q -r requirements.lock
	$(BIN)/python -m pip install -q --no-deps -e .
	@echo "compiling the search kernel once (numba, cached on disk)..."
	$(BIN)/python -m topocli.search.fast
	@echo "compiling topocli's bytecode once (start-up: an environment may forbid writing it at run time)..."
	$(BIN)/python -m compileall -q topocli
	touch $(STAMP)

demo: $(STAMP)
	$(BIN)/python -m topocli.demo

test: $(STAMP)
	$(BIN)/python -m pytest -q -p no:cacheprovider

test-slow: $(STAMP)
	$(BIN)/python -m pytest -q -p no:cacheprovider -m slow

# Whole-command wall times first (issue 10's targets), then every other benchmark's table.
bench: latency
	for b in benchmarks/*.py; do [ "$$b" = benchmarks/latency.py ] && continue; echo "== $$b"; $(BIN)/python $$b || exit 1; done

latency: $(STAMP)
	@echo "== benchmarks/latency.py"
	$(BIN)/python benchmarks/latency.py --runs 5

# One target per batch folder, --out fixed: running it again resumes (complete jobs are skipped,
# failed ones rerun). See the README section `batch`.
sweep: $(STAMP)
	$(BIN)/topocli batch maps/sweeps/movingai.yml --out runs/batch/movingai

schemas: $(STAMP)
	$(BIN)/topocli schema --out schemas

clean-venv:
	rm -rf $(VENV)
