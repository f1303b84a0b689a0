# rotorlab: two commands on a fresh machine with Python >= 3.11 and gcc.
#   make run   - create .venv, install, simulate the default preset, write results and plots to out/
#   make test  - create .venv if needed, install, run the linter and the test suite
#   make docs  - build the documentation site into site/ (mkdocs-material, API reference from the docstrings)
PYTHON ?= python3
VENV   := .venv
PY     := $(VENV)/bin/python
STAMP  := $(VENV)/.installed
PRESET ?= flapping-rotor-demo
OUT    ?= out

.PHONY: run test docs lint bench bench-intermeshing intermeshing mutations browser clean

$(STAMP): pyproject.toml
	@$(PYTHON) -c 'import sys; sys.exit(0 if sys.version_info >= (3, 11) else "rotorlab needs Python >= 3.11, found " + sys.version.split()[0])'
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip
	$(PY) -m pip install --quiet -e ".[test]"
	@touch $(STAMP)

run: $(STAMP)
	@mkdir -p $(OUT)
	$(PY) -m rotorlab.cli.app info $(PRESET)
	$(PY) -m rotorlab.cli.app simulate $(PRESET) --out $(OUT)/$(PRESET).nc --plot $(OUT)/$(PRESET).png
	$(PY) -m rotorlab.cli.app plot $(OUT)/$(PRESET).nc --out $(OUT)/$(PRESET)-states.png \
		-c base.vx -c base.vy -c base.vz -c base.wx -c base.wy -c base.wz
	@echo "results and plots in $(OUT)/"

test: $(STAMP)
	$(PY) -m ruff check src tests benchmarks examples
	$(PY) -m pytest -q -n auto --dist loadgroup

# headless Chromium for the browser tests (Debian's package; needs root and apt-get)
browser:
	$(PYTHON) tests/browser.py --install

# the full site (theme, API pages); tests/test_docs_site.py builds it quickly and strictly in `make test`
docs: $(STAMP)
	$(PY) -m pip install --quiet -e ".[docs]"
	NO_MKDOCS_2_WARNING=1 $(PY) -m mkdocs build --strict --site-dir site
	@echo "documentation site in site/ (open site/index.html)"

lint: $(STAMP)
	$(PY) -m ruff check src tests benchmarks examples

bench: $(STAMP)
	$(PY) -m pip install --quiet -e ".[bench]"
	$(PY) benchmarks/engine.py

# by hand, not in `make test`: inject each physics bug of benchmarks/mutations.py in a scratch copy
mutations: $(STAMP)
	$(PY) benchmarks/mutations.py

intermeshing: $(STAMP)
	$(PY) examples/intermeshing_quadrotor.py --out $(OUT)

bench-intermeshing: $(STAMP)
	$(PY) benchmarks/intermeshing.py

clean:
	rm -rf $(OUT) site .pytest_cache .ruff_cache .rotorlab_cache
