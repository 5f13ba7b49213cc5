"""Quotient-space fault isolation (QS-FI), Sec. IV-B-2 and Algorithms 1-2 of the paper.

A parameter vector identified by the NS-AID is only defined up to a scale factor, so an
estimate ``theta_hat`` is compared with the nominal ``theta_nominal`` by the size of the
projection of ``theta_hat/|theta_hat|`` onto the orthogonal complement of
``theta_nominal/|theta_nominal|``:  ``||E|| = sin(angle)``.  Algorithm 1 looks for the
smallest set C of coordinates whose removal ("quotienting out", Alg. 2 lines 4-6) makes
that projection smaller than ``eps``; the removed coordinates are the fault.

Corrections to Algorithm 1 as printed (PAPER-NOTES section 3): k = 0 (the whole vector) is
tested first and means "no fault"; the search stops at the first level k with a passing
subset; ``flags`` stay -1 ("undecided") when nothing passes up to ``k_max``.

Conventions shared by the QS-FI implementations (`exhaustive`, `fast` and the literal
loop `_exhaustive_reference` used by the tests):

* Only levels ``k <= n - 1`` are searched: removing every coordinate leaves nothing to
  compare.
* If the kept nominal and the kept estimate are both entirely zero, the subset passes
  (``||E|| = 0``: nothing is left that could disagree).  If exactly one of them is zero,
  ``||E|| = 1`` (a zero estimate is not a positive multiple of a non-zero nominal, and a
  non-zero estimate is orthogonal to an empty nominal).  Zero tests are exact (``!= 0``).
* Consequently a parameter whose nominal and estimate are both zero is never flagged as
  faulty: it changes no sum, so a passing subset containing it would mean that a subset
  one smaller passes at the previous level.  (It is -1 when the result is undecided.)
* The subset test is ``||E||^2 < eps^2`` with ``||E||^2 = 1 - S_hx^2 / (S_hh S_xx)``, the
  sums taken over the kept coordinates, computed as totals minus the sums over C (summed
  directly when that would cancel badly).  `exhaustive` and `fast` share this code, so they
  see the same value for a subset; the literal loop can differ only when ||E|| equals eps
  up to rounding (an exact tie).

Methods (``METHODS``):

``exhaustive``  Algorithm 1/2 vectorised over all C(n, k) subsets per level
                (``fdi_drake.fdi.qsfi_exhaustive``).
``fast``        An exact polynomial-time method with the same flags
                (``fdi_drake.fdi.qsfi_fast``).
``relative``    A per-parameter, scale-invariant test that also sees faults in parameters
                too small to move the QS-FI angle (``fdi_drake.fdi.isolation_relative``).

This module is the entry point (`isolate`, `relative_scale`: the arguments checked, then
the method called) and where the names are imported from; the result type is
``fdi_drake.fdi.isolation_result``, the subset test the QS-FI methods share
``fdi_drake.fdi.qsfi_subsets``.
"""

from __future__ import annotations

import math

import numpy as np

# no_fault and _exhaustive_reference (the tests' and benchmarks' specification) are
# re-exported: they are imported from here.
from .isolation_relative import _isolate_relative, _relative_fit
from .isolation_result import UNEXPLAINED, IsolationResult, no_fault, undecided, unexplained
from .qsfi_exhaustive import _exhaustive_reference, _isolate_exhaustive
from .qsfi_fast import _isolate_fast
from .qsfi_subsets import _Problem

__all__ = ["IsolationResult", "METHODS", "UNEXPLAINED", "isolate", "relative_scale",
           "relative_scales", "undecided", "unexplained"]

METHODS = ("exhaustive", "fast", "relative")


# --------------------------------------------------------------------------- validation
def _vector(value, name: str) -> tuple[np.ndarray, float]:
    """value as a float array (not copied if it is one; never modified) and max |value|."""
    try:
        v = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a 1-D array of real numbers") from None
    if v.ndim != 1:
        raise ValueError(f"{name} must be 1-D, got shape {v.shape}")
    if v.size == 0:
        raise ValueError(f"{name} must not be empty")
    v_max = float(np.abs(v).max())                     # NaN and inf propagate to the max
    if not math.isfinite(v_max):
        raise ValueError(f"{name} contains non-finite values")
    return v, v_max


def _positive(value, name: str, allow_zero: bool = False) -> float:
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a number, got {value!r}") from None
    if not math.isfinite(v) or v < 0 or (v == 0 and not allow_zero):
        bound = ">= 0" if allow_zero else "> 0"
        raise ValueError(f"{name} must be finite and {bound}, got {value!r}")
    return v


