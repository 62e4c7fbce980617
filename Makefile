# `make run` and `make test` each set up .venv on a fresh machine, then run.
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed
EXTRAS := jax,torch,test,crosscheck
# The vectors' consumer outside Python: gl-matrix under Node.js (crosscheck/glmatrix, pinned by its lock file)
GLM := crosscheck/glmatrix
GLM_STAMP := $(GLM)/node_modules/.installed
# ... and three.js (crosscheck/threejs, pinned by its lock file; the judging rules shared in crosscheck/js)
THREE := crosscheck/threejs
THREE_STAMP := $(THREE)/node_modules/.installed
# The vectors' C++ consumer: Eigen 3.4 and glm 0.9.9 (crosscheck/cpp, docs/cpp.md), from Debian's packages
CPP := crosscheck/cpp
CPP_HEADERS := /usr/include/eigen3/Eigen/Geometry /usr/include/glm/glm.hpp /usr/include/nlohmann/json.hpp

.PHONY: run test thorough setup clean cpp

setup: $(STAMP) $(GLM_STAMP) $(THREE_STAMP) cpp

$(STAMP): pyproject.toml .ci/constraints.txt
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -c .ci/constraints.txt -e '.[$(EXTRAS)]'
	touch $(STAMP)

$(GLM_STAMP): $(GLM)/package.json $(GLM)/package-lock.json
	@command -v npm >/dev/null || { echo "npm (Node.js) is needed for the gl-matrix consumer of the vectors"; exit 1; }
	npm ci --prefix $(GLM) --no-audit --no-fund --loglevel=error
	touch $(GLM_STAMP)

$(THREE_STAMP): $(THREE)/package.json $(THREE)/package-lock.json
	@command -v npm >/dev/null || { echo "npm (Node.js) is needed for the three.js consumer of the vectors"; exit 1; }
	npm ci --prefix $(THREE) --no-audit --no-fund --loglevel=error
	touch $(THREE_STAMP)

# g++ and the three packages when a header is missing (CI: root on a fresh Debian 12; else sudo),
# then build/check and build/check-planted (nothing to do when they are up to date)
cpp:
	@missing=; for h in $(CPP_HEADERS); do test -f $$h || missing=1; done; command -v g++ >/dev/null || missing=1; \
	if [ -n "$$missing" ]; then \
	  command -v apt-get >/dev/null || { echo "crosscheck/cpp needs g++, libeigen3-dev, libglm-dev and nlohmann-json3-dev"; exit 1; }; \
	  sudo=; [ "$$(id -u)" = 0 ] || sudo=sudo; \
	  $$sudo apt-get update && $$sudo apt-get install -y --no-install-recommends g++ libeigen3-dev libglm-dev nlohmann-json3-dev; \
	fi
	$(MAKE) -C $(CPP) -j2

run: $(STAMP)
	$(BIN)/cgconform run

test: $(STAMP) $(GLM_STAMP) $(THREE_STAMP) cpp
	$(BIN)/python -m pytest -n 2 -q tests

thorough: $(STAMP) $(GLM_STAMP) $(THREE_STAMP) cpp
	CGCONFORM_PROFILE=thorough $(BIN)/python -m pytest -n 2 -q tests

clean:
	rm -rf $(VENV) report $(GLM)/node_modules $(THREE)/node_modules $(CPP)/build
