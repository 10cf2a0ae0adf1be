# Every target creates .venv on first use from the pinned requirements.lock.
PY ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed
WARM := $(VENV)/.warm

.PHONY: demo test test-slow bench latency schemas figures sweep clean-venv

$(STAMP): requirements.lock pyproject.toml
	test -x $(BIN)/python || $(PY) -m venv $(VENV)
	$(BIN)/python -m pip install -q --upgrade pip >/dev/null 2>&1 || true
	$(BIN)/python -m pip install -q -r requirements.lock
	$(BIN)/python -m pip install -q --no-deps -e .
	touch $(STAMP)

# Warm caches, redone when the sources change (numba keys its cache on the kernel's source file):
# the search kernel compiled into numba's on-disk cache (the fallback) and ahead of time into
# topocli/search/_fast_aot*.so (what a search loads: no numba import; keyed on the kernel's
# sources, see topocli/search/kernel.py; a failed build leaves the JIT, and `make test` fails on
# it), the cable-dynamics kernels into numba's cache (a process that compiles them itself
# computes trajectories that differ from the cached kernels' by ~1e-12; topocli/dynamics/warm.py),
# and topocli's bytecode (an environment may forbid writing it at run time, so every start
# would compile the project's modules).
# A missing AOT module (deleted, or a fresh clone) redoes this step even when the stamp is current.
AOT_MISSING := $(if $(wildcard topocli/search/_fast_aot*.so),,aot-missing)
.PHONY: aot-missing

$(WARM): $(STAMP) topocli/search/fast.py $(wildcard topocli/*.py topocli/*/*.py) $(AOT_MISSING)
	@echo "compiling the search kernel (numba: its JIT cache, and ahead of time), the dynamics kernels and topocli's bytecode..."
	TOPOCLI_KERNEL=jit $(BIN)/python -m topocli.search.fast
	-$(BIN)/python -m topocli.search.aot
	$(BIN)/python -m topocli.dynamics.warm
	$(BIN)/python -m compileall -q topocli
	touch $(WARM)

demo: $(WARM)
	$(BIN)/python -m topocli.demo

test: $(WARM)
	TOPOCLI_REQUIRE_AOT=1 $(BIN)/python -m pytest -q -p no:cacheprovider

test-slow: $(WARM)
	$(BIN)/python -m pytest -q -p no:cacheprovider -m slow

# Whole-command wall times first (issue 10's targets), then every other benchmark's table.
bench: latency
	for b in benchmarks/*.py; do [ "$$b" = benchmarks/latency.py ] && continue; echo "== $$b"; $(BIN)/python $$b || exit 1; done

latency: $(WARM)
	@echo "== benchmarks/latency.py"
	$(BIN)/python benchmarks/latency.py --runs 5

# One target per batch folder, --out fixed: running it again resumes (complete jobs are skipped,
# failed ones rerun). See the README section `batch`.
sweep: $(WARM)
	$(BIN)/topocli batch maps/sweeps/movingai.yml --out runs/batch/movingai

schemas: $(STAMP)
	$(BIN)/topocli schema --out schemas

clean-venv:
	rm -rf $(VENV)
