# Armature: make help lists the targets.
SHELL := /bin/bash
.SHELLFLAGS := -euo pipefail -c
.DELETE_ON_ERROR:
.DEFAULT_GOAL := help
MAKEFLAGS += --no-builtin-rules --no-builtin-variables

PYTHON ?= python3
VENV ?= .venv
OUT ?= exports
POSE ?=
MODEL ?=
POSES ?=
FORMAT ?=
PYTEST_ARGS ?=

ARMATURE := $(VENV)/bin/armature
STAMP := $(VENV)/.installed
SCAD_LIB := $(wildcard scad/lib/*.scad)
PY_SOURCES := $(shell find py/armature -name '*.py' 2>/dev/null)
ARMATURE_OPTS := $(if $(MODEL),--model $(MODEL)) $(if $(POSES),--poses $(POSES))

.PHONY: help setup system export _export test pictures bench gui clean

help: ## List the targets
	@echo "Armature: articulated models in OpenSCAD and build123d"
	@echo "usage: make export POSE=wave [MODEL=robot_arm] [POSES=file.json]; make test"
	@grep -E '^[a-zA-Z_-]+:.*## ' $(MAKEFILE_LIST) | sort | awk 'BEGIN {FS = ":.*## "} {printf "  %-10s %s\n", $$1, $$2}'

setup: system $(STAMP) ## Install OpenSCAD (apt-get, as root) and the Python package (.venv); idempotent

system: ## Check for OpenSCAD, Xvfb, xdotool, admesh, PrusaSlicer, FreeCAD, check_urdf; apt-get them where missing (root only)
	@missing=""; \
	for tool in openscad:openscad xvfb-run:xvfb xauth:xauth admesh:admesh import:imagemagick \
	            prusa-slicer:prusa-slicer xdotool:xdotool freecadcmd:freecad check_urdf:liburdfdom-tools; do \
	  command -v "$${tool%%:*}" >/dev/null 2>&1 || missing="$$missing $${tool##*:}"; \
	done; \
	[ -e /usr/share/fonts/truetype/dejavu/DejaVuSans.ttf ] || missing="$$missing fonts-dejavu-core"; \
	if [ -n "$$missing" ]; then \
	  if [ "$$(id -u)" = 0 ] && command -v apt-get >/dev/null 2>&1; then \
	    echo "setup: installing$$missing with apt-get"; \
	    export DEBIAN_FRONTEND=noninteractive; \
	    apt-get update -qq && apt-get install -y -qq --no-install-recommends $$missing >/dev/null; \
	  else \
	    echo "setup: missing$$missing; install them (Debian: sudo apt-get install$$missing)," \
	         "or point OPENSCAD at an OpenSCAD 2021.01 or newer" >&2; exit 1; \
	  fi; \
	fi

$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(VENV)/bin/pip install --quiet --upgrade pip
	$(VENV)/bin/pip install --quiet -e '.[test]'
	touch $@

export: setup ## Write posed STL and 3MF of both implementations to exports/: POSE=wave [MODEL=...] [POSES=file.json] [FORMAT=stl,3mf,step]
	@if [ -z "$(POSE)" ]; then echo "usage: make export POSE=<pose> [MODEL=<model>] [POSES=<file.json>]" >&2; exit 2; fi
	@models="$$($(ARMATURE) plan $(POSE) $(ARMATURE_OPTS))"; \
	$(MAKE) --no-print-directory _export EXPORT_MODELS="$$models"

# One grouped rule per model: the files of a model in POSE (FORMAT's) are rebuilt
# together, and only when the model's .scad, the lib, its pose file or the
# Python package changed.
comma := ,
EXPORT_FORMATS := $(if $(FORMAT),$(subst $(comma), ,$(FORMAT)),stl 3mf)
export_files = $(foreach e,$(EXPORT_FORMATS),$(foreach i,$(if $(filter step,$(e)),build123d,openscad build123d),$(OUT)/$(1)-$(POSE)-$(i).$(e)))
define export_rule
$(call export_files,$(1)) &: scad/$(1).scad $(SCAD_LIB) $(if $(POSES),$(POSES),poses/$(1).json) $(PY_SOURCES) $(STAMP)
	$(ARMATURE) export $(1) $(POSE) --out $(OUT) $(if $(POSES),--poses $(POSES)) $(if $(FORMAT),--format $(FORMAT))
endef
$(foreach m,$(EXPORT_MODELS),$(eval $(call export_rule,$(m))))

_export: $(foreach m,$(EXPORT_MODELS),$(call export_files,$(m)))

test: setup ## Run the test suite (every model, every pose, OpenSCAD against build123d)
	@rc=0; $(VENV)/bin/pytest $(PYTEST_ARGS) || rc=$$?; \
	if [ $$rc -eq 5 ]; then echo "make test: pytest collected no tests; that is a failure" >&2; exit 1; fi; \
	exit $$rc

pictures: setup ## Render every pose of every model to docs/pictures/ (the README's pictures)
	$(ARMATURE) pictures --out docs/pictures

bench: setup ## Time exports and comparisons; prints a table
	$(VENV)/bin/python bench/bench.py

gui: system ## Open MODEL (default robot_arm) in the OpenSCAD GUI; its presets are the poses
	openscad scad/$(or $(MODEL),robot_arm).scad

clean: ## Remove generated exports
	find $(OUT) -mindepth 1 ! -name .gitignore ! -name README.md -delete
