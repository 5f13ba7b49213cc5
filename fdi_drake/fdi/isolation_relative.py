"""The ``relative`` isolation method: a per-parameter, scale-invariant test against the
nominal at a robustly fitted scale, which also sees faults in parameters too small to
move the QS-FI angle (`_isolate_relative`, `_relative_fit`), at one common scale or one
scale per independent block of parameters (``isolation.scales``).
"""

from __future__ import annotations

import math

import numpy as np

from .isolation_result import IsolationResult, _fault, _no_fault, undecided

def _median(v: np.ndarray) -> float:
    m = v.size
    lo, hi = (m - 1) // 2, m // 2
    part = np.partition(v, (lo, hi))
    return 0.5 * (float(part[lo]) + float(part[hi]))


def _isolate_relative(x, h, k_max, rel_tol, zero_floor, scale_blocks=None) -> IsolationResult:
    """Per-parameter test against the nominal at a robustly fitted scale.

    QS-FI compares directions, so a fault in a small parameter (e.g. net_weight = 0.2 among
    values up to 5) barely moves the angle and is missed.  Here:

    1. the common scale s is the median of theta_hat_i / theta_nominal_i over the clearly
       non-zero nominals (robust to fewer than half of them being faulty), then refined as
       the mean of those ratios over the parameters not currently flagged (a few rounds;
       with per-parameter tolerances, weighted by 1 / rel_tol_i^2);
    2. a parameter with a non-zero nominal is flagged iff
       |theta_hat_i - s theta_nominal_i| > rel_tol |s theta_nominal_i| (relative, so a
       small parameter is judged on its own size); one with a zero nominal iff
       |theta_hat_i| > zero_floor * s_ref, with s_ref the median of |s theta_nominal_i|
       over the non-zero nominals (an estimate of an absent coupling is never exactly zero).

    rel_tol and zero_floor are numbers or arrays of one tolerance per parameter
    (``fdi_drake.fdi.isolation_calibration`` derives those from fault-free runs; the smallest
    isolable relative change of a parameter is then its tolerance).
    The defaults (rel_tol 0.2, zero_floor 0.1) come from the paper study: once converged,
    the estimates of its non-zero parameters stay within 15 % of the truth (d1_33 is the
    slowest after the drag fault) and those of its zero parameters within 0.035 s_ref.

    Everything scales with s, so the result is invariant to scaling theta_hat by any
    non-zero constant (negative too, as for QS-FI, whose classes are spans).  Parameters
    with nominal and estimate both zero are never flagged.  k = number flagged; more than
    k_max flagged, or a fitted scale of 0, gives `undecided`.

    One scale per block (`scale_blocks`: a label per parameter, ``isolation.scales:
    per_block``; None: the one common scale). When W theta = 0 leaves more than the whole
    scale free, as for rows of W that share no parameter with the others (the 4-DOF
    example's heave row, ``VehicleModel.scale_blocks``), each such block moves by a
    factor of its own without any fault, and one common scale flags the whole block
    when another part fails. Then step 1 is done on each block's parameters alone, giving
    each parameter its block's scale in step 2 (s_ref keeps the median over all
    non-zero nominals, at the parameter's block scale); a block with no non-zero nominal
    takes the scale of the block with the most. The result is then invariant to scaling
    each block by its own constant, and a fault that scales a whole block alike is not
    seen: the price of the freedom the model really has.
    """
    n = x.size
    s, flagged = _relative_fit(x, h, rel_tol, zero_floor, scale_blocks)
    if scale_blocks is not None:
        if np.any(s == 0.0) or not np.all(np.isfinite(s)):
            return undecided(n)
    elif s == 0.0 or not math.isfinite(s):
        return undecided(n)
    bad = flagged(s)
    count = int(bad.sum())
    if count == 0:
        return _no_fault(n)
    if count > k_max:
        return undecided(n)
    return _fault(~bad, count)


def _relative_fit(x, h, rel_tol, zero_floor, scale_blocks=None):
    """The relative method's common scale s (step 1) and its flag test `flagged(s)`; with
    `scale_blocks`, s is an array: each parameter's block scale."""
    ax = np.abs(x)
    nonzero = ax > 1e-12 * ax.max()
    ratios = h[nonzero] / x[nonzero]
    typical = _median(ax[nonzero])                       # s_ref = |s| * typical

    def flagged(s):
        sx = s * x
        return np.abs(h - sx) > np.where(nonzero, rel_tol * np.abs(sx),
                                         zero_floor * abs(s) * typical)

    # Per-parameter tolerances: an inlier's ratio counts by 1 / tol^2, so parameters
    # known to scatter widely do not drag the scale off the steady ones.
    weights = 1.0 / np.asarray(rel_tol)[nonzero] ** 2 if np.ndim(rel_tol) else None
    if scale_blocks is None:
        return _fitted_scale(ratios, weights, lambda s: flagged(s)[nonzero]), flagged
    labels = np.asarray(scale_blocks)
    fitted, support = {}, {}
    for label in np.unique(labels):
        members = labels[nonzero] == label
        if members.any():
            fitted[label] = _fitted_scale(
                ratios[members], None if weights is None else weights[members],
                lambda s, m=members: flagged(s)[nonzero][m])
            support[label] = int(members.sum())
    largest = fitted[max(support, key=support.get)]  # the first of the largest, on a tie
    return np.array([fitted.get(label, largest) for label in labels], dtype=float), flagged


def _fitted_scale(ratios, weights, outliers):
    """Step 1 on some parameters: the median of their ratios theta_hat_i / theta*_i, then
    the (weighted) mean over those `outliers(s)` does not flag, a few rounds."""
    s = _median(ratios)
    previous = None
    for _ in range(5):                                   # refit on the inliers until stable
        if s == 0.0:
            break
        inliers = ~outliers(s)
        if not inliers.any() or (previous is not None and np.array_equal(inliers, previous)):
            break
        s = float(np.mean(ratios[inliers]) if weights is None
                  else np.average(ratios[inliers], weights=weights[inliers]))
        previous = inliers
    return s
