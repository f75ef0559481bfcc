# The two entry points of the README. Both create .venv when it is missing and install the project into it.
PYTHON ?= python3
VENV   ?= .venv
PY     := $(VENV)/bin/python
STAMP  := $(VENV)/.ifd-installed

.PHONY: report test bench regress clean-venv

$(STAMP): pyproject.toml
	@test -x $(PY) || $(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip
	$(PY) -m pip install --quiet -e '.[test]'
	@touch $(STAMP)

report: $(STAMP)
	$(VENV)/bin/ifd report

# The suite in parallel on the machine's cores (pytest-xdist), one test file per worker at a time so that a
# file's module fixtures are built once, in the order tests/conftest.py gives (the files with slow tests first;
# xdist would otherwise sort the files by their number of tests); .ci/run adds a one-process reverse-order run.
test: $(STAMP)
	$(PY) -m pytest -q -n auto --dist loadfile --no-loadscope-reorder

bench: $(STAMP)
	$(PY) scripts/bench.py

clean-venv:
	rm -rf $(VENV)

regress: $(STAMP)
	$(VENV)/bin/ifd report --out reports/latest
	$(VENV)/bin/ifd regress --baseline reports/baseline/summary.json --summary reports/latest/summary.json --tolerances reports/baseline/tolerances.toml
