# The two commands of README.md. Both set up first (tools/setup.sh is
# idempotent: a second run only checks stamps).
SHELL := /bin/bash
SCENARIO ?= soft_soil_stand
ARGS ?=
PYTEST_ARGS ?=

.PHONY: setup demo drive test bench clean

setup:
	@bash tools/setup.sh

demo: setup
	@source tools/env.sh && python scripts/run_scenario.py $(SCENARIO) $(ARGS)

drive: setup
	@source tools/env.sh && python scripts/drive.py $(ARGS)

test: setup
	@source tools/env.sh && ruff check . && python -m pytest -n 2 $(PYTEST_ARGS)

bench: setup
	@source tools/env.sh && for b in scripts/bench_*.py; do python $$b || exit 1; done

clean:
	rm -rf build install log .pytest_cache
