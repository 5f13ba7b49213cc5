"""Isolation settings from fault-free runs: tolerances that follow the estimate's spread.

The relative method flags a parameter whose estimate leaves the scaled nominal by more
than its tolerance, and the settling gate opens when the estimate's direction moves more
slowly than ``gate_rate_tol``. Their defaults were tuned on one noise-free run; under
sensor noise the estimates scatter more (single parameters by 0.1-0.3 of themselves at
DVL-grade noise) and the direction never stops moving that slowly, so the relative method
reports faults that are not there and the gate never opens. :func:`calibrate_isolation`
measures both on fault-free runs of the scenario and returns the ``isolation:`` fields to
use instead. The smallest relative change of a parameter that can then be isolated is its
tolerance.
"""

import math

import numpy as np

from .isolation import relative_scales
from .isolation_report import (averaged_estimates, evaluation_inputs, gate_samples,
                               scale_blocks, tolerances)
from .settling import direction_rate

__all__ = ["DEFAULT_MARGIN", "calibrate_isolation", "estimate_spread"]

#: Tolerances are the largest fault-free spread times this: room for runs not calibrated on.
DEFAULT_MARGIN = 1.5


def estimate_spread(scenario, runs, start_time=None):
    """The fault-free spread of the isolated estimate, per evaluation.

    Returns (deviation, rates): `deviation` (evaluations, n) is, at every evaluation from
    `start_time` on (default ``detection.arm_time``) of every run, |theta_hat_i /
    (s theta*_i) - 1| for a non-zero nominal and |theta_hat_i| / (|s| median|theta*_j|)
    for a zero one, with theta_hat averaged as ``isolation.average_window`` says and s
    the relative method's fitted scale (each parameter's block's with ``isolation.scales:
    per_block``): exactly what the relative method compares with
    rel_tol and zero_floor. `rates` are the direction rates the gate compares with
    ``gate_rate_tol`` (between the (averaged) estimates now and one gate window back,
    both from `start_time` on).
    """
    settings = scenario.isolation
    start = scenario.detection.arm_time if start_time is None else float(start_time)
    rel_tol, zero_floor = tolerances(settings, scenario.vehicle().index)
    blocks = scale_blocks(settings, scenario.vehicle())
    deviations, rates = [], []
    for logs in runs:
        inputs = evaluation_inputs(settings, logs)
        times = [t for t, *_ in inputs]
        for j, (t, theta_hat, nominal, history, _) in enumerate(inputs):
            if t < start or np.isnan(nominal[0]):
                continue
            estimate, before = averaged_estimates(settings, theta_hat, history)
            s = relative_scales(nominal, estimate, rel_tol, zero_floor, blocks)
            if np.any(s == 0.0) or not np.all(np.isfinite(s)):
                continue
            a = np.abs(nominal)
            nonzero = a > 1e-12 * a.max()                # as the relative method decides
            scale = np.where(nonzero, np.abs(s) * a, np.abs(s) * np.median(a[nonzero]))
            deviations.append(np.abs(estimate - np.where(nonzero, s * nominal, 0.0)) / scale)
            back = j - gate_samples(settings)
            if before is not None and back >= 0 and times[back] >= start:
                rates.append(direction_rate(estimate, before, settings.gate_window))
    n = scenario.vehicle().num_parameters
    return np.reshape(deviations, (-1, n)), np.array(rates)


def _round_up(x, digits=3):
    """x rounded up to `digits` significant digits, strictly above x (the tests are strict
    inequalities): a readable file that still passes what it was calibrated on."""
    if x <= 0.0:
        return float(x)
    unit = 10.0 ** (math.floor(math.log10(x)) - digits + 1)
    return float(f"{(math.floor(x / unit) + 1) * unit:.{digits + 1}g}")


def calibrate_isolation(scenario, runs, *, start_time=None, margin=DEFAULT_MARGIN,
                        rate_margin=1.0, quantile=1.0, min_rel_tol=0.01,
                        min_zero_floor=0.01) -> dict:
    """Isolation settings calibrated on fault-free runs of `scenario`.

    runs: the runs' logs, each ``{signal: (times, values)}`` as ``RunResult.logs`` (only
    ``theta_hat``, ``theta_nominal``, ``detection`` and ``isolation`` are read); every run
    should be of the scenario without faults, with other noise seeds. The spread is
    taken from `start_time` on (default ``detection.arm_time``, when the estimator is
    deemed converged), see `estimate_spread`.

    Returns the ``isolation:`` fields to put in the scenario (plain floats, YAML-ready):

    * ``rel_tols``: per parameter with a non-zero nominal, the `quantile` (default the
      largest) of its deviation times `margin`, at least `min_rel_tol`;
    * ``zero_floors``: the same for the parameters with a zero nominal (at least
      `min_zero_floor`);
    * ``gate_rate_tol``: the `quantile` of the fault-free direction rate times
      `rate_margin` (default 1: the largest rate seen), so the gate opens in fault-free
      operation and stays shut while a fault moves the estimate faster than noise ever
      did. (A margin here would let re-convergence transients through: at DVL-grade
      noise, 1.5x the largest rate gives 1-4 wrong reports per run after the paper's
      faults, 1x none.)

    Raises ValueError when the runs give no evaluation from `start_time` on.
    """
    if not 0.0 < quantile <= 1.0 or not margin >= 1.0 or not rate_margin > 0.0:
        raise ValueError(f"need 0 < quantile <= 1, margin >= 1 and rate_margin > 0, got "
                         f"{quantile}, {margin}, {rate_margin}")
    deviation, rates = estimate_spread(scenario, runs, start_time)
    if not len(deviation) or not len(rates):
        raise ValueError("no evaluation of a converged estimate in the calibration runs "
                         "(runs too short, or start_time too late)")
    spread = np.quantile(deviation, quantile, axis=0)
    nominal = scenario.theta_nominal()
    zero = nominal == 0.0  # also under a latched nominal, which keeps these zeros

    def tol(i, floor):
        return max(float(floor), _round_up(margin * spread[i]))

    names = scenario.vehicle().parameter_names
    return {
        "rel_tols": {name: tol(i, min_rel_tol) for i, name in enumerate(names)
                     if not zero[i]},
        "zero_floors": {name: tol(i, min_zero_floor) for i, name in enumerate(names)
                        if zero[i]},
        "gate_rate_tol": _round_up(rate_margin * np.quantile(rates, quantile)),
    }
