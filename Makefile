# fuzzypass: set-up and the main commands. Everything installs into .venv.
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
PY     := $(BIN)/python
# Debian packages the tests use: the fuzzylite CLI (cross-checks) and chromium (browser tests).
DEB_TEST_PKGS := fuzzylite chromium

.PHONY: run test bench lint deb-test-deps clean

$(PY):
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip

$(VENV)/.run-stamp: pyproject.toml | $(PY)
	$(PY) -m pip install --quiet -e ".[web,plot,tune]"
	touch $@

$(VENV)/.test-stamp: pyproject.toml | $(PY)
	$(PY) -m pip install --quiet -e ".[test]"
	touch $@

$(VENV)/.bench-stamp: pyproject.toml | $(PY)
	$(PY) -m pip install --quiet -e ".[test,bench]"
	touch $@

run: $(VENV)/.run-stamp
	$(BIN)/fuzzypass serve

deb-test-deps:
	@missing=""; for p in $(DEB_TEST_PKGS); do \
	  dpkg -s $$p >/dev/null 2>&1 || missing="$$missing $$p"; done; \
	if [ -n "$$missing" ]; then \
	  if [ "$$(id -u)" = 0 ]; then \
	    echo "installing Debian packages:$$missing"; \
	    apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq $$missing >/dev/null; \
	  else echo "warning: missing Debian packages (run as root to install):$$missing"; fi; \
	fi

lint: $(VENV)/.test-stamp
	$(BIN)/ruff check src tests benchmarks scripts
	$(BIN)/ruff format --check src tests benchmarks scripts
	$(BIN)/mypy

test: $(VENV)/.test-stamp deb-test-deps lint
	$(BIN)/pytest

bench: $(VENV)/.bench-stamp
	$(PY) benchmarks/run.py

clean:
	rm -rf $(VENV) build .pytest_cache .mypy_cache .ruff_cache
