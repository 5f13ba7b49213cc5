# fdi-drake: `make run` sets up and runs the paper's study; `make test` sets up and runs
# the tests. Both create the virtual environment (.venv) when it is missing.
#
# Two kinds of targets: those that run a study (run, run-bluerov2, run-bluerov2-noisy)
# write only into results/ (gitignored), so the tree stays clean; those that re-make
# committed files (diagram, docs-*, isolability*, calibrate*, montecarlo*, baselines*,
# sweep, noisy-docs) write into diagrams/ or docs/, and `git diff` then shows what changed.
# tests/test_makefile.py checks the first kind.

PYTHON_FOR_VENV := $(shell tools/find-python)
VENV := .venv
PY := $(VENV)/bin/python
STAMP := $(VENV)/.installed

.PHONY: venv run test test-fast diagram isolability bench clean calibrate montecarlo baselines \
	sweep isolability-noisy noisy-docs calibrate-deadzone montecarlo-deadzone \
	run-bluerov2 calibrate-bluerov2 isolability-bluerov2 run-bluerov2-noisy \
	montecarlo-bluerov2-noisy baselines-bluerov2 montecarlo-bluerov2-sampled \
	docs-paper docs-bluerov2 docs-bluerov2-noisy docs real-logs-3dof calibrate-real-3dof \
	twin-isolation-real-3dof montecarlo-real-3dof real-logs-bluerov2 calibrate-real-bluerov2 \
	twin-isolation-real-bluerov2 montecarlo-real-bluerov2 workflow-other-3dof \
	mismatch-sweep-real-3dof baselines-real-3dof calibrate-remus100 leave-one-out-remus100 \
	analyze-remus100 twin-logs-remus100 isolation-remus100 remus100-twin-log-files

venv: $(STAMP)

$(STAMP): pyproject.toml
	@test -x $(PY) || $(PYTHON_FOR_VENV) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip
	$(PY) -m pip install --quiet -e '.[test]'
	@touch $(STAMP)

run: venv
	$(VENV)/bin/fdi-drake run scenarios/paper_3dof.yaml --out results/paper_3dof

# The README's figures of the paper's study (docs/*.png), from `make run`'s results.
docs-paper: run
	cp results/paper_3dof/velocity_errors.png results/paper_3dof/parameter_estimates.png \
		results/paper_3dof/isolation_flags.png docs/

# The tests on every core (pytest-xdist; worksteal: a worker that runs out takes tests
# from the other, so one long file does not leave a core idle at the end).
test: venv
	$(PY) -m pytest -q -n auto --dist worksteal

test-fast: venv
	$(PY) -m pytest -q -n auto --dist worksteal -m "not slow"

# The documentation site (mkdocs.yml: docs/ with the Material theme and the API reference
# from the docstrings) into site/ (gitignored); --strict fails on any warning: a broken
# link or anchor, a page outside the navigation, an API object that does not resolve.
docs: venv
	NO_MKDOCS_2_WARNING=1 $(VENV)/bin/mkdocs build --strict --site-dir site

# diagrams/paper_3dof.dot and .svg (named after the scenario's `name`).
diagram: venv
	$(VENV)/bin/fdi-drake diagram scenarios/paper_3dof.yaml --out diagrams

# Re-makes docs/isolability/ (the README's table); a slow test checks it is current.
isolability: venv
	$(VENV)/bin/fdi-drake isolability scenarios/paper_3dof.yaml --out docs/isolability \
		--methods exhaustive relative+gate relative exhaustive+gate

# The DVL-grade noise study (README, "Under sensor noise and currents"): each target
# re-makes one folder of docs/noisy/; slow tests check seed 1 / calibration seed 1001 of
# each against what is committed. `make calibrate` only writes the fragment: paste it
# into $(NOISY) (the other targets read the scenario as committed).
NOISY := scenarios/paper_3dof_noisy.yaml
FDI := $(VENV)/bin/fdi-drake

calibrate: venv
	$(FDI) calibrate $(NOISY) --hours 10 --false-alarms-per-hour 0.01 --out docs/noisy/calibration

montecarlo: venv
	$(FDI) montecarlo $(NOISY) --seeds 20 --estimators nsaid --fault-free \
		--methods relative+gate exhaustive --out docs/noisy/montecarlo

baselines: venv
	$(FDI) montecarlo $(NOISY) --seeds 5 --estimators nsaid rls ekf --fault-free \
		--methods relative+gate exhaustive --out docs/noisy/baselines

