# fuzzypass: set-up and the main commands. Everything installs into .venv.
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
PY     := $(BIN)/python
# Debian packages the tests use: the fuzzylite CLI (cross-checks) and chromium (browser tests).
DEB_TEST_PKGS := fuzzylite chromium

.PHONY: run test bench bench-baseline fuzz loadtest lint deb-test-deps clean

$(PY):
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip

$(VENV)/.run-stamp: pyproject.toml | $(PY)
	$(PY) -m pip install --quiet -e ".[web,plot,tune,ssl]"
	touch $@

$(VENV)/.test-stamp: pyproject.toml | $(PY)
	$(PY) -m pip install --quiet -e ".[test]"
	touch $@

$(VENV)/.bench-stamp: pyproject.toml | $(PY)
	$(PY) -m pip install --quiet -e ".[test,bench]"
	touch $@

$(VENV)/.fuzz-stamp: pyproject.toml | $(PY)
	$(PY) -m pip install --quiet -e ".[test,fuzz]"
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

# The code before the compiled evaluation path, installed from this repository's own history into a
# scratch environment (same Python, same numpy), so that `make bench` measures both in one run.
BASELINE_REV := 55af331
BASELINE     := build/baseline/$(BASELINE_REV)
$(BASELINE)/.stamp: | $(PY)
	@git cat-file -e $(BASELINE_REV)^{commit} 2>/dev/null || { \
	  echo "commit $(BASELINE_REV) is not in this clone (a shallow clone?): git fetch --unshallow"; exit 1; }
	rm -rf $(BASELINE) && mkdir -p $(BASELINE)/src
	git archive $(BASELINE_REV) | tar -x -C $(BASELINE)/src
	$(PYTHON) -m venv $(BASELINE)/venv
	$(BASELINE)/venv/bin/python -m pip install --quiet \
	  "numpy==$$($(PY) -c 'import numpy; print(numpy.__version__)')" $(BASELINE)/src
	touch $@

bench-baseline: $(BASELINE)/.stamp

bench: $(VENV)/.bench-stamp $(BASELINE)/.stamp
	$(PY) benchmarks/speed.py --baseline-python $(BASELINE)/venv/bin/python
	$(PY) benchmarks/run.py
	$(PY) benchmarks/cluster.py

# The attack suite. Each fuzz target runs FUZZ_SECONDS; new inputs go to build/fuzz/<target>/,
# a finding (the input that raised) to build/fuzz/finding-<target>-*, and the seed corpus in
# tests/fuzz/corpus/<target>/ is only read. Every target runs; make fails if any found something.
FUZZ_SECONDS ?= 60
FUZZ_TARGETS := fis fll scene ssl
fuzz: $(VENV)/.fuzz-stamp
	@failed=""; for t in $(FUZZ_TARGETS); do \
	  mkdir -p build/fuzz/$$t; \
	  echo "fuzz $$t: $(FUZZ_SECONDS) s"; \
	  $(PY) tests/fuzz/fuzz_$$t.py -max_total_time=$(FUZZ_SECONDS) -timeout=20 -rss_limit_mb=2048 \
	    -dict=tests/fuzz/$$t.dict \
	    -artifact_prefix=build/fuzz/finding-$$t- build/fuzz/$$t tests/fuzz/corpus/$$t \
	    || failed="$$failed $$t"; \
	done; \
	if [ -n "$$failed" ]; then echo "fuzz: findings in:$$failed (see build/fuzz/finding-*)"; exit 1; fi; \
	echo "fuzz: no finding in $(FUZZ_TARGETS)"

# A bounded load test of `fuzzypass serve` on 127.0.0.1 (LOAD_SECONDS, at most 60).
LOAD_SECONDS ?= 30
loadtest: $(VENV)/.test-stamp
	$(PY) scripts/loadtest.py --seconds $(LOAD_SECONDS)

clean:
	rm -rf $(VENV) build .pytest_cache .mypy_cache .ruff_cache
