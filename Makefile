# kfanim: make lab | make test | make notebooks | make bench | make app
#
# Every target sets itself up: the Debian libraries headless VTK needs (installed with apt-get
# when run as root, otherwise the exact command is printed), a virtual environment in .venv and
# the package with its lesson and test extras (re-installed only when pyproject.toml changes).

PYTHON ?= python3
VENV ?= .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.kfanim-installed
EXTRAS ?= lessons,test

IP ?= 127.0.0.1
PORT ?= 8888
APP_PORT ?= 8866
LAB_ARGS ?=
BENCH_ARGS ?=
# Two pytest workers; tests of one file (so the cells of one notebook) stay on one worker.
PYTEST_WORKERS ?= 2
PYTEST_ARGS ?=
JUNIT_XML ?= build/test-results.xml

# Debian packages: EGL and Mesa's software drivers for off-screen VTK; venv for python3 -m venv.
SYSTEM_PACKAGES ?= libegl1 libgl1-mesa-dri
# What the browser tests drive (make test): Debian's chromium, and a library it needs.
BROWSER_PACKAGES ?= chromium libatomic1
ROOT_FLAG := $(if $(filter 0,$(shell id -u)),--allow-root,)
NOTEBOOKS := $(sort $(wildcard notebooks/*.ipynb))
LINTED := kfanim tests benchmarks $(wildcard notebooks docs/*.py)

# The tools of the environment come first (jupyter, the kernel's python, ruff).
export PATH := $(abspath $(BIN)):$(PATH)

.PHONY: lab test fuzz lint notebooks images bench app system browser-system node-tools nbgitpuller-link clean

lab: $(STAMP)
	@echo "Starting JupyterLab on the lessons: open the URL with the token that it prints below"
	@echo "(http://$(IP):$(PORT)/lab/tree/notebooks/00_index.ipynb?token=...). Ctrl-C stops it."
	$(BIN)/python -m jupyterlab --ip=$(IP) --port=$(PORT) --ServerApp.root_dir=$(CURDIR) \
		--LabApp.default_url=/lab/tree/notebooks/00_index.ipynb $(ROOT_FLAG) $(LAB_ARGS)

test: lint browser-system node-tools
	@mkdir -p $(dir $(JUNIT_XML))
	$(BIN)/python -m pytest -n $(PYTEST_WORKERS) --dist loadfile --junitxml=$(JUNIT_XML) \
		tests $(wildcard notebooks) --nbval --nbval-current-env --nbval-sanitize-with tests/sanitize.cfg \
		$(PYTEST_ARGS)

# Exploratory fuzzing: the property and fuzz tests with random, many more hypothesis examples
# (the `fuzz` profile in tests/conftest.py). `make test` and CI run the same tests derandomized.
# A failure found here becomes an @example in its test.
FUZZ_ARGS ?=
fuzz: $(STAMP)
	$(BIN)/python -m pytest -n $(PYTEST_WORKERS) -p no:cacheprovider -m "not browser" \
		--hypothesis-profile=fuzz --hypothesis-show-statistics tests $(FUZZ_ARGS)

lint: $(STAMP)
	$(BIN)/ruff check $(LINTED)
	$(BIN)/ruff format --check $(LINTED)

# Stored notebook outputs use the static 3D picture, as the notebook tests do.
notebooks: export KFANIM_3D_BACKEND = image
notebooks: $(STAMP)
	$(if $(NOTEBOOKS),$(BIN)/jupyter nbconvert --to notebook --execute --inplace $(NOTEBOOKS))
	$(MAKE) images

images: $(STAMP)
	$(BIN)/python docs/make_images.py

bench: $(STAMP)
	$(BIN)/python -m benchmarks $(BENCH_ARGS)

app: $(STAMP)
	@echo "The Keyframe Studio: http://$(IP):$(APP_PORT)/"
	$(BIN)/python -m kfanim.nodelay voila notebooks/studio.ipynb --no-browser --port=$(APP_PORT) \
		--Voila.ip=$(IP)

# The environment: created once, re-installed when pyproject.toml is newer than the stamp.
$(STAMP): pyproject.toml | system
	@test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install -e '.[$(EXTRAS)]'
	@# the kfanim.nodelay server extension and JupyterLab's page config (an editable install
	@# skips data-files)
	install -D -m 644 jupyter-config/jupyter_server_config.d/kfanim.json \
		$(VENV)/etc/jupyter/jupyter_server_config.d/kfanim.json
	install -D -m 644 jupyter-config/labconfig/page_config.d/kfanim.json \
		$(VENV)/etc/jupyter/labconfig/page_config.d/kfanim.json
	@touch $@

# System prerequisites of a fresh Debian machine (checked on every run; it takes milliseconds).
system:
	@$(PYTHON) -c 'import sys; sys.exit(sys.version_info < (3, 11))' 2>/dev/null || { \
		echo "kfanim needs Python 3.11 or newer as '$(PYTHON)' (make PYTHON=python3.12 ...)."; \
		exit 1; }
	@missing=""; \
	if command -v dpkg-query >/dev/null 2>&1; then \
		for package in $(SYSTEM_PACKAGES); do \
			dpkg-query -W -f='$${db:Status-Status}\n' $$package 2>/dev/null | grep -qx installed \
				|| missing="$$missing $$package"; \
		done; \
	fi; \
	if [ ! -x $(BIN)/python ] && ! $(PYTHON) -c 'import ensurepip, venv' 2>/dev/null; then \
		missing="$$missing python3-venv"; \
	fi; \
	if [ -n "$$missing" ]; then \
		if [ "$$(id -u)" = 0 ] && command -v apt-get >/dev/null 2>&1; then \
			echo "Installing the Debian packages kfanim needs:$$missing"; \
			apt-get update && DEBIAN_FRONTEND=noninteractive apt-get install -y $$missing; \
		else \
			echo "kfanim needs these Debian packages:$$missing"; \
			echo "Install them (as root), then run make again:"; \
			echo "  sudo apt-get update && sudo DEBIAN_FRONTEND=noninteractive apt-get install -y$$missing"; \
			exit 1; \
		fi; \
	fi

# The browser tests' packages: installed when run as root; otherwise the exact command is printed
# and the browser tests are skipped (the test summary then says so in capitals; CI fails instead).
browser-system:
	@missing=""; \
	if command -v dpkg-query >/dev/null 2>&1; then \
		for package in $(BROWSER_PACKAGES); do \
			dpkg-query -W -f='$${db:Status-Status}\n' $$package 2>/dev/null | grep -qx installed \
				|| missing="$$missing $$package"; \
		done; \
	fi; \
	if [ -n "$$missing" ]; then \
		if [ "$$(id -u)" = 0 ] && command -v apt-get >/dev/null 2>&1; then \
			echo "Installing the Debian packages the browser tests need:$$missing"; \
			apt-get update && DEBIAN_FRONTEND=noninteractive apt-get install -y $$missing; \
		else \
			echo "*** The browser tests need these Debian packages:$$missing"; \
			echo "*** Without them the browser tests are SKIPPED. Install them (as root) with:"; \
			echo "***   sudo apt-get update && sudo DEBIAN_FRONTEND=noninteractive apt-get install -y$$missing"; \
		fi; \
	fi

# The node tools of tests/test_gltf.py (the Khronos glTF-Validator and three.js), pinned by
# tests/package-lock.json: installed with `npm ci` when npm exists and the lock file is newer
# than the installed copy; without npm those tests are skipped (Debian packages: nodejs npm).
node-tools:
	@if command -v npm >/dev/null 2>&1; then \
		if [ ! tests/node_modules/.package-lock.json -nt tests/package-lock.json ]; then \
			npm ci --prefix tests --no-audit --no-fund; \
		fi; \
	else \
		echo "*** npm is missing: the glTF validator and three.js tests are SKIPPED."; \
		echo "***   sudo apt-get install -y nodejs npm"; \
	fi

# One nbgitpuller link per notebook for a course on a JupyterHub (docs/teaching.md):
#   make nbgitpuller-link HUB=https://hub.example.edu [LESSONS_REPO=...] [LESSONS_BRANCH=...]
# The standard library only: no environment is needed.
HUB ?=
LESSONS_REPO ?= https://github.com/kfanim/kfanim
LESSONS_BRANCH ?= main
nbgitpuller-link:
	@test -n "$(HUB)" || { echo "make nbgitpuller-link needs the hub: HUB=https://hub.example.edu"; exit 2; }
	@$(PYTHON) docs/nbgitpuller_links.py "$(HUB)" --repo "$(LESSONS_REPO)" --branch "$(LESSONS_BRANCH)"

clean:
	rm -rf $(VENV) build .pytest_cache .ruff_cache .hypothesis tests/node_modules
