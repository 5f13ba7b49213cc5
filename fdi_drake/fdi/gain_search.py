"""NS-AID's gains by a greedy search on how well the estimate converges before each fault.

The cost of a run (``worst_block_error``): at the last logged estimate before each fault
and before the end of the run, each parameter block's largest error after the best
scale, over that block's true norm,

    max_i in block |theta_hat_i / s - theta_i| / ||theta_block||,
    s = theta_hat . theta / theta . theta     (NS-AID fixes theta only up to scale),

and the worst of these over the blocks and the times. A per-block measure, because the
normalised error over all parameters is dominated by the largest block (masses, drag)
and hardly sees the actuator entries. A run that stops, or whose estimate is not finite,
costs infinity.

``greedy_search``: coordinate search in log steps. For each gain in turn, the current
best with that gain multiplied by each factor is tried (one batch: the runs are
independent) and the cheapest trial is kept if it costs less; rounds repeat until one
improves nothing.
"""

import math

import numpy as np

__all__ = ["block_errors", "greedy_search", "sample_before", "worst_block_error"]


def sample_before(times, values, t):
    """The logged row at the last time < t, or None when there is none."""
    i = int(np.searchsorted(times, t - 1e-9)) - 1
    return None if i < 0 else values[i]


def block_errors(theta_hat, theta, blocks) -> dict:
    """{block name: its largest error after the best scale, over its true norm} for the
    blocks (``ParameterBlock``: name, slice) whose truth is not all zero."""
    theta_hat, theta = np.asarray(theta_hat, float), np.asarray(theta, float)
    s = float(theta_hat @ theta) / float(theta @ theta)
    errors = {}
    for b in blocks:
        norm = np.linalg.norm(theta[b.slice])
        if norm > 0.0:
            errors[b.name] = float(np.max(np.abs(theta_hat[b.slice] / s - theta[b.slice]))
                                   / norm)
    return errors


def worst_block_error(times, theta_hat, truth_times, truth, blocks, ends) -> float:
    """The run's cost (module docstring): the worst `block_errors` at the last logs before
    each of `ends` (s); infinity when the run's estimate does not reach one of them
    (the run stopped) or is not finite there."""
    times = np.asarray(times, float)
    last = float(times[-1]) if len(times) else -math.inf
    worst = 0.0
    for t in ends:
        if t > last + 1e-6:
            return math.inf
        estimate = sample_before(times, theta_hat, t)
        theta = sample_before(np.asarray(truth_times, float), truth, t)
        if estimate is None or theta is None:
            return math.inf
        with np.errstate(divide="ignore", invalid="ignore"):
            errors = block_errors(estimate, theta, blocks).values()
        e = max(errors, default=math.nan)
        if not math.isfinite(e):
            return math.inf
        worst = max(worst, e)
    return worst


def greedy_search(costs, start, names, factors, rounds, report=None):
    """The gains ({name: value}) of least cost from `start` (module docstring).

    `costs(list of gain dicts)` returns their costs (the runs of one batch); `names` are
    the gains searched, `factors` the steps tried on each, for at most `rounds` rounds.
    `report(text)` hears every accepted step. Returns (best gains, best cost, history:
    [(gains, cost)] of every evaluation in order)."""
    best = dict(start)
    best_cost = costs([best])[0]
    history = [(dict(best), best_cost)]
    if report:
        report(f"start: worst block error {best_cost:.4g}")
    for r in range(rounds):
        improved = False
        for name in names:
            trials = [{**best, name: best[name] * f} for f in factors]
            trial_costs = costs(trials)
            history += [(dict(g), c) for g, c in zip(trials, trial_costs)]
            i = int(np.argmin(trial_costs))
            if trial_costs[i] < best_cost:
                best, best_cost, improved = trials[i], trial_costs[i], True
                if report:
                    report(f"round {r + 1}: {name} x{factors[i]:g} -> {best_cost:.4g}")
        if not improved:
            break
    return best, best_cost, history
