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
# file's module fixtures are built once; .ci/run adds a one-process run in reverse file order.
test: $(STAMP)
	$(PY) -m pytest -q -n auto --dist loadfile

bench: $(STAMP)
	$(PY) scripts/bench.py

clean-venv:
	rm -rf $(VENV)

regress: $(STAMP)
	$(VENV)/bin/ifd report --out reports/latest
	$(VENV)/bin/ifd regress --baseline reports/baseline/summary.json --summary reports/latest/summary.json --tolerances reports/baseline/tolerances.toml