sweep: venv
	$(FDI) montecarlo $(NOISY) --seeds 3 --estimators nsaid --fault-free \
		--noise-levels 0 1 2 4 --methods relative+gate --out docs/noisy/noise_levels
	$(FDI) montecarlo $(NOISY) --seeds 3 --estimators nsaid --fault-free \
		--current-speeds 0 0.05 0.1 0.2 --methods relative+gate --out docs/noisy/current_speeds

# The model-mismatch sweep of issue 16 (docs/plant-mismatch.md, "Sweep") around the real
# 3-DOF vehicle: 25 rows (13 plants) of 12 healthy trial logs, as the _real scenarios
# are calibrated on, calibrate --logs, 3 seeds with and without the faults (about 2.5 h
# on 2 cores; interrupted, the same target resumes from docs/real/paper_3dof/sweep/.sweep-tasks).
mismatch-sweep-real-3dof: venv
	$(FDI) sweep $(REAL_3DOF) --calibration-seeds 12 --seeds 3 --told-lag both --workers 2 \
		--out docs/real/paper_3dof/sweep

# NS-AID with a dead zone (robust adaptation), calibrated on its own.
DEADZONE := scenarios/paper_3dof_noisy_deadzone.yaml

calibrate-deadzone: venv
	$(FDI) calibrate $(DEADZONE) --hours 10 --false-alarms-per-hour 0.01 \
		--out docs/noisy/deadzone/calibration

montecarlo-deadzone: venv
	$(FDI) montecarlo $(DEADZONE) --seeds 5 --estimators nsaid --fault-free \
		--methods relative+gate exhaustive --out docs/noisy/deadzone/montecarlo

isolability-noisy: venv
	$(FDI) isolability $(NOISY) --out docs/noisy/isolability --methods relative+gate exhaustive

noisy-docs: montecarlo baselines sweep isolability-noisy montecarlo-deadzone

bench: venv
	$(PY) benchmarks/bench_study.py
	$(PY) benchmarks/bench_isolation.py
	$(PY) benchmarks/bench_noise.py

clean:
	rm -rf $(VENV) results

# The 6-DOF BlueROV2 Heavy study (README, "The 6-DOF study"). run-bluerov2 writes
# results/bluerov2; docs-bluerov2 runs it and copies its figures and diagram to
# docs/bluerov2/ (the noisy study likewise: run-bluerov2-noisy, docs-bluerov2-noisy).
ROV := scenarios/bluerov2_heavy.yaml
ROV_NOISY := scenarios/bluerov2_heavy_noisy.yaml
ROV_SAMPLED := scenarios/bluerov2_heavy_sampled.yaml

run-bluerov2: venv
	$(FDI) run $(ROV) --out results/bluerov2

docs-bluerov2: run-bluerov2
	cp results/bluerov2/velocity_errors.png results/bluerov2/parameter_estimates.png \
		results/bluerov2/isolation_flags.png results/bluerov2/diagram.svg docs/bluerov2/

# The noisy study over evaluation seeds 1-10, with and without its faults.
montecarlo-bluerov2-noisy: venv
	$(FDI) montecarlo $(ROV_NOISY) --seeds 10 --estimators nsaid --fault-free \
		--methods relative+gate --out docs/bluerov2/noisy/montecarlo

# The noisy study as a digital vehicle (sensors.sampled): 10 evaluation seeds, ~5 min.
montecarlo-bluerov2-sampled: venv
	$(FDI) montecarlo $(ROV_SAMPLED) --seeds 10 --estimators nsaid --fault-free \
		--methods relative+gate --out docs/bluerov2/sampled/montecarlo

run-bluerov2-noisy: venv
	$(FDI) run $(ROV_NOISY) --out results/bluerov2_noisy

docs-bluerov2-noisy: run-bluerov2-noisy
	cp results/bluerov2_noisy/velocity_errors.png results/bluerov2_noisy/parameter_estimates.png \
		results/bluerov2_noisy/isolation_flags.png docs/bluerov2/noisy/

