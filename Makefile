# HexCommand: `make run` starts everything, `make test` runs the whole suite. Both bootstrap first.
PYTHON ?= $(shell command -v python3.11 || command -v python3)
VENV := .venv
PY := $(VENV)/bin/python
STAMP := $(VENV)/.installed-$(shell cat requirements.txt | md5sum | cut -c1-12)
export MUJOCO_GL ?= egl
export PYTHONUNBUFFERED := 1

.PHONY: run test bootstrap prepare bench clean

run: bootstrap
	$(PY) manage.py serve

test: bootstrap
	$(PY) -m pytest $(PYTEST_ARGS)

bootstrap: $(STAMP) prepare

$(STAMP): requirements.txt
	test -x $(PY) || $(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip
	$(PY) -m pip install --quiet -r requirements.txt
	$(PY) -m playwright --version >/dev/null
	rm -f $(VENV)/.installed-*
	touch $@

# Database, world and models: idempotent, fast when already done.
prepare:
	$(PY) manage.py migrate --verbosity 0
	$(PY) manage.py seed_world
	$(PY) -m interaction.speech prepare

bench: bootstrap
	for b in bench/*.py; do echo "== $$b"; $(PY) $$b || exit 1; done

clean:
	rm -rf var/ .pytest_cache
