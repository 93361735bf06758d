# Set-up is two commands: `make reproduce` and `make test`. Each creates .venv when absent.
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
OUT ?= report

.PHONY: reproduce test docs benchmark clean

$(BIN)/python:
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip

$(VENV)/.installed: $(BIN)/python pyproject.toml
	$(BIN)/python -m pip install --quiet -e .
	touch $@

$(VENV)/.installed-test: $(VENV)/.installed pyproject.toml
	$(BIN)/python -m pip install --quiet -e '.[test,distributed,fast]'
	touch $@

$(VENV)/.installed-docs: $(VENV)/.installed pyproject.toml
	$(BIN)/python -m pip install --quiet -e '.[docs,distributed,fast]'
	touch $@

reproduce: $(VENV)/.installed
	$(BIN)/rayleigh-walker reproduce --out $(OUT)

# the site's ledger and findings pages are generated from the report: written first where it is missing
$(OUT)/report.json: | $(VENV)/.installed
	$(BIN)/rayleigh-walker reproduce --out $(OUT)

# the documentation site, offline, warnings as errors, every tutorial executed; then every internal link checked
docs: $(VENV)/.installed-docs $(OUT)/report.json
	rm -rf docs/_build docs/generated docs/tutorials docs/jupyter_execute
	RAYLEIGH_WALKER_REPORT=$(abspath $(OUT))/report.json $(BIN)/python -m sphinx -b html -W --keep-going -E docs docs/_build/html
	$(BIN)/python docs/_ext/check_links.py docs/_build/html

test: $(VENV)/.installed-test
	$(BIN)/python -m pytest

benchmark: $(VENV)/.installed-test
	$(BIN)/python benchmarks/bench_analyze.py
	$(BIN)/python benchmarks/bench_bessel.py
	$(BIN)/python benchmarks/bench_derive.py
	$(BIN)/python benchmarks/bench_floquet.py
	$(BIN)/python benchmarks/bench_lyapunov.py
	$(BIN)/python benchmarks/bench_memory.py
	$(BIN)/python benchmarks/bench_onebounce.py
	$(BIN)/python benchmarks/bench_onset.py
	$(BIN)/python benchmarks/bench_pathmemory.py
	$(BIN)/python benchmarks/bench_periodic.py
	$(BIN)/python benchmarks/bench_reproduce.py
	$(BIN)/python benchmarks/bench_startup.py
	$(BIN)/python benchmarks/bench_sweep.py
	$(BIN)/python benchmarks/bench_trajectory.py

clean:
	rm -rf $(VENV) $(OUT) build *.egg-info docs/_build docs/generated docs/tutorials docs/jupyter_execute
