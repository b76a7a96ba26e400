# friwalk-verify: everything a fresh machine needs is installed from this file.
PYTHON ?= python3
VENV   ?= .venv
PY     := $(VENV)/bin/python
STAMP  := $(VENV)/.installed

.PHONY: demo test test-fast proofs proofs-check bench figures ci-example lint clean docs readme docs-figures

$(PY):
	$(PYTHON) -m venv $(VENV)

$(STAMP): pyproject.toml | $(PY)
	$(PY) -m pip install --quiet --upgrade pip
	$(PY) -m pip install --quiet -e '.[test,docs,dev]'
	touch $(STAMP)

## demo: create .venv, install, and verify the paper's approach function
demo: $(STAMP)
	$(VENV)/bin/friwalk-verify derive --check
	$(VENV)/bin/friwalk-verify check 'pi/2*tanh(l)'
	@echo "friwalk-verify is installed in $(VENV): run '. $(VENV)/bin/activate' to use it as friwalk-verify (or call $(VENV)/bin/friwalk-verify)"

## test: create or update .venv and run the whole test suite (TEST_JOBS processes, default 2)
TEST_JOBS ?= 2
test: $(STAMP)
	$(PY) -m pytest -n $(TEST_JOBS) --dist loadfile

## test-fast: the suite without tests marked slow
test-fast: $(STAMP)
	$(PY) -m pytest -n $(TEST_JOBS) --dist loadfile -m "not slow"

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

## docs: build the documentation site strictly into site/ (a broken reference fails; make test builds it too)
## (offline: MathJax is vendored in docs/javascripts/mathjax/; progress is logged per notebook)
docs: $(STAMP)
	NO_MKDOCS_2_WARNING=1 $(PY) -m mkdocs build --strict

## readme: rerun every console block of README.md and docs/*.md and rewrite their expected output
readme: $(STAMP)
	$(PY) -m tests.readme_blocks --update --long README.md docs/*.md docs/guide/*.md

## docs-figures: regenerate the committed PNGs in docs/figures/ with the project's commands
docs-figures: $(STAMP)
	rm -rf build/docs-figures && mkdir -p build/docs-figures
	$(VENV)/bin/friwalk-verify figures --out build/docs-figures
	$(VENV)/bin/friwalk-verify simulate --approach-angle 1.0471975511965976 --l 4 --theta 2 --plot build/docs-figures
	$(VENV)/bin/friwalk-verify compare --sample 200 --seed 0 --hybrid closed-form --plot build/docs-figures
	$(VENV)/bin/friwalk-verify design tanh --delay 0.05 --band-limit 0.02 --all-bands --report build/docs-figures/design > /dev/null
	cp build/docs-figures/design/design.png build/docs-figures/design-tradeoff.png
	cp build/docs-figures/*.png docs/figures/
	rm -f docs/figures/simulate-plane.png docs/figures/simulate-errors.png

## lint: ruff over the code, tests, benchmarks and tools, and mypy over the package (the dev extra)
lint: $(STAMP)
	$(PY) -m ruff check friwalk_verify tests benchmarks tools
	$(PY) -m mypy friwalk_verify

clean:
	rm -rf $(VENV) build site *.egg-info .pytest_cache .hypothesis
