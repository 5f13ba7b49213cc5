"""Isolation tolerances and settle time of the BlueROV2 study from calibration runs with
OTHER faults than the study's (scenarios/bluerov2_heavy.yaml: T5 at half thrust, then a
payload).

    python tools/calibrate_bluerov2_isolation.py [--out docs/bluerov2/isolation_calibration]

Why: tolerances from a fault-free run only (`fdi-drake calibrate`) follow the converged
estimate, but after a thruster fault the estimate re-converges for ~2000 s and, while it
does, the columns of the thrusters driven alike (the vertical ones share their large slow
sinusoid) move too: a parameter that did not change then leaves a tolerance fitted to the
fault-free spread. The calibration runs: the study without faults, and the study's inputs
and gains with T6, T7, T8 each at half thrust (2000 s), the T6 run adding a payload
unlike the study's (mass +10 %, drag +50 %, at 4000 s). The study's own faults are never
run here.

A tolerance is 1.5 x (fdi_drake.fdi.isolation_calibration's margin) the largest deviation
of the parameter, while it had not changed, from the scaled nominal, over the evaluations
after arming where the settling gate is open (the only ones that report): the detector
quiet for max(gate_window, settle_time) s and the direction rate under gate_rate_tol.
Two choices shape them, both made on these runs alone:

* **Thruster symmetry.** The four horizontal and the four vertical thrusters are placed
  symmetrically, so a fault in one couples into the others' columns alike, but the runs
  fault only three of the eight: the entries of A in one row and one thruster group (and
  both zero or both non-zero in the nominal) share one tolerance, the largest of theirs.
* **Settle time.** Right after a fault, unchanged parameters drift with the re-converging
  ones at direction rates the gate passes; waiting longer before reporting lets the
  tolerances be tighter. The settle time is the smallest of SETTLE_TIMES for which, with
  each faulted run held out in turn and the tolerances calibrated on the other runs, no
  report of the held-out run names a parameter that had not changed.

Prints the YAML fragment (isolation: settle_time, rel_tols, zero_floors) and writes it with
the numbers (the held-out table, each case's largest deviations) to --out.
"""

import argparse
import dataclasses
import json
import math
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from fdi_drake.app.run import simulate  # noqa: E402
from fdi_drake.config.scenario import Fault, load_scenario  # noqa: E402
from fdi_drake.fdi.isolation import relative_scale  # noqa: E402
from fdi_drake.fdi.isolation_calibration import DEFAULT_MARGIN, _round_up  # noqa: E402
from fdi_drake.fdi.detection import last_unsettled_time  # noqa: E402
from fdi_drake.fdi.isolation_report import (averaged_estimates, evaluation_inputs,  # noqa: E402
                                            gate_samples, replay, thin_for_replay,
                                            tolerances)
from fdi_drake.fdi.metrics import changed_parameters  # noqa: E402
from fdi_drake.fdi.settling import direction_rate, quiet_long_enough  # noqa: E402


def half_thrust(j, time):
    return Fault(time=time, scale={f"a{i}{j}": 0.5 for i in range(1, 7)})


def payload(time, mass, drag):
    scale = {f"m{i}{i}": mass for i in range(1, 7)}
    scale.update({f"{d}{i}": drag for d in ("dl", "dq") for i in range(1, 7)})
    return Fault(time=time, scale=scale)


def calibration_cases(study):
    return {
        "fault-free": dataclasses.replace(study, faults=[]),
        "T6 half, payload +10 % / +50 %": dataclasses.replace(
            study, faults=[half_thrust(6, 2000.0), payload(4000.0, 1.1, 1.5)]),
        "T7 half": dataclasses.replace(study, faults=[half_thrust(7, 2000.0)],
                                       duration=4000.0),
        "T8 half": dataclasses.replace(study, faults=[half_thrust(8, 2000.0)],
                                       duration=4000.0),
    }


SETTLE_TIMES = tuple(float(t) for t in range(0, 1001, 100))  # s, the candidates


