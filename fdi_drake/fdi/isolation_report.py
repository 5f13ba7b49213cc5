"""One isolator evaluation: the settling gate, then QS-FI (or another method).

Shared by the QsFiIsolator system and by `replay`, which re-runs the isolator on a run's
logs with other settings, so a campaign compares methods on one simulation. `settings` is
a scenario's ``isolation`` section (``fdi_drake.config.scenario.Isolation``) or any object with
its fields (method, eps, k_max, period, rel_tol, zero_floor, gate, gate_window,
gate_rate_tol; rel_tols, zero_floors, scales, average_window, settle_time,
after_detection and from_arming are optional).

A method's "no fault" (k = 0) while a detection alarm is on is reported as unexplained
(``isolation.UNEXPLAINED``): something changed that no fault set explains, which is not
"healthy". With ``after_detection``, the converse: a fault set found before the detector
has raised any onset is reported as healthy. MB-FD then triggers QS-FI, as a fault
detection and isolation chain does: under noise an estimate that wanders past a
tolerance is not reported as a fault that the detector, calibrated to a false-alarm
rate, has not seen. With ``from_arming`` every report before the detector has armed is
undecided: the estimate is still converging then (the arm time says when it has), and a
fault set found in it is the convergence's.
"""

import dataclasses
import math

import numpy as np

from . import isolation
from .components import component_result, least_parameters, membership, naming_parameters
from .detection import alarm_on, ever_detected, is_armed, last_unsettled_time
from .settling import is_settled


def gate_samples(settings):
    """Evaluations per gate window: the gate compares with the estimate this many back."""
    return max(1, math.ceil(settings.gate_window / settings.period - 1e-9))


def average_samples(settings):
    """How many evaluations (this one included) the estimate is averaged over: those in
    the last ``average_window`` s; 1 (no averaging) when the window is 0. The gate then
    compares averaged estimates too, so noise moves its direction less."""
    window = getattr(settings, "average_window", 0.0)
    return max(1, math.ceil(window / settings.period - 1e-9)) if window > 0 else 1


GATED = "+gate"  # suffix of a method label: the method behind the settling gate


def method_settings(scenario, label: str):
    """Isolator settings for a method label: ``METHOD`` runs as the scenario's isolation
    section says, ``METHOD+gate`` with the settling gate on."""
    method, gated, _ = label.partition(GATED)
    overrides = {"method": method}
    if gated:
        overrides["gate"] = True
    return dataclasses.replace(scenario.isolation, **overrides)


def history_length(settings):
    """How many past evaluations' estimates the isolator keeps: the gate looks one window
    back, at an estimate averaged like the current one."""
    return gate_samples(settings) + average_samples(settings) - 1


def tolerances(settings, index=None):
    """(rel_tol, zero_floor) for `isolation.isolate`: the scalars, or per-parameter arrays
    where ``rel_tols`` / ``zero_floors`` name parameters (the rest keep the scalar), placed
    by `index` (the model's name -> position; needed only then)."""
    result = []
    for scalar, per_name in (("rel_tol", "rel_tols"), ("zero_floor", "zero_floors")):
        value, names = getattr(settings, scalar), getattr(settings, per_name, None) or {}
        if names:
            if index is None:
                raise ValueError(f"isolation.{per_name} names parameters: pass the model's "
                                 "index to place them")
            value = np.full(len(index), float(value))
            for name, tol in names.items():
                value[index[name]] = tol
        result.append(value)
    return tuple(result)


def _fits_blocks(settings):
    """One scale per block: ``scales: per_block`` or ``per_dof`` with the relative method
    (the QS-FI methods compare directions: one scale)."""
    return settings.method == "relative" and getattr(settings, "scales", "one") != "one"


def scale_blocks(settings, model):
    """The `scale_blocks` argument of `isolation.isolate` for `model`: with ``scales:
    per_block`` its blocks of shared rows (``VehicleModel.scale_blocks``), with ``per_dof``
    its weakly tied groups of equations (``VehicleModel.dof_blocks``), else None (one
    scale)."""
    if not _fits_blocks(settings):
        return None
    return model.dof_blocks if settings.scales == "per_dof" else model.scale_blocks


