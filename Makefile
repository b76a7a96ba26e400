# friwalk-verify: everything a fresh machine needs is installed from this file.
PYTHON ?= python3
VENV   ?= .venv
PY     := $(VENV)/bin/python
STAMP  := $(VENV)/.installed

.PHONY: demo test test-fast proofs proofs-check bench figures ci-example lint clean

$(PY):
	$(PYTHON) -m venv $(VENV)

$(STAMP): pyproject.toml | $(PY)
	$(PY) -m pip install --quiet --upgrade pip
	$(PY) -m pip install --quiet -e '.[test]'
	touch $(STAMP)

## demo: create .venv, install, and verify the paper's approach function
demo: $(STAMP)
	$(VENV)/bin/friwalk-verify derive --check
	$(VENV)/bin/friwalk-verify check 'pi/2*tanh(l)'

## test: create or update .venv and run the whole test suite
test: $(STAMP)
	$(PY) -m pytest

## test-fast: the suite without tests marked slow
test-fast: $(STAMP)
	$(PY) -m pytest -m "not slow"

## proofs: regenerate proofs/ from the derivations
proofs: $(STAMP)
	$(VENV)/bin/friwalk-verify derive --out proofs

proofs-check: $(STAMP)
	$(VENV)/bin/friwalk-verify derive --check

## bench: run the benchmarks (ratios against baselines measured in the same run)
bench: $(STAMP)
	$(PY) -m benchmarks

## ci-example: the property checks of examples/friwalk.toml (also run by make test)
ci-example: $(STAMP)
	$(VENV)/bin/friwalk-verify ci --config examples/friwalk.toml

figures: $(STAMP)
	$(VENV)/bin/friwalk-verify figures --out figures

lint: $(STAMP)
	$(PY) -m pip install --quiet ruff mypy
	$(PY) -m ruff check friwalk_verify tests
	$(PY) -m mypy friwalk_verify

clean:
	rm -rf $(VENV) build *.egg-info .pytest_cache .hypothesis