def evaluation_deviations(scenario, logs):
    """Per isolator evaluation after arming with a known nominal: (t, the gate's direction
    rate, the time since the detector was last unsettled, the deviations of every parameter
    from the scaled nominal: NaN where it had changed by then) as arrays (the relative
    method's measure, as in fdi_drake.fdi.isolation_calibration.estimate_spread)."""
    settings = scenario.isolation
    index = scenario.vehicle().index
    names = scenario.vehicle().parameter_names
    rel_tol, zero_floor = tolerances(settings, index)
    times, rates, quiet, rows = [], [], [], []
    for j, (t, theta_hat, nominal, history, detection) in enumerate(
            evaluation_inputs(settings, logs)):
        if t < scenario.detection.arm_time or np.isnan(nominal[0]):
            continue
        estimate, before = averaged_estimates(settings, theta_hat, history)
        if before is None or j - gate_samples(settings) < 0:
            continue
        s = relative_scale(nominal, estimate, rel_tol, zero_floor)
        a = np.abs(nominal)
        nonzero = a > 1e-12 * a.max()
        scale = np.where(nonzero, abs(s) * a, abs(s) * np.median(a[nonzero]))
        row = np.abs(estimate - np.where(nonzero, s * nominal, 0.0)) / scale
        for name in changed_parameters(scenario, t):
            row[names.index(name)] = np.nan
        times.append(t)
        rates.append(direction_rate(estimate, before, settings.gate_window))
        quiet.append(t - last_unsettled_time(detection))
        rows.append(row)
    n = scenario.vehicle().num_parameters
    return np.array(times), np.array(rates), np.array(quiet), np.reshape(rows, (-1, n))


def unchanged_deviations(scenario, logs):
    """(evaluations, n) deviations of the evaluations after arming that pass the gate's
    direction test (the detector's quiet time not asked: tools/tune_bluerov2_baselines.py
    compares every estimator by this)."""
    _, rates, _, rows = evaluation_deviations(scenario, logs)
    return rows[rates <= scenario.isolation.gate_rate_tol]


def gate_open(settings, rates, quiet, settle_time):
    """Which evaluations the settling gate lets report, with `settle_time`."""
    return (quiet_long_enough(quiet, settings.gate_window, settle_time)
            & (rates < settings.gate_rate_tol))


def thruster_classes(names, nominal):
    """Index groups of A's entries sharing a tolerance: one row, one thruster group (T1-T4
    horizontal, T5-T8 vertical), all zero or all non-zero in the nominal."""
    groups = {}
    for i, name in enumerate(names):
        if name[0] == "a" and len(name) == 3 and name[1:].isdigit():
            key = (name[1], int(name[2]) > 4, nominal[i] == 0.0)
            groups.setdefault(key, []).append(i)
    return list(groups.values())


def calibrated_fragment(study, tables, settle_time, labels=None, pooled=True):
    """isolation: settle_time, rel_tols, zero_floors from the cases `labels` (all: None) of
    `tables` ({label: evaluation_deviations}), and the largest deviation per case.
    `pooled`: a thruster class shares its largest tolerance (False: per parameter)."""
    names = study.vehicle().parameter_names
    per_case = {}
    for label, (_, rates, quiet, rows) in tables.items():
        if labels is None or label in labels:
            open_ = gate_open(study.isolation, rates, quiet, settle_time)
            per_case[label] = np.nanmax(rows[open_], axis=0)
    spread = np.nanmax(np.array(list(per_case.values())), axis=0)
    for group in thruster_classes(names, study.theta_nominal()) if pooled else []:
        spread[group] = spread[group].max()
    zero = study.theta_nominal() == 0.0
    tol = {name: max(0.01, _round_up(DEFAULT_MARGIN * spread[i])) for i, name in enumerate(names)}
    fragment = {"settle_time": settle_time,
                "rel_tols": {n: tol[n] for i, n in enumerate(names) if not zero[i]},
                "zero_floors": {n: tol[n] for i, n in enumerate(names) if zero[i]}}
    return fragment, per_case


