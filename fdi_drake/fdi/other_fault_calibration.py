"""Isolation tolerances and settle time from calibration runs with OTHER faults.

Tolerances from fault-free runs (:mod:`fdi_drake.fdi.isolation_calibration`) follow the
converged estimate. After a fault the estimate re-converges for a long time (~2000 s on
the BlueROV2) and, while it does, parameters that did not change move too (the columns
of thrusters driven alike): a tolerance fitted to the fault-free spread then names them.
Runs of the scenario with faults other than its own show how far an unchanged parameter
moves, and this module turns them into the ``isolation:`` fields settle_time, rel_tols
and zero_floors (``fdi-drake calibrate-isolation`` runs them: ``app.calibrate_isolation``).

A tolerance is ``DEFAULT_MARGIN`` x the largest deviation of the parameter from the
scaled nominal (the relative method's measure), over the evaluations after arming where
the settling gate is open (the only ones that report) and the parameter had not changed
in that run. Two choices shape them, both made on the calibration runs alone:

* **Thruster symmetry.** Thrusters placed symmetrically couple into each other's columns
  alike, but the runs fault only some of them. Thruster components (``thruster_classes``:
  the components made of actuator-block entries) whose nominal columns are equal up to
  sign entry by entry form a class; within a class the entries at one position of the
  column (one row of A) with the same zero or non-zero nominal share one tolerance, the
  largest of theirs (``pooled_groups``).
* **Settle time.** Right after a fault, unchanged parameters drift with the
  re-converging ones at direction rates the gate passes; waiting longer before reporting
  lets the tolerances be tighter. The settle time is the smallest candidate for which,
  with each faulted run held out in turn and the tolerances calibrated on the others, no
  report of the held-out run names a parameter that had not changed, and it has decided
  reports (``choose_settle_time``).

Plain numpy on logged signals (``RunResult.logs`` or ``thin_for_replay`` of them) and
scenario objects; no Drake.
"""

import dataclasses
import math
from typing import NamedTuple

import numpy as np

from .detection import last_unsettled_time
from .components import changed_components
from .isolation import relative_scales
from .isolation_calibration import DEFAULT_MARGIN, _round_up
from .isolation_report import (averaged_estimates, evaluation_inputs, gate_samples, replay,
                               replay_with_components, scale_blocks, tolerances)
from .metrics import changed_parameters
from .settling import direction_rate, quiet_long_enough

__all__ = ["ACTUATOR_BLOCK", "DEFAULT_SETTLE_TIMES", "MIN_TOLERANCE", "SYMMETRY_RTOL",
           "EvaluationTable", "HeldOut", "choose_settle_time", "evaluation_deviations",
           "gate_open", "held_out_reports", "pooled_groups", "thruster_classes",
           "thruster_components", "tolerance_fragment", "unchanged_deviations"]

#: Settle-time candidates, s.
DEFAULT_SETTLE_TIMES = tuple(float(t) for t in range(0, 1001, 100))
#: The block of the actuator matrix (as ``models.asymmetric`` assumes).
ACTUATOR_BLOCK = "a"
#: Two nominal columns are symmetric when their entries' magnitudes agree within this
#: fraction of the columns' largest entry (rounding in a written nominal).
SYMMETRY_RTOL = 1e-3
#: No tolerance below this (as ``calibrate_isolation``'s min_rel_tol, min_zero_floor).
MIN_TOLERANCE = 0.01


class EvaluationTable(NamedTuple):
    """Per isolator evaluation after arming with a known nominal: its time, the gate's
    direction rate, the time since the detector was last unsettled, and (evaluations, n)
    deviations of every parameter from the scaled nominal, NaN where it had changed."""

    times: np.ndarray
    rates: np.ndarray
    quiet: np.ndarray
    deviations: np.ndarray


class HeldOut(NamedTuple):
    """A held-out run's decided reports after arming, isolated with tolerances it was not
    calibrated on: how many named a parameter that had not changed (`wrong`), of
    `decided`, and the mean fraction of the changed parameters the others named."""

    wrong: int
    decided: int
    named: float


