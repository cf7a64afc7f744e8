# Two commands do all set-up: `make demo` and `make test`.
# Both create .venv on first use (CPython 3.10-3.13) and keep DDS on loopback.

SHELL := /bin/bash
VENV := .venv
PY := $(VENV)/bin/python
# The first CPython 3.10-3.13 found, unless PYTHON is given.
PYTHON ?= $(shell for p in python3.12 python3.11 python3.13 python3.10 python3; do \
	command -v $$p >/dev/null 2>&1 && $$p -c 'import sys; sys.exit(not (3, 10) <= sys.version_info[:2] <= (3, 13))' 2>/dev/null && { echo $$p; break; }; done)

export ROS_AUTOMATIC_DISCOVERY_RANGE ?= LOCALHOST
export ROS_DOMAIN_ID ?= 42
export PYTHONDONTWRITEBYTECODE := 1

.PHONY: venv test demo benchmarks clean

# tf2_msgs has no wheel: interfaces/build.py builds it into the venv unless it imports.
$(VENV)/.runtime: requirements.txt setup.py setup.cfg package.xml interfaces/build.py \
		$(wildcard interfaces/*/package.xml interfaces/*/CMakeLists.txt interfaces/*/msg/*.msg)
	@test -n "$(PYTHON)" || { echo 'make: no CPython 3.10-3.13 found (set PYTHON=...)'; exit 1; }
	test -x $(PY) || $(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip
	$(PY) -m pip install --quiet -r requirements.txt
	$(PY) interfaces/build.py
	$(PY) -m pip install --quiet --no-deps -e .
	touch $@

$(VENV)/.test: $(VENV)/.runtime requirements-test.txt
	$(PY) -m pip install --quiet -r requirements-test.txt
	touch $@

venv: $(VENV)/.runtime

test: $(VENV)/.test
	$(PY) -m pytest

demo: $(VENV)/.runtime
	$(PY) -m planar_kinematics.demo

benchmarks: $(VENV)/.test
	$(PY) benchmarks/core_vs_pinocchio.py

clean:
	rm -rf $(VENV) build install log *.egg-info .pytest_cache .hypothesis