def _tolerance(value, name: str, n: int, allow_zero: bool = False):
    """A scalar tolerance as a float, or a per-parameter one as a float array of length n."""
    if np.ndim(value) == 0:
        return _positive(value, name, allow_zero)
    try:
        v = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a number or a 1-D array of numbers") from None
    if v.shape != (n,):
        raise ValueError(f"{name} must be a number or have length {n}, got shape {v.shape}")
    if not np.all(np.isfinite(v)) or np.any(v < 0) or (not allow_zero and np.any(v == 0)):
        bound = ">= 0" if allow_zero else "> 0"
        raise ValueError(f"{name} must be finite and {bound} everywhere")
    return v


def _validate(theta_nominal, theta_hat, method, eps, k_max, rel_tol, zero_floor):
    if method not in METHODS:
        raise ValueError(f"method must be one of {METHODS}, got {method!r}")
    x, x_max = _vector(theta_nominal, "theta_nominal")
    h, h_max = _vector(theta_hat, "theta_hat")
    if x.shape != h.shape:
        raise ValueError(f"theta_hat has length {h.size} but theta_nominal has length {x.size}")
    if x_max == 0.0:
        raise ValueError("theta_nominal must have a non-zero entry")
    eps = _positive(eps, "eps")
    if isinstance(k_max, bool) or not isinstance(k_max, (int, np.integer)) or k_max < 0:
        raise ValueError(f"k_max must be a non-negative integer, got {k_max!r}")
    rel_tol = _tolerance(rel_tol, "rel_tol", x.size)
    zero_floor = _tolerance(zero_floor, "zero_floor", x.size, allow_zero=True)
    return x, h, x_max, h_max, eps, int(k_max), rel_tol, zero_floor


def _scale_blocks(value, method, n):
    """None, or the block labels as an integer array of length n (relative method only)."""
    if value is None:
        return None
    if method != "relative":
        raise ValueError(f"scale_blocks is for the relative method, not {method!r}")
    labels = np.asarray(value)
    if labels.shape != (n,) or not np.issubdtype(labels.dtype, np.integer):
        raise ValueError(f"scale_blocks must be {n} integer labels, got {labels.dtype} "
                         f"of shape {labels.shape}")
    return labels


def isolate(theta_nominal, theta_hat, method="exhaustive", eps=0.05, k_max=5, *,
            rel_tol=0.2, zero_floor=0.1, scale_blocks=None) -> IsolationResult:
    """Isolate the parameters responsible for the difference between two parameter vectors.

    theta_nominal: the nominal (known good) parameters theta*_pa; theta_hat: the estimate
    (1-D, same length, finite; the nominal needs a non-zero entry).
    method: "exhaustive" (Algorithms 1-2), "fast" (exact, same flags, polynomial time) or
    "relative" (per-parameter test, uses rel_tol > 0 and zero_floor >= 0, each a number or
    an array of one tolerance per parameter: rel_tol is read where the nominal is non-zero,
    zero_floor where it is zero).
    scale_blocks: None (one common scale), or for "relative" an integer label per
    parameter: one scale fitted per block (``isolation.scales: per_block``,
    ``fdi_drake.fdi.isolation_relative``).
    eps: threshold on ||E|| (> 0; QS-FI methods).  k_max: largest fault set considered
    (integer >= 0; QS-FI searches levels up to min(k_max, n - 1)).
    Raises ValueError, with a one-line message naming the argument, on bad arguments.
    """
    x, h, x_max, h_max, eps, k_max, rel_tol, zero_floor = _validate(
        theta_nominal, theta_hat, method, eps, k_max, rel_tol, zero_floor)
    scale_blocks = _scale_blocks(scale_blocks, method, x.size)
    if method == "relative":
        return _isolate_relative(x, h, k_max, rel_tol, zero_floor, scale_blocks)
    problem = _Problem(x, h, eps, x_max, h_max)
    if method == "exhaustive":
        return _isolate_exhaustive(problem, k_max)
    return _isolate_fast(problem, k_max)


def relative_scale(theta_nominal, theta_hat, rel_tol=0.2, zero_floor=0.1) -> float:
    """The common scale s that the relative method fits between theta_hat and the nominal
    (theta_hat ~ s theta_nominal; 0 or non-finite when it cannot fit one)."""
    x, h, *_ = _validate(theta_nominal, theta_hat, "relative", 1.0, 0, rel_tol, zero_floor)
    return float(_relative_fit(x, h, rel_tol, zero_floor)[0])


def relative_scales(theta_nominal, theta_hat, rel_tol=0.2, zero_floor=0.1,
                    scale_blocks=None) -> np.ndarray:
    """Each parameter's scale in the relative method's test: `relative_scale` everywhere
    without `scale_blocks`, else its block's (`isolate`)."""
    x, h, *_ = _validate(theta_nominal, theta_hat, "relative", 1.0, 0, rel_tol, zero_floor)
    scale_blocks = _scale_blocks(scale_blocks, "relative", x.size)
    s = _relative_fit(x, h, rel_tol, zero_floor, scale_blocks)[0]
    return np.full(x.size, float(s)) if scale_blocks is None else s
