# The two commands of the README: `make demo` and `make test`.
# Both create .venv on first use and install the project into it (editable, with
# every extra the tests need); later runs reuse it until pyproject.toml changes.

PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed

.PHONY: demo test fuzz lint bench clean

$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e '.[test]'
	touch $(STAMP)

demo: $(STAMP)
	$(BIN)/cadbertrand demo

test: $(STAMP)
	$(BIN)/python -m ruff check cadbertrand tests examples benchmarks
	$(BIN)/python -m pytest

# The fuzz of the public API at 10,000 random examples (make test runs 2,000 fixed ones).
fuzz: $(STAMP)
	CADBERTRAND_FUZZ_EXAMPLES=10000 $(BIN)/python -m pytest -q tests/test_fuzz.py

bench: $(STAMP)
	$(BIN)/python benchmarks/frames.py
	$(BIN)/python benchmarks/mate.py
	$(BIN)/python benchmarks/native.py

clean:
	rm -rf $(VENV) build *.egg-info .pytest_cache .hypothesis