def held_out_reports(study, case, logs, fragment):
    """(wrong, decided, mean fraction of the changed parameters named) over the decided
    reports after arming of the run `logs` of `case`, isolated with `fragment`'s settings."""
    settings = dataclasses.replace(study.isolation, **fragment)
    names = study.vehicle().parameter_names
    wrong, decided, named = 0, 0, []
    for t, result in replay(settings, logs, study.vehicle().index):
        if t < study.detection.arm_time or result.k is None:
            continue
        decided += 1
        flagged = {names[i] for i in result.faulty} if result.k > 0 else set()
        changed = set(changed_parameters(case, t))
        if flagged - changed:
            wrong += 1
        elif changed:
            named.append(len(flagged & changed) / len(changed))
    return wrong, decided, float(np.mean(named)) if named else math.nan


def choose_settle_time(study, cases, logs, tables, pooled=True):
    """The smallest of SETTLE_TIMES with no wrong report in any held-out faulted run, and
    the table of every candidate's held-out results."""
    table, chosen = {}, None
    faulted = [label for label, case in cases.items() if case.faults]
    for settle_time in SETTLE_TIMES:
        rows = {}
        for held in faulted:
            fragment, _ = calibrated_fragment(study, tables, settle_time,
                                              [label for label in cases if label != held],
                                              pooled)
            rows[held] = held_out_reports(study, cases[held], logs[held], fragment)
        table[settle_time] = rows
        print(f"settle_time {settle_time:4.0f} s: " + "; ".join(
            f"{held}: {w} wrong of {d}, {f:.2f} named" for held, (w, d, f) in rows.items()),
            file=sys.stderr)
        if chosen is None and all(w == 0 for w, _, _ in rows.values()):
            chosen = settle_time
    if chosen is None:
        raise SystemExit("no settle time in SETTLE_TIMES gives held-out runs without a "
                         "wrong report")
    return chosen, table


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scenario", default=str(ROOT / "scenarios" / "bluerov2_heavy.yaml"))
    parser.add_argument("--out", default=str(ROOT / "docs" / "bluerov2" / "isolation_calibration"))
    parser.add_argument("--per-parameter", action="store_true",
                        help="print the held-out table without the thruster classes (no "
                             "fragment: none of the settle times passes)")
    args = parser.parse_args()
    # Without the study's own per-parameter tolerances (the relative method's scale fit
    # weights by them), so the result does not depend on the last calibration's.
    study = load_scenario(args.scenario)
    study = dataclasses.replace(study, isolation=dataclasses.replace(
        study.isolation, rel_tols={}, zero_floors={}))
    names = study.vehicle().parameter_names
    cases = calibration_cases(study)
    logs, tables = {}, {}
    for label, scenario in cases.items():
        result = simulate(scenario)
        if result.error:
            raise SystemExit(f"{label}: {result.error}")
        logs[label] = thin_for_replay(result.logs)
        tables[label] = evaluation_deviations(scenario, result.logs)
        print(f"{label}: {len(tables[label][0])} evaluations, wall "
              f"{result.summary['wall_time_s']:.1f} s", file=sys.stderr)
    if args.per_parameter:
        try:
            choose_settle_time(study, cases, logs, tables, pooled=False)
        except SystemExit as none_passes:
            print(none_passes, file=sys.stderr)
        return
    settle_time, held_out = choose_settle_time(study, cases, logs, tables)
    fragment, per_case = calibrated_fragment(study, tables, settle_time)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    (out / "isolation_tolerances.json").write_text(json.dumps({
        "margin": DEFAULT_MARGIN, "tolerances": fragment,
        "held_out": {f"{t:.0f}": {held: {"wrong": w, "decided": d, "named": round(f, 3)}
                                  for held, (w, d, f) in rows.items()}
                     for t, rows in held_out.items()},
        "largest_deviation_per_case": {k: dict(zip(names, np.round(v, 4).tolist()))
                                       for k, v in per_case.items()}}, indent=1))
    print(json.dumps(fragment))


if __name__ == "__main__":
    main()