# The calibrations behind the three scenarios' detection and isolation settings (paste the
# fragments into them): noise-free, one fault-free run and `fdi-drake calibrate-isolation`'s
# runs with other faults (scenarios/cases/bluerov2_heavy_isolation.yaml; ~4 runs of 4000-6000
# s, hours of CPU); at DVL-grade noise (continuous and sampled), 5 h
# of fault-free runs of the study with its per-parameter tolerances emptied (the relative
# method's scale fit reads them: so the calibration does not depend on its own last result).
calibrate-bluerov2: venv
	$(FDI) calibrate $(ROV) --hours 1.25 --workers 1 --out docs/bluerov2/calibration
	$(FDI) calibrate-isolation $(ROV) --cases scenarios/cases/bluerov2_heavy_isolation.yaml \
		--workers 1 --out docs/bluerov2/isolation_calibration
	mkdir -p results
	$(PY) tools/without_tolerances.py $(ROV_NOISY) > results/bluerov2_heavy_noisy.yaml
	$(FDI) calibrate results/bluerov2_heavy_noisy.yaml --hours 5 \
		--out docs/bluerov2/noisy/calibration
	$(PY) tools/without_tolerances.py $(ROV_SAMPLED) > results/bluerov2_heavy_sampled.yaml
	$(FDI) calibrate results/bluerov2_heavy_sampled.yaml --hours 5 \
		--out docs/bluerov2/sampled/calibration

# Isolability of single-parameter faults at 2000 s on the study shortened to 4000 s: every
# parameter non-zero in the plant x0.5 and x1.5, every zero one offset by +-0.2 of its
# natural scale (campaign.offset_scales); 170 cases, ~17 min on 2 workers. offsets_0.5/:
# the zero ones again at +-0.5 (72 cases, ~5 min), how far the misses are the tolerances.
isolability-bluerov2: venv
	mkdir -p results
	$(PY) -c "import dataclasses, sys; from fdi_drake.config.scenario import load_scenario, \
	scenario_to_yaml; s = load_scenario('$(ROV)'); \
	sys.stdout.write(scenario_to_yaml(dataclasses.replace(s, duration=4000.0)))" \
		> results/bluerov2_isolability.yaml
	$(FDI) isolability results/bluerov2_isolability.yaml --out docs/isolability_bluerov2 \
		--factors 0.5 1.5 --offsets 0.2 -0.2 --fault-time 2000 --methods relative+gate \
		--workers 2
	$(FDI) isolability results/bluerov2_isolability.yaml \
		--out docs/isolability_bluerov2/offsets_0.5 --parameters $(ROV_ZEROS) \
		--offsets 0.5 -0.5 --fault-time 2000 --methods relative+gate --workers 2

# The parameters that are 0 in the BlueROV2's plant (the offset cases).
ROV_ZEROS = $(shell $(PY) -c "from fdi_drake.config.scenario import load_scenario; \
	s = load_scenario('$(ROV)'); \
	print(' '.join(n for n, v in zip(s.vehicle().parameter_names, s.theta_true()) if v == 0))")

# NS-AID, RLS and EKF side by side at DVL-grade noise (README, "The 6-DOF study"): for
# each estimator, its own calibration on fault-free seeds 1001.. (the fragment applied to
# results/bluerov2_baselines_<estimator>.yaml), then a Monte Carlo on seeds 1..N with and
# without the T5 fault; docs/bluerov2/baselines/metrics.md is the three side by side.
ROV_BASELINES := scenarios/bluerov2_heavy_baselines.yaml
ROV_BASELINES_DOCS := docs/bluerov2/baselines
ROV_BASELINES_SEEDS := 5
ROV_BASELINES_ESTIMATORS := nsaid rls ekf
COMPARE := $(PY) tools/estimator_comparison.py

baselines-bluerov2: venv
	for e in $(ROV_BASELINES_ESTIMATORS); do \
		$(COMPARE) scenario $(ROV_BASELINES) --method $$e \
			--out results/bluerov2_baselines_$$e.yaml && \
		$(FDI) calibrate results/bluerov2_baselines_$$e.yaml --hours 2.5 --workers 2 \
			--out $(ROV_BASELINES_DOCS)/$$e/calibration && \
		$(COMPARE) scenario $(ROV_BASELINES) --method $$e \
			--calibration $(ROV_BASELINES_DOCS)/$$e/calibration \
			--out results/bluerov2_baselines_$$e.yaml && \
		$(FDI) montecarlo results/bluerov2_baselines_$$e.yaml --seeds $(ROV_BASELINES_SEEDS) \
			--estimators $$e --fault-free --methods relative+gate --workers 2 \
			--out $(ROV_BASELINES_DOCS)/$$e || exit 1; \
	done
	$(COMPARE) table $(ROV_BASELINES_DOCS)/nsaid $(ROV_BASELINES_DOCS)/rls \
		$(ROV_BASELINES_DOCS)/ekf --out $(ROV_BASELINES_DOCS)/metrics.md