def _blocks(settings, blocks):
    if not _fits_blocks(settings):
        return None
    if blocks is None:
        raise ValueError(f"isolation.scales is {settings.scales}: pass the model's blocks "
                         f"(isolation_report.scale_blocks)")
    return blocks


def evaluate(settings, t, theta_hat, theta_nominal, theta_window_ago, last_unsettled_time,
             *, alarm=False, detected=True, armed=True, index=None, blocks=None):
    """The isolator's report at time t: undecided while the gate (if on) says the estimator
    is not settled or the nominal is not known yet (NaN), else `isolation.isolate`, made
    unexplained if it finds no fault while `alarm` (a detection alarm) is on, and healthy
    if it finds one before any detection (`detected` False) with ``after_detection``;
    undecided before the detector has armed (`armed` False) with ``from_arming``.
    `index`: the model's parameter index, for per-parameter tolerances (`tolerances`);
    `blocks`: the model's blocks, read with ``scales: per_block`` or ``per_dof``
    (`scale_blocks`)."""
    n = len(theta_hat)
    if not armed and getattr(settings, "from_arming", False):
        return isolation.undecided(n)
    if settings.gate and not is_settled(t, last_unsettled_time, theta_hat,
                                        theta_window_ago, settings.gate_window,
                                        settings.gate_rate_tol,
                                        getattr(settings, "settle_time", 0.0)):
        return isolation.undecided(n)
    if np.isnan(theta_nominal[0]):
        return isolation.undecided(n)
    rel_tol, zero_floor = tolerances(settings, index)
    result = isolation.isolate(theta_nominal, theta_hat, method=settings.method,
                               eps=settings.eps, k_max=settings.k_max, rel_tol=rel_tol,
                               zero_floor=zero_floor,
                               scale_blocks=_blocks(settings, blocks))
    if result.k == 0 and alarm:
        return isolation.unexplained(n)
    if (result.k or 0) > 0 and not detected and getattr(settings, "after_detection", False):
        return isolation.no_fault(n)
    return result


def _mean(rows):
    """Mean of the rows that exist (not NaN); None when none does."""
    rows = [row for row in rows if not np.isnan(row[0])]
    return None if not rows else rows[0] if len(rows) == 1 else np.mean(rows, axis=0)


def averaged_estimates(settings, theta_hat, history):
    """(the estimate to isolate, the one a gate window before it): theta_hat and the
    history row one window back, each averaged with the estimates of the evaluations
    before it in ``average_window`` (history as in `evaluate_with_history`; None when
    there is none yet)."""
    history = np.asarray(history, dtype=float).reshape(-1, len(theta_hat))
    m = average_samples(settings)
    now = _mean([*history[len(history) - (m - 1):], theta_hat]) if m > 1 else theta_hat
    back = len(history) - gate_samples(settings)                # that evaluation's row
    before = _mean(history[max(0, back - (m - 1)):back + 1])
    return now, before


def evaluate_with_history(settings, t, theta_hat, theta_nominal, history, detection,
                          index=None, blocks=None):
    """`evaluate` from the isolator's history (the last `history_length` evaluations'
    estimates, oldest first, NaN rows where there was none yet) and the detection state."""
    now, before = averaged_estimates(settings, theta_hat, history)
    return evaluate(settings, t, now, theta_nominal, before, last_unsettled_time(detection),
                    alarm=alarm_on(detection), detected=ever_detected(detection),
                    armed=is_armed(detection), index=index, blocks=blocks)


def persistence_samples(settings):
    """How many consecutive evaluations must agree before a result is reported (the
    ``persistence`` setting; 1: every result is reported as it comes)."""
    return max(1, int(getattr(settings, "persistence", 1)))


def persistent(settings, result, previous):
    """`result` when the evaluations before it (`previous`: their own results, oldest
    first) gave the same for ``persistence`` evaluations in all, else undecided. A decision
    filter: under noise a slowly re-converging parameter can cross its tolerance for a
    report or two after a fault; a set that holds for several evaluations is no fluke."""
    m = persistence_samples(settings)
    if m == 1 or result.k is None:
        return result
    recent = list(previous)[-(m - 1):]
    if len(recent) < m - 1 or any(other != result for other in recent):
        return isolation.undecided(len(result.flags))
    return result


