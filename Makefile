# The two commands of the README: `make demo` and `make test`.
# Both create .venv on first use and install the project into it (editable, with
# every extra the tests need); later runs reuse it until pyproject.toml changes.

PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed

.PHONY: demo test lint bench clean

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

bench: $(STAMP)
	$(BIN)/python benchmarks/frames.py
	$(BIN)/python benchmarks/mate.py
	$(BIN)/python benchmarks/native.py

clean:
	rm -rf $(VENV) build *.egg-info .pytest_cache .hypothesis
