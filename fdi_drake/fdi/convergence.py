"""How NS-AID's estimate converges in a run, for any model: what commissioning reads off a
run to choose inputs, gains and the arm time (``fdi-drake convergence``).

Errors are up to the free scale of W theta = 0: the best scale s (least squares) of the
estimate against a reference theta (the plant's truth in a simulation, else the nominal),

    error(t) = || theta_hat(t) / s - theta || / || theta ||,

per block the worst entry over the block's norm, max_i |theta_hat_i / s - theta_i| /
|| theta_block || (``gain_search.block_errors``, explore-gains' cost: the whole-vector
error hardly sees a small block; a block whose reference is all zero is left out), and
per stretch
between faults: when the error first stays below 0.2, 0.05, 0.01, the worst parameters
at its end, and after each fault how the changed parameters move (at the scale held from
just before it) and the error to the new reference against the old one (where the
reference changes: not against a fixed nominal).
"""

import math

import numpy as np

from .gain_search import block_errors  # the search's cost, per block: the same measure

LEVELS = (0.2, 0.05, 0.01)
AFTER_FAULT_S = (0.0, 100.0, 200.0, 400.0, 800.0, 1600.0)


def scaled_error(theta_hat, theta) -> tuple[float, float]:
    """(|| theta_hat / s - theta || / || theta ||, s) at the best scale s."""
    theta_hat, theta = np.asarray(theta_hat, float), np.asarray(theta, float)
    s = float(theta_hat @ theta / (theta @ theta))
    if s == 0.0:
        return math.inf, s
    return float(np.linalg.norm(theta_hat / s - theta) / np.linalg.norm(theta)), s


def worst_parameters(blocks, names, theta_hat, theta, count=6):
    """[(name, theta_hat_i / s, theta_i)] for the `count` parameters with the largest error
    over their block's norm, at the best scale s."""
    theta_hat, theta = np.asarray(theta_hat, float), np.asarray(theta, float)
    s = scaled_error(theta_hat, theta)[1]
    norms = np.ones(theta.size)
    for block in blocks:
        norm = np.linalg.norm(theta[block.slice])
        norms[block.slice] = norm if norm > 0 else 1.0
    order = np.argsort(-np.abs(theta_hat / s - theta) / norms)[:count]
    return [(names[i], float(theta_hat[i] / s), float(theta[i])) for i in order]


def first_time_below(t, error, level) -> float:
    """The first time from which `error` stays below `level` (NaN if it ends above)."""
    above = np.flatnonzero(np.asarray(error) >= level)
    if above.size == 0:
        return float(t[0])
    return float(t[above[-1] + 1]) if above[-1] + 1 < len(t) else math.nan


def stretches(t, fault_times):
    """[(start, end, index mask)] of the runs between faults (start 0 or a fault time)."""
    t = np.asarray(t, float)
    edges = [t[0]] + [f for f in sorted(fault_times) if t[0] < f <= t[-1]] + [math.inf]
    return [(a, min(b, t[-1]), (t >= a) & (t < b)) for a, b in zip(edges, edges[1:])]


def convergence(blocks, names, t, theta_hat, reference, fault_times, samples=8):
    """The report (module docstring) as a dict: `stretches`, one entry each, with its
    `start_s`, `end_s`, `errors` ([t, error, {block: error}] at `samples` times), the
    `below_s` times per level, `end_error`, `end_scale`, `end_blocks`, `worst`, and after
    a fault `after_fault` (per delay: the changed parameters' estimate / held scale
    against the old and new reference, and the error to each). `reference` is one theta
    per logged time (the truth changes at each fault), `theta_hat` one estimate each."""
    t = np.asarray(t, float)
    theta_hat, reference = np.asarray(theta_hat, float), np.asarray(reference, float)
    report = []
    previous = None
    for start, end, mask in stretches(t, fault_times):
        ts, hats, refs = t[mask], theta_hat[mask], reference[mask]
        if ts.size == 0:
            continue
        errors = np.array([scaled_error(h, r)[0] for h, r in zip(hats, refs)])
        picks = sorted(set(range(0, ts.size, max(1, ts.size // samples))) | {ts.size - 1})
        entry = {
            "start_s": float(start), "end_s": float(end),
            "errors": [[float(ts[i]), float(errors[i]), block_errors(hats[i], refs[i], blocks)]
                       for i in picks],
            "below_s": {str(level): first_time_below(ts, errors, level) for level in LEVELS},
            "end_error": float(errors[-1]),
            "end_scale": scaled_error(hats[-1], refs[-1])[1],
            "end_blocks": block_errors(hats[-1], refs[-1], blocks),
            "worst": worst_parameters(blocks, names, hats[-1], refs[-1]),
        }
        if previous is not None and np.any(refs[-1] != previous[1]):
            entry["after_fault"] = _after_fault(names, ts, hats, refs, previous)
        report.append(entry)
        previous = (hats[-1], refs[-1])   # the estimate and reference just before the next fault
    return {"stretches": report}


def _after_fault(names, ts, hats, refs, previous):
    """Per delay after the fault: the changed parameters (estimate / the scale just
    before the fault; old, new reference) and the error to the new and the old one."""
    before, old_ref = previous
    new_ref = refs[-1]   # (the fault's own sample may still log the old one)
    changed = np.flatnonzero(new_ref != old_ref)
    held = scaled_error(before, old_ref)[1]
    rows = []
    for delay in AFTER_FAULT_S:
        i = min(int(np.searchsorted(ts, ts[0] + delay)), ts.size - 1)
        rows.append({
            "delay_s": delay,
            "changed": [(names[j], float(hats[i, j] / held), float(old_ref[j]),
                         float(new_ref[j])) for j in changed[:8]],
            "error_new": scaled_error(hats[i], new_ref)[0],
            "error_old": scaled_error(hats[i], old_ref)[0],
        })
    return rows


def latched_deviations(t, theta_hat, latch_time, clear=1e-3):
    """theta_hat(t) / (s theta_hat(latch_time)) - 1 per parameter at each time from
    `latch_time` on, s the median ratio over the clearly non-zero entries (the relative
    method's first fit against ``isolation.nominal: latched``): (times, deviations)."""
    t, theta_hat = np.asarray(t, float), np.asarray(theta_hat, float)
    i0 = int(np.searchsorted(t, latch_time))
    ref = theta_hat[i0]
    nonzero = np.abs(ref) > clear * np.abs(ref).max()
    s = np.median(theta_hat[i0:, nonzero] / ref[nonzero], axis=1)
    with np.errstate(divide="ignore", invalid="ignore"):
        deviation = np.where(nonzero, theta_hat[i0:] / (s[:, None] * ref) - 1.0, np.nan)
    return t[i0:], deviation
