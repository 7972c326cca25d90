# The two entry points of the README: `make demo` and `make test`. Both set up .venv first.
# `make fuzz` runs the fuzz suite (tests/fuzz) with thousands of generated inputs and prints the counts.
# `make lock` re-resolves requirements.lock after a change to pyproject.toml, keeping every pin it can;
# `make lock UPGRADE=1` moves every pin to the newest release pyproject.toml allows.
# `make test-latest` runs the suite in .venv-latest with the newest releases pyproject.toml allows.
VENV := .venv
STAMP := $(VENV)/.installed
export MUJOCO_GL ?= egl

.PHONY: setup demo test test-latest lock fuzz bench clean

$(STAMP): pyproject.toml requirements.lock scripts/setup.sh
	bash scripts/setup.sh
	touch $(STAMP)

setup: $(STAMP)

# compileall: byte-code for sources changed since setup (see scripts/setup.sh; a no-op when fresh)
COMPILE := $(VENV)/bin/python -m compileall -q src

demo: $(STAMP)
	$(COMPILE)
	$(VENV)/bin/vilain-tamp demo

test: $(STAMP)
	$(COMPILE)
	$(VENV)/bin/ruff check src tests benchmarks scripts  # lint and import order ([tool.ruff])
	$(VENV)/bin/mypy  # the types ([tool.mypy]: strict on contract, symbolic, motion)
	$(VENV)/bin/python -m pytest -q -n 2  # two workers: the machines have two cores

# The newest releases pyproject.toml allows, in their own environment (never .venv): what a new
# release of a dependency changes shows here, on purpose, before anyone raises a pin.
LATEST := .venv-latest
test-latest:
	rm -rf $(LATEST)
	$${PYTHON:-python3} -m venv $(LATEST)
	$(LATEST)/bin/python -m pip install -q --upgrade pip setuptools wheel
	$(LATEST)/bin/python -m pip install -q --upgrade -e '.[test]'
	@echo "== newer than requirements.lock:"; $(LATEST)/bin/python scripts/lock_check.py --installed
	$(LATEST)/bin/python -m compileall -q src
	VILAIN_ENVIRONMENT=latest $(LATEST)/bin/python -m pytest -q -n 2

# uv resolves the lock (universal, with every distribution's hash); pip installs it (scripts/setup.sh).
UV_VERSION := 0.13.15
TOOLS := .venv-tools
UV := $(TOOLS)/bin/uv
UPGRADE ?=
$(UV):
	$${PYTHON:-python3} -m venv $(TOOLS)
	$(TOOLS)/bin/python -m pip install -q uv==$(UV_VERSION) packaging
lock: $(UV)
	$(UV) pip compile pyproject.toml requirements/build.in --extra test --generate-hashes --universal \
		--python-version 3.11 --custom-compile-command "make lock" --quiet -o requirements.lock $(if $(UPGRADE),--upgrade)
	$(TOOLS)/bin/python scripts/lock_check.py --pyproject

# FUZZ_SCALE multiplies every example count (0.1 for a quick trial); FUZZ_SEED makes a run repeatable.
FUZZ_SCALE ?= 1
FUZZ_SEED ?=
FUZZ_REPORT ?= out/fuzz/summary.json
fuzz: $(STAMP)
	VILAIN_FUZZ_PROFILE=fuzz VILAIN_FUZZ_SCALE=$(FUZZ_SCALE) VILAIN_FUZZ_REPORT=$(FUZZ_REPORT) \
		$(VENV)/bin/python -m pytest -q -p no:cacheprovider tests/fuzz $(if $(FUZZ_SEED),--hypothesis-seed=$(FUZZ_SEED))

# `make bench` runs every benchmark's quick default (issue 30: within 15 minutes on 2 cores), each
# ending with its medians beside their targets; `make bench FULL=1` passes --full to the scripts that
# have a long study (perception_noise: every problem, 5 seeds, 26 minutes alone; see benchmarks/bench_mode.py).
FULL ?=
bench: $(STAMP)
	$(COMPILE)
	for b in benchmarks/*.py; do \
		grep -q '^def main' $$b || continue; \
		extra=""; if [ -n "$(FULL)" ] && grep -q 'add_mode(' $$b; then extra="--full"; fi; \
		echo "== $$b $$extra"; $(VENV)/bin/python $$b $$extra || exit 1; done

clean:
	rm -rf $(VENV) $(LATEST) $(TOOLS) build src/*.egg-info .pytest_cache
