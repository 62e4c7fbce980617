# `make run` and `make test` each set up .venv on a fresh machine, then run.
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed
EXTRAS := jax,torch,test,crosscheck
# The vectors' consumer outside Python: gl-matrix under Node.js (crosscheck/glmatrix, pinned by its lock file)
GLM := crosscheck/glmatrix
GLM_STAMP := $(GLM)/node_modules/.installed

.PHONY: run test thorough setup clean

setup: $(STAMP) $(GLM_STAMP)

$(STAMP): pyproject.toml .ci/constraints.txt
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -c .ci/constraints.txt -e '.[$(EXTRAS)]'
	touch $(STAMP)

$(GLM_STAMP): $(GLM)/package.json $(GLM)/package-lock.json
	@command -v npm >/dev/null || { echo "npm (Node.js) is needed for the gl-matrix consumer of the vectors"; exit 1; }
	npm ci --prefix $(GLM) --no-audit --no-fund --loglevel=error
	touch $(GLM_STAMP)

run: $(STAMP)
	$(BIN)/cgconform run

test: $(STAMP) $(GLM_STAMP)
	$(BIN)/python -m pytest -n 2 -q tests

thorough: $(STAMP) $(GLM_STAMP)
	CGCONFORM_PROFILE=thorough $(BIN)/python -m pytest -n 2 -q tests

clean:
	rm -rf $(VENV) report $(GLM)/node_modules