# "A real vehicle" (issue 16; docs/plant-mismatch.md): each study on a plant with a 0.15 s
# thruster lag, 0.8 reverse thrust and a 0.2 m/s gusty current, the FDI with asymmetric
# thrust, the water track, the scale held, and told a lag.
# real-logs-X: the vehicle's healthy trial logs (fault-free runs of calibration seeds,
# exported as the CSV a vehicle writes; results/ only). calibrate-real-X: from those logs
# alone, the 3-DOF's thruster lag (fdi-drake identify-lag on the first log: lag.yaml, to
# paste into the scenario's actuator:), then the calibration (fdi-drake calibrate --logs
# on the scenario with that lag and its per-parameter tolerances emptied, as for the other
# calibrations; the arm time chosen from the logs, --arm-time auto): paste the fragment
# (nominal, detection with arm_time, isolation) into the scenario.
# montecarlo-real-X: evaluation seeds 1..REAL_MC_SEEDS, with and without the study's
# faults. The 3-DOF calibrates on 12 logs (10 h armed): on 4 (3.3 h) its nominal-error
# threshold was crossed on 2 of 3 fault-free evaluation hours (docs/plant-mismatch.md).
REAL_3DOF := scenarios/paper_3dof_real.yaml
REAL_ROV := scenarios/bluerov2_heavy_real.yaml
REAL_3DOF_SEEDS := 1001 1002 1003 1004 1005 1006 1007 1008 1009 1010 1011 1012
REAL_ROV_SEEDS := 1001 1002 1003 1004
REAL_MC_SEEDS := 20
REAL_3DOF_LAGS := 0.10 0.14 0.18 0.22
REAL_ROV_LAGS := 0.10 0.14 0.18 0.22
# s: fault-free runs of 20 x (4500 - 900) s = 20 armed hours (the 3-DOF arms at 900 s)
REAL_3DOF_FREE := 4500

define real_logs
	mkdir -p results/real/$(2)
	for s in $(3); do \
		$(FDI) run $(1) --seed $$s --without-faults --quiet \
			--out results/real/$(2)/healthy_$$s && \
		$(FDI) export results/real/$(2)/healthy_$$s/logs.npz --scenario $(1) \
			--out results/real/$(2)/healthy_$$s.csv || exit 1; \
	done
endef

# $(4): fragments merged into the scenario before it is calibrated (the identified lag).
define real_calibration
	$(PY) tools/without_tolerances.py $(1) $(4) > results/real/$(2)/untuned.yaml
	$(FDI) calibrate results/real/$(2)/untuned.yaml --workers 2 --arm-time auto \
		--logs $(foreach s,$(3),results/real/$(2)/healthy_$(s).csv) \
		--out docs/real/$(2)/calibration
endef

real-logs-3dof: venv
	$(call real_logs,$(REAL_3DOF),paper_3dof,$(REAL_3DOF_SEEDS))

calibrate-real-3dof: real-logs-3dof
	mkdir -p docs/real/paper_3dof
	$(FDI) identify-lag $(REAL_3DOF) --quiet --lags $(REAL_3DOF_LAGS) \
		--logs results/real/paper_3dof/healthy_$(firstword $(REAL_3DOF_SEEDS)).csv \
		--fragment docs/real/paper_3dof/lag.yaml
	$(call real_calibration,$(REAL_3DOF),paper_3dof,$(REAL_3DOF_SEEDS),docs/real/paper_3dof/lag.yaml)

# On the scenario with its healthy logs' tolerances (their fragment merged): on the pasted
# scenario each held-out run's fragment would be raised to this very fragment's, and the
# held-out check would hold nothing out (measured: settle time 0 instead of 500 s)
twin-isolation-real-3dof: venv
	mkdir -p results/real/paper_3dof
	$(FDI) merge $(REAL_3DOF) docs/real/paper_3dof/calibration/calibration.yaml \
		--out results/real/paper_3dof/healthy.yaml
	$(FDI) calibrate-isolation results/real/paper_3dof/healthy.yaml --twin --workers 2 \
		--out docs/real/paper_3dof/twin_isolation