def evaluation_deviations(scenario, logs) -> EvaluationTable:
    """The :class:`EvaluationTable` of a run of `scenario` (its faults tell which
    parameters had changed at each evaluation): the relative method's measure, as
    ``isolation_calibration.estimate_spread`` computes it, with the scenario's settings."""
    settings = scenario.isolation
    model = scenario.vehicle()
    names = model.parameter_names
    rel_tol, zero_floor = tolerances(settings, model.index)
    blocks = scale_blocks(settings, model)
    times, rates, quiet, rows = [], [], [], []
    for j, (t, theta_hat, nominal, history, detection) in enumerate(
            evaluation_inputs(settings, logs)):
        if t < scenario.detection.arm_time or np.isnan(nominal[0]):
            continue
        estimate, before = averaged_estimates(settings, theta_hat, history)
        if before is None or j - gate_samples(settings) < 0:
            continue
        s = relative_scales(nominal, estimate, rel_tol, zero_floor, blocks)
        a = np.abs(nominal)
        nonzero = a > 1e-12 * a.max()                # as the relative method decides
        scale = np.where(nonzero, np.abs(s) * a, np.abs(s) * np.median(a[nonzero]))
        row = np.abs(estimate - np.where(nonzero, s * nominal, 0.0)) / scale
        for name in changed_parameters(scenario, t):
            row[names.index(name)] = np.nan
        times.append(t)
        rates.append(direction_rate(estimate, before, settings.gate_window))
        quiet.append(t - last_unsettled_time(detection))
        rows.append(row)
    return EvaluationTable(np.array(times, float), np.array(rates, float),
                           np.array(quiet, float), np.reshape(rows, (-1, len(names))))


def unchanged_deviations(scenario, logs) -> np.ndarray:
    """(evaluations, n) deviations of the evaluations after arming that pass the gate's
    direction test (the detector's quiet time not asked)."""
    table = evaluation_deviations(scenario, logs)
    return table.deviations[table.rates <= scenario.isolation.gate_rate_tol]


def gate_open(settings, rates, quiet, settle_time) -> np.ndarray:
    """Which evaluations the settling gate lets report with `settle_time`: the detector
    quiet for max(gate_window, settle_time) s and the direction rate under gate_rate_tol."""
    return (quiet_long_enough(np.asarray(quiet), settings.gate_window, settle_time)
            & (np.asarray(rates) < settings.gate_rate_tol))


def thruster_components(model, actuator_block=ACTUATOR_BLOCK) -> dict:
    """{component name: indices of its parameters, in the component's order} for the
    components of `model` made only of entries of its actuator block (its thrusters:
    one column of A each, with a reverse column on asymmetric actuators); empty
    without the block."""
    if actuator_block not in {b.name for b in model.blocks}:
        return {}
    block, index = model.block(actuator_block).slice, model.index
    return {name: [index[p] for p in parameters]
            for name, parameters in model.component_list
            if all(block.start <= index[p] < block.stop for p in parameters)}


def thruster_classes(model, nominal, rtol=SYMMETRY_RTOL) -> list[list[str]]:
    """The thruster components of `model` in classes of symmetric ones: their `nominal`
    columns of equal length with |entries| equal position by position, within `rtol` of
    the two columns' largest |entry|. Each class in the model's component order, each
    component in one class (alone when no other matches it)."""
    nominal = np.abs(np.asarray(nominal, dtype=float))
    classes = []  # [(representative column, [names])]
    for name, indices in thruster_components(model).items():
        column = nominal[indices]
        for representative, members in classes:
            if len(representative) == len(column):
                size = max(representative.max(initial=0.0), column.max(initial=0.0))
                if np.all(np.abs(representative - column) <= rtol * size):
                    members.append(name)
                    break
        else:
            classes.append((column, [name]))
    return [members for _, members in classes]


def pooled_groups(model, nominal, rtol=SYMMETRY_RTOL) -> list[list[int]]:
    """Index groups of parameters sharing a tolerance: per class of symmetric thrusters
    (`thruster_classes`) of two or more, the entries at one position of their columns
    whose nominals are all zero, and those all non-zero."""
    nominal = np.asarray(nominal, dtype=float)
    columns = thruster_components(model)
    groups = []
    for members in thruster_classes(model, nominal, rtol):
        if len(members) < 2:
            continue
        for position in range(len(columns[members[0]])):
            entries = [columns[name][position] for name in members]
            for zero in (True, False):
                group = [i for i in entries if (nominal[i] == 0.0) == zero]
                if len(group) > 1:
                    groups.append(group)
    return groups


def _largest(rows, n):
    """Per column the largest non-NaN value of `rows` (NaN where there is none)."""
    return np.fmax.reduce(np.reshape(rows, (-1, n)), axis=0, initial=np.nan)


