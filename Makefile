# The two commands of the README:
#   make reproduce   set up .venv and write the paper's reproduction report to ./report
#   make test        set up .venv and run the test suite
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed
OUT    ?= report
# Bytecode is cached under .venv/pycache even where the shell sets PYTHONDONTWRITEBYTECODE
# (the source tree stays clean): each of the suite's processes would compile every module again.
PYENV  := env -u PYTHONDONTWRITEBYTECODE PYTHONPYCACHEPREFIX=$(CURDIR)/$(VENV)/pycache

.PHONY: setup engine reproduce test bench clean

$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e '.[test]'
	touch $(STAMP)

# numba compiles the simulation engine on its first run (about a minute, on one core) and caches
# it beside its sources; one short run does it here, as a build step, when that cache lacks it or
# was made of other sources (hiirs.numerics.kernel_cache.engine_ready), so that the suite's two
# workers start on a filled cache
engine: $(STAMP)
	@$(PYENV) $(BIN)/python -c "from hiirs.numerics.kernel_cache import engine_ready; raise SystemExit(not engine_ready())" || { \
	d=$$(mktemp -d) && trap 'rm -rf "$$d"' EXIT && \
	$(PYENV) $(BIN)/hiirs simulate --config physical_hiirs --road-class C --duration 0.05 --no-progress --out "$$d/run" >/dev/null; }

setup: $(STAMP)

reproduce: $(STAMP)
	$(BIN)/hiirs reproduce --out $(OUT)

test: engine
	$(PYENV) OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1 $(BIN)/python -m pytest -n 2 --dist loadgroup --no-loadscope-reorder

bench: $(STAMP)
	for b in bench/bench_*.py; do $(BIN)/python $$b || exit 1; done

clean:
	rm -rf $(VENV) $(OUT) build src/*.egg-info