montecarlo-real-3dof: venv
	$(FDI) montecarlo $(REAL_3DOF) --seeds $(REAL_MC_SEEDS) --estimators nsaid --fault-free \
		--fault-free-duration $(REAL_3DOF_FREE) --methods relative+gate --workers 2 \
		--out docs/real/paper_3dof/montecarlo

# RLS and EKF on the real 3-DOF beside NS-AID (montecarlo-real-3dof): each estimator
# calibrated from the same 12 healthy logs (calibrate --logs replays it on them; the same
# untuned scenario and identified lag), then the same evaluation seeds; one table.
REAL_3DOF_BASELINES := docs/real/paper_3dof/baselines

baselines-real-3dof: real-logs-3dof
	$(PY) tools/without_tolerances.py $(REAL_3DOF) docs/real/paper_3dof/lag.yaml \
		> results/real/paper_3dof/untuned.yaml
	for e in rls ekf; do \
		$(COMPARE) scenario results/real/paper_3dof/untuned.yaml --method $$e \
			--out results/real/paper_3dof/untuned_$$e.yaml && \
		$(FDI) calibrate results/real/paper_3dof/untuned_$$e.yaml --workers 2 --arm-time auto \
			--logs $(foreach s,$(REAL_3DOF_SEEDS),results/real/paper_3dof/healthy_$(s).csv) \
			--out $(REAL_3DOF_BASELINES)/$$e/calibration && \
		$(FDI) merge results/real/paper_3dof/untuned_$$e.yaml \
			$(REAL_3DOF_BASELINES)/$$e/calibration/calibration.yaml \
			--out results/real/paper_3dof/calibrated_$$e.yaml && \
		$(FDI) montecarlo results/real/paper_3dof/calibrated_$$e.yaml --seeds $(REAL_MC_SEEDS) \
			--estimators $$e --fault-free --fault-free-duration $(REAL_3DOF_FREE) \
			--methods relative+gate --workers 2 --out $(REAL_3DOF_BASELINES)/$$e || exit 1; \
	done
	$(COMPARE) table docs/real/paper_3dof/montecarlo $(REAL_3DOF_BASELINES)/rls \
		$(REAL_3DOF_BASELINES)/ekf --out $(REAL_3DOF_BASELINES)/metrics.md

# A user's workflow on a mismatch nobody tuned for (docs/plant-mismatch.md): the real
# 3-DOF's FDI on another plant (scenarios/paper_3dof_other.yaml), every documented step
# from 12 healthy trial logs to the merged scenario (results/real/other_3dof/final.yaml),
# then the Monte Carlo on evaluation seeds, into docs/real/other_3dof.
OTHER_3DOF := scenarios/paper_3dof_other.yaml
OTHER_DIR := results/real/other_3dof
OTHER_LAGS := 0.20 0.25 0.30 0.35
# s: fault-free runs long enough for 20 armed hours should the logs arm later than 900 s
OTHER_FREE := 5000

workflow-other-3dof: venv
	$(call real_logs,$(OTHER_3DOF),other_3dof,$(REAL_3DOF_SEEDS))
	mkdir -p docs/real/other_3dof
	$(FDI) identify-lag $(OTHER_3DOF) --quiet --lags $(OTHER_LAGS) \
		--logs $(OTHER_DIR)/healthy_$(firstword $(REAL_3DOF_SEEDS)).csv \
		--fragment docs/real/other_3dof/lag.yaml
	$(call real_calibration,$(OTHER_3DOF),other_3dof,$(REAL_3DOF_SEEDS),docs/real/other_3dof/lag.yaml)
	$(FDI) merge $(OTHER_DIR)/untuned.yaml docs/real/other_3dof/calibration/calibration.yaml \
		--out $(OTHER_DIR)/calibrated.yaml
	$(FDI) calibrate-isolation $(OTHER_DIR)/calibrated.yaml --twin --workers 2 --quiet \
		--out docs/real/other_3dof/twin_isolation
	$(FDI) merge $(OTHER_DIR)/calibrated.yaml docs/real/other_3dof/twin_isolation/calibration.yaml \
		--out $(OTHER_DIR)/final.yaml
	$(FDI) montecarlo $(OTHER_DIR)/final.yaml --seeds $(REAL_MC_SEEDS) --estimators nsaid \
		--fault-free --fault-free-duration $(OTHER_FREE) --methods relative+gate \
		--workers 2 --out docs/real/other_3dof/montecarlo