def raw_results(settings, logs, index=None, blocks=None):
    """[(t, IsolationResult)]: each evaluation's own result (before persistence) at the
    evaluation times of the logged ``isolation`` report. The estimate, the nominal and
    the detection state are read at each evaluation time, as the isolator system read
    them. `index`: the model's parameter index, for per-parameter tolerances; `blocks`:
    its scale blocks (`evaluate`)."""
    return [(t, evaluate_with_history(settings, t, *inputs, index=index, blocks=blocks))
            for t, *inputs in evaluation_inputs(settings, logs)]


def persisted(settings, results):
    """[(t, result)] with persistence applied, in order (`persistent`)."""
    own, m = [r for _, r in results], persistence_samples(settings)
    return [(t, persistent(settings, r, own[max(0, i - m):i]))
            for i, (t, r) in enumerate(results)]


def replay(settings, logs, index=None, blocks=None):
    """Re-run the isolator on logged signals: [(t, IsolationResult)] as it reported them
    (`raw_results`, then persistence)."""
    return persisted(settings, raw_results(settings, logs, index, blocks))


def component_minimums(settings, model):
    """The flagged parameters that name each of `model`'s components under `settings`
    (``components.least_parameters``)."""
    return least_parameters(model.component_names, model.xi_labels,
                            getattr(settings, "thruster_min_parameters", 1),
                            getattr(settings, "component_min_parameters", None))


def component_naming(settings, model):
    """The parameters that may name their components under `settings`
    (``components.naming_parameters``; None: all)."""
    return naming_parameters(model.parameter_names, getattr(settings, "rel_tols", {}),
                             getattr(settings, "naming_max_tolerance", 0.0))


def replay_with_components(settings, logs, model):
    """`replay` for `model`, with each report also read as the model's components (the
    isolator's ``component_report``: each evaluation's own result mapped onto them, then
    persistence on those): [(t, result, component result)]."""
    member = membership(model.component_list, model.index)
    count = len(model.component_list)
    least, naming = component_minimums(settings, model), component_naming(settings, model)
    raw = raw_results(settings, logs, model.index, scale_blocks(settings, model))
    parts = [(t, component_result(r, member, count, least, naming)) for t, r in raw]
    return [(t, r, c) for (t, r), (_, c) in zip(persisted(settings, raw),
                                              persisted(settings, parts))]


def evaluation_inputs(settings, logs):
    """[(t, theta_hat, theta_nominal, history, detection)] at the evaluation times of the
    logged ``isolation`` report: what the isolator system read at each (see `replay`)."""
    t_theta, theta_hat = logs["theta_hat"]
    t_nominal, nominal = logs["theta_nominal"]
    t_det, detection = logs["detection"]
    _, report = logs["isolation"]
    times = np.unique(report[np.isfinite(report[:, 0]), 0])
    length = history_length(settings)

    def at(ts, values, t):
        # The log sample at an evaluation time precedes that time's discrete updates.
        return values[min(np.searchsorted(ts, t - 1e-9), len(ts) - 1)]

    estimates = [at(t_theta, theta_hat, t) for t in times]
    missing = np.full(theta_hat.shape[1], math.nan)
    results = []
    for j, t in enumerate(times):
        history = [estimates[i] if i >= 0 else missing for i in range(j - length, j)]
        results.append((float(t), estimates[j], at(t_nominal, nominal, t),
                        np.array(history), at(t_det, detection, t)))
    return results


REPLAY_SIGNALS = ("theta_hat", "theta_nominal", "detection", "isolation")


def thin_for_replay(logs):
    """The logs `replay` and `evaluation_inputs` read, cut down to the samples they read
    (one per isolator evaluation instead of one per log period): what a campaign worker
    sends back instead of whole logs. Replaying the thinned logs gives the same results."""
    _, report = logs["isolation"]
    finite = np.isfinite(report[:, 0])
    times, first = np.unique(report[finite, 0], return_index=True)
    thinned = {"isolation": (times, report[finite][first])}
    for name in REPLAY_SIGNALS[:3]:
        ts, values = logs[name]
        rows = np.minimum(np.searchsorted(ts, times - 1e-9), len(ts) - 1)
        thinned[name] = (ts[rows], values[rows])
    return thinned
