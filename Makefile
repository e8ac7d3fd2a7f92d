# SSG: the two set-up commands of the README, and a few more.
#   make demo   set up, build, run the main job (a handoff planned, executed in the simulator, shown in RViz, headless)
#   make test   set up, build, run every test (gtest, pytest, rostest); non-zero on failure
#   make bench  set up, build, run the benchmark scripts
SHELL := /bin/bash
TOP := $(CURDIR)
WS := $(TOP)/catkin_ws
export PATH := $(TOP)/.venv/bin:/usr/bin:/bin:/usr/sbin:/sbin:$(PATH)
JOBS ?= 2
SCENE ?= config/scenes/movo_two_tables.yaml
CATKIN_ARGS := -DCMAKE_BUILD_TYPE=Release -DPYTHON_EXECUTABLE=/usr/bin/python3 -DCATKIN_ENABLE_TESTING=ON

.PHONY: setup build demo test bench clean

setup:
	@bash scripts/setup.sh

build: setup
	@mkdir -p $(WS)/logs; echo "[build] catkin_make (log: catkin_ws/logs/build.log)"
	@cd $(WS) && catkin_make $(CATKIN_ARGS) -j$(JOBS) > logs/build.log 2>&1 \
	  || { tail -n 60 logs/build.log; echo "[build] catkin_make failed"; exit 1; }
	@echo "[build] ok"

demo: build
	@bash scripts/demo.sh $(SCENE)

test: build
	@bash test/run_tests.sh

bench: build
	@bash scripts/bench.sh

clean:
	rm -rf $(WS)/build $(WS)/devel $(WS)/install
