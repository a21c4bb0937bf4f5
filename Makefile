# Formation control workspace. `make setup` once, then `make test`; `make demo` shows the team.
SHELL := /bin/bash
VENV := .venv
STAMP := catkin_ws/devel/setup.bash
# Debian's ROS lives in /usr/bin/python3; the venv (system site packages) adds the pins.
RUN := source catkin_ws/devel/setup.bash && PATH=$(CURDIR)/$(VENV)/bin:/usr/bin:$$PATH
PYTEST_ARGS ?=
# make test's workers (pytest-xdist): a scenario run holds simulated time in lockstep, so its
# processes wait for each other and one run alone keeps about 1.4 of the 2 cores busy; three
# runs at once fill them (README "Tests": 25.7 min against 29.7 min at two, fresh clones in turn)
JOBS ?= 3

.PHONY: setup test test-unit test-ros bench demo soak scenarios check-bag clean
SEED ?= 1

setup:
	bash scripts/setup.sh

$(STAMP):
	bash scripts/setup.sh

test: setup
	$(RUN) python -m pytest tests -n $(JOBS) --dist loadgroup $(PYTEST_ARGS)

test-unit: $(STAMP)
	$(RUN) python -m pytest tests/unit $(PYTEST_ARGS)

test-ros: $(STAMP)
	$(RUN) python -m pytest tests/ros $(PYTEST_ARGS)

bench: $(STAMP)
	$(RUN) python benchmarks/run.py

# Thesis S4: the leader fails after one lap, robot1 takes over; the failed leader comes back.
demo: $(STAMP)
	$(RUN) rosrun formation_sim run_scenario s4_leader_failure --out out/demo

# Every packaged scenario (thesis S3-1 .. S3-5, E3-1, E3-2, S4 and E4 cases), one table.
scenarios: $(STAMP)
	$(RUN) python scripts/all_scenarios.py out/scenarios

# The suite's soak tests (600 s seeded, --soak), then 30 minutes of simulated time with random
# failures and recoveries every 20-60 s (seeded).
soak: $(STAMP)
	$(RUN) python -m pytest tests/ros/test_scenarios.py --soak -m soak $(PYTEST_ARGS)
	mkdir -p out/soak
	$(RUN) rosrun formation_sim make_soak --seed $(SEED) --duration 1800 --out out/soak/soak.yaml \
	  && rosrun formation_sim run_scenario out/soak/soak.yaml --out out/soak

# A recorded run (the runner's, bags/, or a team's own rosbag record) checked and summarised.
BAG ?=
SCENARIO ?=
OUT ?=
check-bag: $(STAMP)
	@if [ -z "$(BAG)" ]; then echo 'check-bag: no bag. Fix: make check-bag BAG=path/to/run.bag [SCENARIO=file] [OUT=dir]' >&2; exit 2; fi
	$(RUN) rosrun formation_sim check_bag '$(BAG)' $(if $(SCENARIO),--scenario '$(SCENARIO)') $(if $(OUT),--out '$(OUT)')

clean:
	rm -rf catkin_ws/build catkin_ws/devel $(VENV) .pytest_cache
