"""Tuning a baseline estimator's one setting on runs with a fault the study does not have.

RLS's forgetting factor and the EKF's random walk q trade the estimate's noise against
how fast it follows a fault. Each candidate value is run on calibration seeds with a
calibration fault (a component at half, ``app.baseline_tuning``), and scored here from
the run's logged estimate:

* the normalised parameter error (``metrics.parameter_error``, to the truth of the
  time) at the fault time (just before it: the noise's spread), halfway to the end and
  at the end (noise plus how far the estimate still lags the fault);
* the faulted component's ratio at those two later times: the median over its
  parameters with a non-zero nominal of the estimate's direction (the estimate over its
  norm, so the fixed parameter's scale cancels) over the direction at the reference
  time (the latched nominal's time when the isolator latches before the fault, else the
  fault time), and the same of the true parameters: about the fault's factor, off it
  as far as the fault changes the norm (the 3-DOF's t2 x0.5: 0.54, its A's entries are
  large beside the masses; the BlueROV2's T6: 0.5 to 3 digits).

The criterion, fixed before any run: the mean over the seeds of the worst of the three
errors (isolation needs a quiet estimate before the fault and one that has followed it
after). A run that stops before a time, or whose estimate is not finite there, scores
infinity. The error is dominated by the large parameters (masses, drag) and hardly sees
the actuator entries, so values within `TIE` of the lowest criterion are told apart by
the component's ratio at the end (mean over the seeds of its distance to the truth's;
nearest wins).
"""

import math
import statistics

import numpy as np

from .metrics import parameter_error

__all__ = ["TIE", "chosen", "criterion", "direction_ratio", "error_times", "ratio_offset",
           "run_numbers", "sample"]

#: Criteria this close to the lowest count as equal (the ratio decides among them).
TIE = 0.001


def error_times(fault_time, end):
    """The three times the error is taken at: the fault, halfway to `end`, `end`."""
    return (float(fault_time), 0.5 * (fault_time + end), float(end))


def sample(times, values, t):
    """The logged row at the last time <= t (the first row before any)."""
    return values[max(0, int(np.searchsorted(times, t + 1e-9)) - 1)]


def direction_ratio(times, values, columns, t, reference_time) -> float:
    """The median over `columns` of the row's direction (row / |row|) at `t` over the
    direction at `reference_time` (NaN where not finite)."""
    def direction(when):
        row = sample(times, values, when)
        return row[list(columns)] / np.linalg.norm(row)

    with np.errstate(divide="ignore", invalid="ignore"):
        r = float(np.median(direction(t) / direction(reference_time)))
    return r if math.isfinite(r) else math.nan


def run_numbers(times, theta_hat, truth_times, truth, columns, reference_time, at) -> dict:
    """One run's numbers: ``errors`` at the times `at` (error_times), the component's
    ``ratios`` at ``at[1:]`` and the truth's (``true_ratios``).

    `times`, `theta_hat`: the logged estimate; `truth_times`, `truth`: the true parameters
    as the estimator's model writes them; `columns`: the component's parameters with a
    non-zero nominal (indices); `reference_time`: where the ratio's denominator is taken.
    A time after the last logged estimate (the run stopped) gives an infinite error and
    NaN ratios; a non-finite estimate an infinite error."""
    times, theta_hat = np.asarray(times, float), np.asarray(theta_hat, float)
    end = float(times[-1]) if len(times) else -math.inf
    reached = [t <= end + 1e-6 for t in at]
    errors = []
    for t, ok in zip(at, reached):
        e = parameter_error(sample(times, theta_hat, t), sample(truth_times, truth, t)) \
            if ok else math.inf
        errors.append(e if math.isfinite(e) else math.inf)

    ratios = [direction_ratio(times, theta_hat, columns, t, reference_time) if ok
              else math.nan for t, ok in zip(at[1:], reached[1:])]
    true_ratios = [direction_ratio(truth_times, truth, columns, t, reference_time) if ok
                   else math.nan for t, ok in zip(at[1:], reached[1:])]
    return {"errors": errors, "ratios": ratios, "true_ratios": true_ratios}


def criterion(runs) -> float:
    """The mean over a value's runs (run_numbers' dicts, one per seed) of their worst
    error: infinite when any run is."""
    return statistics.fmean(max(r["errors"]) for r in runs)


def ratio_offset(runs) -> float:
    """The mean over a value's runs of |ratio at the end - the truth's| (infinite when a
    run has none)."""
    offs = [abs(r["ratios"][-1] - r["true_ratios"][-1]) for r in runs]
    return statistics.fmean(o if math.isfinite(o) else math.inf for o in offs)


def chosen(criteria, offsets, tie=TIE):
    """The value of lowest criterion (`criteria`: {value: number}); among those within
    `tie` of it, the one whose ratio is nearest the truth's (`offsets`: {value: number});
    None when every criterion is infinite (every value's runs stopped or diverged)."""
    lowest = min(criteria.values())
    if not math.isfinite(lowest):
        return None
    tied = [v for v in criteria if criteria[v] <= lowest + tie]
    return min(tied, key=lambda v: offsets[v])