real-logs-bluerov2: venv
	$(call real_logs,$(REAL_ROV),bluerov2,$(REAL_ROV_SEEDS))

calibrate-real-bluerov2: real-logs-bluerov2
	mkdir -p docs/real/bluerov2
	$(FDI) identify-lag $(REAL_ROV) --quiet --lags $(REAL_ROV_LAGS) \
		--logs results/real/bluerov2/healthy_$(firstword $(REAL_ROV_SEEDS)).csv \
		--fragment docs/real/bluerov2/lag.yaml
	$(call real_calibration,$(REAL_ROV),bluerov2,$(REAL_ROV_SEEDS),docs/real/bluerov2/lag.yaml)

twin-isolation-real-bluerov2: venv
	mkdir -p results/real/bluerov2
	$(FDI) merge $(REAL_ROV) docs/real/bluerov2/calibration/calibration.yaml \
		--out results/real/bluerov2/healthy.yaml
	$(FDI) calibrate-isolation results/real/bluerov2/healthy.yaml --twin --workers 2 \
		--cases scenarios/cases/bluerov2_heavy_isolation.yaml \
		--out docs/real/bluerov2/twin_isolation

montecarlo-real-bluerov2: venv
	$(FDI) montecarlo $(REAL_ROV) --seeds $(REAL_MC_SEEDS) --estimators nsaid --fault-free \
		--methods relative+gate --workers 2 --out docs/real/bluerov2/montecarlo

# The REMUS 100 from the shared logs (issue 17): thresholds, scales, tolerances and the
# healthy nominal from its three healthy logs (the fragment is pasted into the scenario)
REMUS := scenarios/remus100.yaml
REMUS_LOGS := ../shared/logs/remus100

calibrate-remus100: venv
	mkdir -p results/remus100
	$(PY) tools/without_tolerances.py $(REMUS) > results/remus100/untuned.yaml
	$(FDI) calibrate results/remus100/untuned.yaml --workers 2 --arm-time auto \
		--logs $(foreach n,1 2 3,$(REMUS_LOGS)/healthy_$(n).csv.gz) \
		--out docs/remus100/calibration

REMUS_FAULT_LOGS := stern_0.5_at_3600 flood_5N_at_3600

# The twin's logs (tools/remus100_twin_logs.py), written when missing: the isolation's
# logs with known faults
REMUS_TWIN_CASES := scenarios/cases/remus100_twin_logs.yaml
REMUS_TWINS := healthy_0.5_at_90 rudder_0.5 propeller_0.7 stern_0.5 flood_5N fouled_hull
REMUS_TWIN_DIR := results/remus100/twin_logs
REMUS_TWIN_LOGS := $(foreach log,$(REMUS_TWINS),$(REMUS_TWIN_DIR)/$(log).csv.gz)

remus100-twin-log-files: venv
	$(foreach log,$(REMUS_TWIN_LOGS),test -f $(log) &&) true || \
		$(PY) tools/remus100_twin_logs.py $(REMUS_TWIN_CASES) --out $(REMUS_TWIN_DIR)

# $(1): a scenario whose rel_tols are its healthy logs'; $(2): its healthy logs; $(3): the
# output folder. The tolerances from the healthy logs and the twin's with known faults
# (scenarios/cases/remus100_isolation_logs.yaml), no tighter than $(1)'s, held-out reports
# judged by component; the settle time 0 given: the twin's propeller and fouled-hull logs
# teach each other's tolerances (drag against thrust), so no held-out choice passes
define remus_isolation
	$(FDI) calibrate-isolation $(1) --cases scenarios/cases/remus100_isolation_logs.yaml \
		--logs $(2) $(REMUS_TWIN_LOGS) --settle-time 0 --judge components --workers 2 \
		--quiet --out $(3)
endef

# The isolation tolerances of scenarios/remus100.yaml (docs/remus100/isolation, pasted),
# made on the scenario with its healthy logs' tolerances (calibrate-remus100's fragment):
# on one that holds this fragment already, each held-out run would be widened to it
isolation-remus100: remus100-twin-log-files
	mkdir -p results/remus100
	$(FDI) merge $(REMUS) docs/remus100/calibration/calibration.yaml \
		--out results/remus100/healthy.yaml
	$(call remus_isolation,results/remus100/healthy.yaml,\
		$(foreach n,1 2 3,$(REMUS_LOGS)/healthy_$(n).csv.gz),docs/remus100/isolation)