def tolerance_fragment(scenario, tables, settle_time, labels=None, pooled=True,
                       margin=DEFAULT_MARGIN):
    """``{settle_time, rel_tols, zero_floors}`` from the runs `labels` (None: all) of
    `tables` ({label: EvaluationTable}), and per run the largest gate-open deviation of
    each parameter while unchanged (NaN: none). `pooled`: the `pooled_groups` share
    their largest tolerance (False: per parameter). Raises ValueError naming the
    parameters no run saw unchanged with the gate open."""
    model = scenario.vehicle()
    names, nominal = model.parameter_names, scenario.theta_nominal()
    per_case = {}
    for label, table in tables.items():
        if labels is None or label in labels:
            open_ = gate_open(scenario.isolation, table.rates, table.quiet, settle_time)
            per_case[label] = _largest(table.deviations[open_], len(names))
    spread = _largest(list(per_case.values()), len(names))
    unseen = [names[i] for i in np.flatnonzero(np.isnan(spread))]
    if unseen:
        raise ValueError(f"no evaluation with the gate open (settle_time {settle_time:g} s) "
                         f"while unchanged, in any of the runs {', '.join(per_case)}, for "
                         f"{', '.join(unseen[:5])}" + (" ..." if len(unseen) > 5 else "")
                         + ": runs too short, or the gate never opens")
    for group in pooled_groups(model, nominal) if pooled else []:
        spread[group] = spread[group].max()
    zero = nominal == 0.0
    tol = [max(MIN_TOLERANCE, _round_up(margin * x)) for x in spread]
    fragment = {"settle_time": float(settle_time),
                "rel_tols": {n: tol[i] for i, n in enumerate(names) if not zero[i]},
                "zero_floors": {n: tol[i] for i, n in enumerate(names) if zero[i]}}
    return fragment, per_case


def held_out_reports(scenario, case, logs, fragment, components=False) -> HeldOut:
    """The :class:`HeldOut` numbers of the run `logs` of `case` (a scenario: its faults
    say what changed when), isolated anew with `scenario`'s settings and `fragment`'s.
    `components`: judge the component reports instead (``replay_with_components``, the
    scenario's naming rules with the fragment's tolerances): what a user reads, where a
    model keeps loosely pinned parameters from naming their parts."""
    settings = dataclasses.replace(scenario.isolation, **fragment)
    model = scenario.vehicle()
    names = model.parameter_names
    wrong, decided, named = 0, 0, []
    if components:
        reports = [(t, c) for t, _, c in replay_with_components(settings, logs, model)]
        names = model.component_names
    else:
        reports = replay(settings, logs, model.index, scale_blocks(settings, model))
    for t, result in reports:
        if t < scenario.detection.arm_time or result.k is None:
            continue
        decided += 1
        flagged = {names[i] for i in result.faulty} if result.k > 0 else set()
        changed = set(changed_parameters(case, t))
        if components:
            changed = set(changed_components(changed, model.component_list))
        if flagged - changed:
            wrong += 1
        elif changed:
            named.append(len(flagged & changed) / len(changed))
    return HeldOut(wrong, decided, float(np.mean(named)) if named else math.nan)


def choose_settle_time(scenario, cases, logs, tables, settle_times=DEFAULT_SETTLE_TIMES,
                       pooled=True, progress=None, widen=None, components=False):
    """(the smallest of `settle_times` with no wrong report in any held-out faulted run,
    each with at least one decided report (none is no evidence), or None when none
    passes; {settle time: {held-out label: HeldOut}} for every
    candidate). `cases`: {label: scenario of the run}; `logs`, `tables`: {label: its
    logs, its EvaluationTable}. Only runs with faults are held out, one at a time, the
    tolerances calibrated on all the others. `progress(settle_time, row)`: called per
    candidate. `widen(fragment)`: the fragment each held-out run is isolated with (None:
    as calibrated); given when the final fragment is widened the same way (the twin's
    raised to the healthy logs' tolerances), so the check tests what will be used.
    `components`: held-out reports judged by component (`held_out_reports`)."""
    table, chosen = {}, None
    faulted = [label for label, case in cases.items() if case.faults]
    for settle_time in settle_times:
        row = {}
        for held in faulted:
            fragment, _ = tolerance_fragment(scenario, tables, settle_time,
                                             [label for label in cases if label != held],
                                             pooled)
            if widen is not None:
                fragment = widen(fragment)
            row[held] = held_out_reports(scenario, cases[held], logs[held], fragment,
                                         components)
        table[settle_time] = row
        if progress is not None:
            progress(settle_time, row)
        if chosen is None and all(r.wrong == 0 and r.decided > 0 for r in row.values()):
            chosen = settle_time
    return chosen, table
