# The two entry points of the README: `make demo` and `make test`. Both set up .venv first.
# `make fuzz` runs the fuzz suite (tests/fuzz) with thousands of generated inputs and prints the counts.
VENV := .venv
STAMP := $(VENV)/.installed
export MUJOCO_GL ?= egl

.PHONY: setup demo test fuzz bench clean

$(STAMP): pyproject.toml scripts/setup.sh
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
	$(VENV)/bin/python -m pytest -q -n 2  # two workers: the machines have two cores

# FUZZ_SCALE multiplies every example count (0.1 for a quick trial); FUZZ_SEED makes a run repeatable.
FUZZ_SCALE ?= 1
FUZZ_SEED ?=
FUZZ_REPORT ?= out/fuzz/summary.json
fuzz: $(STAMP)
	VILAIN_FUZZ_PROFILE=fuzz VILAIN_FUZZ_SCALE=$(FUZZ_SCALE) VILAIN_FUZZ_REPORT=$(FUZZ_REPORT) \
		$(VENV)/bin/python -m pytest -q -p no:cacheprovider tests/fuzz $(if $(FUZZ_SEED),--hypothesis-seed=$(FUZZ_SEED))

# `make bench QUICK=1` passes --quick to the benchmarks that have it (planning_speed, scaling).
QUICK ?=
bench: $(STAMP)
	$(COMPILE)
	for b in benchmarks/*.py; do \
		extra=""; if [ -n "$(QUICK)" ] && grep -q -- '"--quick"' $$b; then extra="--quick"; fi; \
		echo "== $$b $$extra"; $(VENV)/bin/python $$b $$extra || exit 1; done

clean:
	rm -rf $(VENV) build src/*.egg-info .pytest_cache