# $(1): the healthy log held out; $(2) $(3): the two calibrated on
define remus_leave_out
	mkdir -p results/remus100/leave_out_$(1)
	$(FDI) calibrate results/remus100/untuned.yaml --workers 2 --arm-time auto --quiet \
		--logs $(REMUS_LOGS)/healthy_$(2).csv.gz $(REMUS_LOGS)/healthy_$(3).csv.gz \
		--out results/remus100/leave_out_$(1)/calibration
	$(FDI) merge $(REMUS) results/remus100/leave_out_$(1)/calibration/calibration.yaml \
		--out results/remus100/leave_out_$(1)/healthy.yaml
	$(call remus_isolation,results/remus100/leave_out_$(1)/healthy.yaml,\
		$(REMUS_LOGS)/healthy_$(2).csv.gz $(REMUS_LOGS)/healthy_$(3).csv.gz,\
		results/remus100/leave_out_$(1)/isolation)
	$(FDI) merge results/remus100/leave_out_$(1)/healthy.yaml \
		results/remus100/leave_out_$(1)/isolation/calibration.yaml \
		--out results/remus100/leave_out_$(1)/scenario.yaml
	$(foreach log,healthy_$(1) $(REMUS_FAULT_LOGS),$(FDI) analyze $(REMUS_LOGS)/$(log).csv.gz \
		--scenario results/remus100/leave_out_$(1)/scenario.yaml --quiet \
		--out results/remus100/leave_out_$(1)/$(log) &&) true
endef

# Calibrated on two healthy logs (and the twin's), the third and the fault logs analysed
# (all three ways round); the table in docs/remus100/leave_one_out.md
# (docs/studies/remus100.md)
leave-one-out-remus100: remus100-twin-log-files
	mkdir -p results/remus100
	$(PY) tools/without_tolerances.py $(REMUS) > results/remus100/untuned.yaml
	$(call remus_leave_out,1,2,3)
	$(call remus_leave_out,2,1,3)
	$(call remus_leave_out,3,1,2)
	$(PY) tools/summarize_analyses.py --fault-time 3600 --title "REMUS 100: leave one out" \
		$(foreach n,1 2 3,$(foreach log,healthy_$(n) $(REMUS_FAULT_LOGS),results/remus100/leave_out_$(n)/$(log))) \
		> docs/remus100/leave_one_out.md

# Both fault logs through the committed (calibrated) scenario: the estimates in
# results/remus100/<log>/logs.npz; the table (docs/remus100/fault_logs.md) and each log's
# estimates and velocity errors (docs/remus100/<log>/) for docs/studies/remus100.md
analyze-remus100: venv
	mkdir -p results/remus100
	$(foreach log,$(REMUS_FAULT_LOGS),$(FDI) analyze $(REMUS_LOGS)/$(log).csv.gz \
		--scenario $(REMUS) --quiet --out results/remus100/$(log) &&) true
	$(PY) tools/summarize_analyses.py --fault-time 3600 --title "REMUS 100: the fault logs" \
		$(foreach log,$(REMUS_FAULT_LOGS),results/remus100/$(log)) > docs/remus100/fault_logs.md
	$(foreach log,$(REMUS_FAULT_LOGS),mkdir -p docs/remus100/$(log) && \
		cp results/remus100/$(log)/parameter_estimates.png results/remus100/$(log)/velocity_errors.png \
		docs/remus100/$(log)/ &&) true

# Logs of the shared logs' format from the model's own plant under its autopilot, with
# faults and currents the shared logs do not have (scenarios/cases/remus100_twin_logs.yaml),
# each through the scenario: the table in docs/remus100/twin_logs.md
twin-logs-remus100: venv
	$(PY) tools/remus100_twin_logs.py $(REMUS_TWIN_CASES) --out results/remus100/twin_logs
	$(foreach log,$(REMUS_TWINS),$(FDI) analyze results/remus100/twin_logs/$(log).csv.gz \
		--scenario $(REMUS) --quiet --out results/remus100/twin_logs/$(log) &&) true
	$(PY) tools/summarize_analyses.py --fault-time 3600 \
		--title "REMUS 100: logs of the twin under its autopilot" \
		$(foreach log,$(REMUS_TWINS),results/remus100/twin_logs/$(log)) > docs/remus100/twin_logs.md
