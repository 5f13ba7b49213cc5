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

Conventions shared by the QS-FI implementations here (`exhaustive`, `fast` and the literal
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

``exhaustive``  Algorithm 1/2 vectorised over all C(n, k) subsets per level.
``fast``        An exact polynomial-time method with the same flags (see ``_isolate_fast``).
``relative``    A per-parameter, scale-invariant test that also sees faults in parameters
                too small to move the QS-FI angle (see ``_isolate_relative``).
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass
from functools import cached_property, lru_cache

import numpy as np
from numba import njit

__all__ = ["IsolationResult", "METHODS", "UNEXPLAINED", "isolate", "relative_scale",
           "undecided", "unexplained"]

METHODS = ("exhaustive", "fast", "relative")
#: k of an "unexplained" report: a fault is detected but the method finds no fault set.
UNEXPLAINED = -2

_TWO_PI = 2.0 * math.pi
_CHUNK_ENTRIES = 1 << 20      # index entries per chunk of subsets in `exhaustive`
_CACHE_ENTRIES = 1 << 21      # combination arrays up to this size are cached per (n, k)
_CANCEL = 1e-6                # kept sums below this fraction of the totals are re-summed


@dataclass(frozen=True)
class IsolationResult:
    """Outcome of fault isolation.

    flags: int array of length n: -1 undecided, 0 healthy, k > 0 member of a k-parameter fault.
    k: size of the fault set; 0 = no fault; None = undecided; UNEXPLAINED (-2) = a detected
    fault that no fault set explains (``unexplained``; flags -1, since no parameter is
    shown healthy or faulty).

    As in Alg. 1, only the parameters removed by every passing subset of size k are flagged,
    so fewer than k (even none) are flagged when several fault sets explain the estimate.
    """

    flags: np.ndarray
    k: int | None

    def __post_init__(self):
        flags = np.array(self.flags, dtype=np.int64)
        if flags.ndim != 1:
            raise ValueError("flags must be a 1-D array")
        flags.setflags(write=False)
        object.__setattr__(self, "flags", flags)
        if self.k is not None:
            object.__setattr__(self, "k", int(self.k))

    def __eq__(self, other):
        if not isinstance(other, IsolationResult):
            return NotImplemented
        return self.k == other.k and np.array_equal(self.flags, other.flags)

    def __hash__(self):
        return hash((self.k, self.flags.tobytes()))

    @property
    def status(self) -> str:
        """"healthy", "fault", "undecided" or "unexplained"."""
        if self.k is None:
            return "undecided"
        if self.k == UNEXPLAINED:
            return "unexplained"
        return "healthy" if self.k == 0 else "fault"

    @property
    def faulty(self) -> np.ndarray:
        """Indices of the parameters flagged as faulty."""
        return np.flatnonzero(self.flags > 0)


def undecided(n: int) -> IsolationResult:
    """All flags -1, k None: no fault set of size <= k_max explains the estimate."""
    if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or n < 0:
        raise ValueError(f"n must be a non-negative integer, got {n!r}")
    return IsolationResult(np.full(int(n), -1, dtype=np.int64), None)


def no_fault(n: int) -> IsolationResult:
    """All flags 0, k 0: healthy."""
    return _no_fault(int(n))


def unexplained(n: int) -> IsolationResult:
    """All flags -1, k UNEXPLAINED: a fault was detected, but the method reports none."""
    return IsolationResult(undecided(n).flags, UNEXPLAINED)


@lru_cache(maxsize=16)
def _no_fault(n: int) -> IsolationResult:
    return IsolationResult(np.zeros(n, dtype=np.int64), 0)   # immutable, so shared


def _fault(good: np.ndarray, k: int) -> IsolationResult:
    """Alg. 1 lines 13-15: flags[i_good] = 0, flags[i_bad] = k."""
    return IsolationResult(np.where(good, 0, k).astype(np.int64), k)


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


def isolate(theta_nominal, theta_hat, method="exhaustive", eps=0.05, k_max=5, *,
            rel_tol=0.2, zero_floor=0.1) -> IsolationResult:
    """Isolate the parameters responsible for the difference between two parameter vectors.

    theta_nominal: the nominal (known good) parameters theta*_pa; theta_hat: the estimate
    (1-D, same length, finite; the nominal needs a non-zero entry).
    method: "exhaustive" (Algorithms 1-2), "fast" (exact, same flags, polynomial time) or
    "relative" (per-parameter test, uses rel_tol > 0 and zero_floor >= 0, each a number or
    an array of one tolerance per parameter: rel_tol is read where the nominal is non-zero,
    zero_floor where it is zero).
    eps: threshold on ||E|| (> 0; QS-FI methods).  k_max: largest fault set considered
    (integer >= 0; QS-FI searches levels up to min(k_max, n - 1)).
    Raises ValueError, with a one-line message naming the argument, on bad arguments.
    """
    x, h, x_max, h_max, eps, k_max, rel_tol, zero_floor = _validate(
        theta_nominal, theta_hat, method, eps, k_max, rel_tol, zero_floor)
    if method == "relative":
        return _isolate_relative(x, h, k_max, rel_tol, zero_floor)
    problem = _Problem(x, h, eps, x_max, h_max)
    if method == "exhaustive":
        return _isolate_exhaustive(problem, k_max)
    return _isolate_fast(problem, k_max)


# --------------------------------------------------------------- literal reference (tests)
def _exhaustive_reference(theta_nominal, theta_hat, eps=0.05, k_max=5) -> IsolationResult:
    """Algorithms 1 and 2 as a literal per-subset loop (with the notes' corrections).

    Slow; it is the specification the vectorised methods are tested against.
    """
    x = np.asarray(theta_nominal, dtype=float)
    h = np.asarray(theta_hat, dtype=float)
    n = x.size

    def passes(keep):
        q_star, q_hat = x[keep], h[keep]
        zero_star, zero_hat = not np.any(q_star != 0), not np.any(q_hat != 0)
        if zero_star and zero_hat:
            return True                                   # nothing left to disagree
        if zero_star or zero_hat:
            return 1.0 < eps                              # ||E|| = 1 by convention
        q_star = q_star / np.linalg.norm(q_star)          # Alg. 2 line 7
        q_hat = q_hat / np.linalg.norm(q_hat)
        E = (np.eye(q_star.size) - np.outer(q_star, q_star)) @ q_hat   # line 9
        return np.linalg.norm(E) < eps                    # line 10

    if passes(np.arange(n)):                              # k = 0: no fault
        return _no_fault(n)
    for k in range(1, min(k_max, n - 1) + 1):             # Alg. 1 line 6
        i_good = set()
        found = False
        for C in itertools.combinations(range(n), k):     # Alg. 2 line 3
            keep = [i for i in range(n) if i not in C]
            if passes(keep):
                found = True
                i_good.update(keep)                       # Alg. 2 line 12
        if found:
            good = np.zeros(n, dtype=bool)
            good[sorted(i_good)] = True
            return _fault(good, k)                        # ... and break
    return undecided(n)


# ------------------------------------------------------------------ shared subset test
def _pow2_scaled(v: np.ndarray, m: float) -> np.ndarray:
    """v (with m = max|v|), scaled exactly (by a power of two) to max|v| in [0.5, 1) if
    squares and products could overflow or underflow."""
    if m == 0.0 or 2.0 ** -100 < m < 2.0 ** 100:
        return v
    return np.ldexp(v, -math.frexp(m)[1])


class _Problem:
    """Per-call data of the QS-FI subset test ||E|| < eps, shared by exhaustive and fast.

    Both methods evaluate a subset through `passes`, so they compute bit-identical values.
    """

    def __init__(self, x: np.ndarray, h: np.ndarray, eps: float, x_max: float,
                 h_max: float):
        self.n = x.size
        self.eps2 = eps * eps
        # ||E|| does not change when either vector is scaled: rescale exactly if needed.
        x = self.x = _pow2_scaled(x, x_max)
        h = self.h = _pow2_scaled(h, h_max)
        self.zero_h = h_max == 0.0                        # (the nominal is never all zero)
        self.T = np.array((h @ h, x @ x, h @ x))          # totals over all coordinates
        # Kept sums (totals minus removed sums) below these are recomputed directly.
        self.cancel_h = _CANCEL * self.T[0]
        self.cancel_x = _CANCEL * self.T[1]

    @cached_property
    def W(self) -> np.ndarray:
        """Per-coordinate terms, rows h^2, x^2, h x (only needed beyond k = 0)."""
        x, h = self.x, self.h
        return np.stack((h * h, x * x, h * x))

    def passes_whole(self) -> bool:
        """k = 0: the whole vector."""
        if self.zero_h:
            return 1.0 < self.eps2                        # ||E|| = 1 by convention
        t_hh, t_xx, t_hx = self.T.tolist()
        return 1.0 - t_hx * t_hx / (t_xx * t_hh) < self.eps2

    def passes(self, drops: np.ndarray) -> np.ndarray:
        """Alg. 2 lines 4-10 for many subsets at once.

        drops: int array (k, rows); column r holds the k removed indices of subset r in
        increasing order.  Returns a bool array (rows,): ||E|| < eps on the kept coordinates,
        with ||E||^2 = 1 - S_hx^2 / (S_hh S_xx) over the kept coordinates.
        """
        W = self.W
        S = W.take(drops[0], axis=1)
        for c in range(1, drops.shape[0]):
            S += W.take(drops[c], axis=1)
        H, X, B = self.T[:, None] - S
        # Small kept sums: all-zero kept parts, or cancellation when the removed part dominates.
        bad = (H <= self.cancel_h) | (X <= self.cancel_x)
        if not np.count_nonzero(bad):
            return 1.0 - B * B / (X * H) < self.eps2
        rows = bad.nonzero()[0]
        den = X * H
        den[rows] = 1.0
        e2 = 1.0 - B * B / den
        e2[rows] = self._e2_direct(drops[:, rows])
        return e2 < self.eps2

    def _e2_direct(self, drops: np.ndarray) -> np.ndarray:
        """||E||^2 with the kept sums accumulated directly in index order (same value
        whichever batch a subset is in), and the conventions for all-zero kept parts."""
        n, rows = self.n, drops.shape[1]
        keep = np.ones((rows, n), dtype=bool)
        keep[np.arange(rows)[:, None], drops.T] = False
        acc = np.zeros((3, rows))
        for i in range(n):
            acc += np.where(keep[:, i], self.W[:, i:i + 1], 0.0)
        H, X, B = acc
        zero_h = (keep & (self.h != 0)).sum(axis=1) == 0
        zero_x = (keep & (self.x != 0)).sum(axis=1) == 0
        regular = (H > 0) & (X > 0) & ~zero_h & ~zero_x
        den = np.where(regular, X * H, 1.0)
        e2 = np.where(regular, 1.0 - B * B / den, 1.0)      # one part zero: ||E|| = 1
        return np.where(zero_h & zero_x, 0.0, e2)          # both zero: ||E|| = 0


def _union_of_kept(n: int, drops: np.ndarray, ok: np.ndarray):
    """(number of passing subsets, per-index count of passing subsets that remove it)."""
    sel = drops[:, ok]
    return sel.shape[1], np.bincount(sel.ravel(), minlength=n)


# -------------------------------------------------------------------------- exhaustive
@lru_cache(maxsize=32)
def _combinations(n: int, k: int) -> np.ndarray:
    """All k-subsets of range(n) as an int32 array (k, C(n, k)), lexicographic like
    itertools.combinations.  Built from the (n-1, k-1) table: subsets with first element a
    are a followed by the last C(n-a-1, k-1) rows of (that table + 1)."""
    total = math.comb(n, k)
    if k == 0:
        out = np.zeros((0, 1), dtype=np.int32)
    else:
        out = np.empty((k, total), dtype=np.int32)
        if total:
            sub = _combinations(n - 1, k - 1) + 1 if k > 1 else None
            pos = 0
            for a in range(n - k + 1):
                cnt = math.comb(n - a - 1, k - 1)
                out[0, pos:pos + cnt] = a
                if k > 1:
                    out[1:, pos:pos + cnt] = sub[:, sub.shape[1] - cnt:]
                pos += cnt
    out.setflags(write=False)
    return out


def _combination_chunks(n: int, k: int, max_cols: int):
    """Yield the k-subsets of range(n) (lexicographic) as (k, <= max_cols) int32 chunks."""
    total = math.comb(n, k)
    if total * k <= _CACHE_ENTRIES:
        table = _combinations(n, k)
        for start in range(0, total, max_cols):
            yield table[:, start:start + max_cols]
        return
    for a in range(n - k + 1):                            # k >= 2 here
        for sub in _combination_chunks(n - a - 1, k - 1, max_cols):
            chunk = np.empty((k, sub.shape[1]), dtype=np.int32)
            chunk[0] = a
            np.add(sub, a + 1, out=chunk[1:])
            yield chunk


@njit(cache=True)
def _exhaustive_level(W, T, cancel_h, cancel_x, eps2, h, x, k, removed):
    """Alg. 2 on every k-subset C of range(n), in lexicographic order: the number of
    passing subsets, and removed[i] += the number of passing subsets that remove i.

    The arithmetic of `_Problem.passes` per subset, in the same order (S = W[:, c0] +
    W[:, c1] + ..., kept sums T - S, re-summed directly in index order when they cancel),
    so it gives the same answers; compiled and with the removed sums built incrementally
    (one add per subset and level), it costs ~5 ns a subset where the chunked numpy form
    costs ~50 (C(34, 5) = 278 256 subsets at k = 5, every 10 s of the paper's study).
    """
    n = W.shape[1]
    idx = np.empty(k, np.int64)
    partial = np.empty((k, 3))  # partial[j] = sum of W[:, idx[0..j]]
    n_pass = 0
    level = 0
    idx[0] = -1
    while level >= 0:
        idx[level] += 1
        c = idx[level]
        if c > n - k + level:
            level -= 1
            continue
        if level == 0:
            partial[0, 0], partial[0, 1], partial[0, 2] = W[0, c], W[1, c], W[2, c]
        else:
            for r in range(3):
                partial[level, r] = partial[level - 1, r] + W[r, c]
        if level < k - 1:
            level += 1
            idx[level] = c
            continue
        hh = T[0] - partial[k - 1, 0]
        xx = T[1] - partial[k - 1, 1]
        hx = T[2] - partial[k - 1, 2]
        if hh <= cancel_h or xx <= cancel_x:  # `_Problem._e2_direct`
            hh, xx, hx = 0.0, 0.0, 0.0
            any_h, any_x = False, False
            j = 0
            for i in range(n):
                if j < k and idx[j] == i:
                    j += 1
                    continue
                hh += W[0, i]
                xx += W[1, i]
                hx += W[2, i]
                any_h = any_h or h[i] != 0.0
                any_x = any_x or x[i] != 0.0
            if not any_h and not any_x:
                e2 = 0.0                                   # both zero: ||E|| = 0
            elif hh > 0.0 and xx > 0.0 and any_h and any_x:
                e2 = 1.0 - hx * hx / (xx * hh)
            else:
                e2 = 1.0                                   # one part zero: ||E|| = 1
        else:
            e2 = 1.0 - hx * hx / (xx * hh)
        if e2 < eps2:
            n_pass += 1
            for j in range(k):
                removed[idx[j]] += 1
    return n_pass


def _isolate_exhaustive(p: _Problem, k_max: int) -> IsolationResult:
    """Algorithm 1, each level's subsets tested by the compiled `_exhaustive_level`."""
    n = p.n
    if p.passes_whole():
        return _no_fault(n)
    if n > 1:
        W = np.ascontiguousarray(p.W)
        x, h = np.ascontiguousarray(p.x, dtype=float), np.ascontiguousarray(p.h, dtype=float)
    for k in range(1, min(k_max, n - 1) + 1):
        removed = np.zeros(n, dtype=np.int64)
        n_pass = _exhaustive_level(W, p.T, p.cancel_h, p.cancel_x, p.eps2, h, x, k, removed)
        if n_pass:
            # i_good = union of complements: indices not removed by every passing subset.
            return _fault(removed < n_pass, k)
    return undecided(n)


def _isolate_exhaustive_chunked(p: _Problem, k_max: int) -> IsolationResult:
    """Algorithm 1 with Algorithm 2 evaluated in numpy on chunks of subsets (bounded
    memory): the vectorised form `_isolate_exhaustive` is tested against."""
    n = p.n
    if p.passes_whole():
        return _no_fault(n)
    for k in range(1, min(k_max, n - 1) + 1):
        n_pass, removed = 0, np.zeros(n, dtype=np.int64)
        for drops in _combination_chunks(n, k, max(1, _CHUNK_ENTRIES // k)):
            ok = p.passes(drops)
            if np.count_nonzero(ok):
                cnt, rem = _union_of_kept(n, drops, ok)
                n_pass += cnt
                removed += rem
        if n_pass:
            # i_good = union of complements: indices not removed by every passing subset.
            return _fault(removed < n_pass, k)
    return undecided(n)


# -------------------------------------------------------------------------------- fast
# For a kept set K, with h = theta_hat, x = theta_nominal and e = eps^2 <= 1,
#     ||E_K|| < eps  <=>  min_s sum_K (h_i - s x_i)^2 - e h_i^2 < 0,
# because the least-squares residual of h on x over K is |h_K|^2 ||E_K||^2.  Writing
# s = tan(phi/2) and multiplying by cos^2(phi/2) turns every term into a sinusoid on the
# circle (phi = pi is s = infinity):
#     g_i(phi) = a_i + b_i cos(phi) + c_i sin(phi),
#     a_i = ((1-e) h_i^2 + x_i^2)/2,  b_i = ((1-e) h_i^2 - x_i^2)/2,  c_i = -h_i x_i,
# and K passes iff sum_K g_i(phi) < 0 for some phi.  (Subsets whose kept nominal and
# estimate are both zero have sum 0 but pass by convention; they are handled apart.)
# For fixed phi the best K of size m = n - k keeps the m smallest g_i(phi), i.e. removes the
# k largest.  That top-k set only changes where two sinusoids cross, so the candidates are
# the top-k sets on the arcs between crossings; each candidate is then checked with the
# same closed-form test as `exhaustive`.  If any subset passes, the candidate at its phi
# passes too, so "no candidate passes" proves that no subset of size k passes.
#
# For the flags, index j is healthy iff some passing subset keeps j.  That is the same
# search with j forced into K (top-k among the other indices).  Both searches are
# restricted to arcs where a lower bound (the sum of the m smallest per-index minima over
# the arc) is negative; in practice this leaves a short arc around the true scale and
# prunes most levels k and most forced indices at once.  Only indices whose maximum on an
# arc reaches the k-th largest minimum there can be in the top k, so crossings are only
# computed among those; arcs where too many compete are split first.
_ARCS = 128             # uniform arcs of the circle used for the bounds


class _Sinusoids:
    """g_i(phi) = a_i + b_i cos(phi) + c_i sin(phi) = a_i + rho_i cos(phi - psi_i)."""

    def __init__(self, p: _Problem):
        w = 1.0 - p.eps2
        self.abc = np.array([[0.5 * w, 0.5, 0.0], [0.5 * w, -0.5, 0.0], [0.0, 0.0, -1.0]]) @ p.W
        a, b, c = self.abc
        rho = np.hypot(b, c)
        self.low, self.high = a - rho, a + rho           # min and max over the circle
        psi = np.arctan2(c, b)
        self.peak = np.mod(psi, _TWO_PI)                 # where g_i = a_i + rho_i
        self.trough = np.mod(psi + math.pi, _TWO_PI)     # where g_i = a_i - rho_i
        to_arc = _ARCS / _TWO_PI
        self.peak_arc = np.minimum((self.peak * to_arc).astype(np.intp), _ARCS - 1)
        self.trough_arc = np.minimum((self.trough * to_arc).astype(np.intp), _ARCS - 1)


class _Arcs:
    """Arcs of the circle that may contain a passing phi, with bound data per arc.

    lo, hi: exact min and max of each g_i over the arc; total: sum of lo; top[:, i]: the
    (i+1)-th largest lo, top_cs: cumulative sums of top (so the sum of the n-k smallest lo
    is total - top_cs[:, k-1]); kmin: smallest level k whose bound is below tol.
    """

    def __init__(self, lo_arc, hi_arc, lo, hi, total, top, top_cs, kmin):
        self.lo_arc, self.hi_arc, self.lo, self.hi = lo_arc, hi_arc, lo, hi
        self.total, self.top, self.top_cs, self.kmin = total, top, top_cs, kmin


_ARC_ENDS = np.arange(_ARCS + 1) * (_TWO_PI / _ARCS)
_ARC_BASIS = np.column_stack((np.ones(_ARCS + 1), np.cos(_ARC_ENDS), np.sin(_ARC_ENDS)))


def _prune(sin: _Sinusoids, n: int, kmax: int, tol: float) -> _Arcs:
    """Arcs where the sum of the n-k smallest per-arc minima is < tol for some k <= kmax.

    Elsewhere no subset of size <= kmax can pass (any n-k of the g_i sum to at least that
    bound).  The arcs are the uniform [j w, (j+1) w], w = 2 pi / _ARCS.
    """
    g = _ARC_BASIS @ sin.abc                             # g_i at the arc ends
    lo = np.minimum(g[:-1], g[1:])
    cols = np.arange(n)
    lo[sin.trough_arc, cols] = sin.low                   # an interior minimum
    total = lo.sum(axis=1)
    # Cheap screen first (the kmax largest sum to at most kmax * max), then the bound.
    arcs = (total - kmax * lo.max(axis=1) < tol).nonzero()[0]
    lo, total = lo[arcs], total[arcs]
    top = np.sort(lo, axis=1)[:, ::-1][:, :kmax + 1]
    top_cs = np.cumsum(top, axis=1)
    # Column k-1: the bound for level k (sum of the n-k smallest), monotone in k.
    feasible = (total[:, None] - top_cs[:, :kmax]) < tol
    keep = feasible[:, -1].nonzero()[0]
    arcs, feasible = arcs[keep], feasible[keep]
    kmin = np.where(feasible.any(axis=1), feasible.argmax(axis=1) + 1, kmax + 1)
    hi = np.maximum(g[arcs], g[arcs + 1])
    if arcs.size:                                        # interior maxima
        row = np.minimum(np.searchsorted(arcs, sin.peak_arc), arcs.size - 1)
        hit = (arcs[row] == sin.peak_arc).nonzero()[0]
        hi[row[hit], hit] = sin.high[hit]
    return _Arcs(_ARC_ENDS[arcs], _ARC_ENDS[arcs + 1], lo[keep], hi, total[keep],
                 top[keep], top_cs[keep], kmin)


@lru_cache(maxsize=64)
def _pairs(m: int):
    return np.triu_indices(m, 1)


def _unique_sets(sets: np.ndarray, n: int) -> np.ndarray:
    """Distinct rows of an int array (rows, k) with entries in range(n)."""
    k = sets.shape[1]
    if sets.shape[0] == 1 or not np.count_nonzero(sets != sets[0]):
        return sets[:1]
    if n ** k < 2 ** 62:
        codes = sets.astype(np.int64) @ (n ** np.arange(k, dtype=np.int64))
        _, first = np.unique(codes, return_index=True)
        return sets[first]
    return np.unique(sets, axis=0)


_U_MAX = 40            # arcs with more indices that may enter the top k are split ...
_SPLIT = 8             # ... into this many parts ...
_DEPTH = 4             # ... at most this many times


def _ranges(sin: _Sinusoids, lo_arc, hi_arc):
    """Exact min and max of every g_i over each arc (sorted, disjoint arcs): (arcs, n)."""
    ends = np.concatenate((lo_arc, hi_arc))
    g = np.column_stack((np.ones(ends.size), np.cos(ends), np.sin(ends))) @ sin.abc
    g0, g1 = g[:lo_arc.size], g[lo_arc.size:]
    lo, hi = np.minimum(g0, g1), np.maximum(g0, g1)
    for M, angle, value in ((lo, sin.trough, sin.low), (hi, sin.peak, sin.high)):
        row = np.searchsorted(lo_arc, angle, side="right") - 1
        hit = ((row >= 0) & (angle <= hi_arc[row])).nonzero()[0]
        M[row[hit], hit] = value[hit]
    return lo, hi


def _arc_bounds(lo, k, forced):
    """Per arc: a lower bound of sum_K g_i over kept sets K (|K| = n-k, containing `forced`
    if given), and a value <= the k-th largest g_i among the competitors anywhere on it."""
    top = np.sort(lo, axis=1)[:, ::-1][:, :k + 1]
    total = lo.sum(axis=1)
    top_k = top[:, :k].sum(axis=1)
    if forced is None:
        return total - top_k, top[:, k - 1]
    lo_j = lo[:, forced]
    bound = np.where(lo_j >= top[:, k - 1], total - top_k - top[:, k] + lo_j, total - top_k)
    return bound, top[:, k]


def _search(sin, k, n, lo_arc, hi_arc, lo, hi, tol, forced=None, kth=None) -> np.ndarray:
    """All top-k sets (k largest g_i; `forced` does not compete, it is kept) over phi in
    the arcs, where the bound is below tol.  Returns an int32 array (k, count).
    If `kth` (see `_arc_bounds`) is given, the arcs are known to be within the bound.

    Only indices whose maximum on an arc reaches the k-th largest there can be in the top k,
    and the top-k set only changes where two of those cross; arcs with many such indices
    are split first (their ranges shrink), so the crossings are computed on short pieces.
    """
    found = []
    for depth in range(_DEPTH + 1):
        if depth or kth is None:
            bound, kth = _arc_bounds(lo, k, forced)
            keep = (bound < tol).nonzero()[0]
            if not keep.size:
                break
            lo_arc, hi_arc, hi, kth = lo_arc[keep], hi_arc[keep], hi[keep], kth[keep]
        relevant = hi >= (kth - tol)[:, None]
        if forced is not None:
            relevant[:, forced] = False
        count = relevant.sum(axis=1)
        split = count > _U_MAX if depth < _DEPTH else np.zeros(count.size, dtype=bool)
        done = (~split).nonzero()[0]
        if done.size:
            found.append(_top_k_sets(sin, k, lo_arc[done], hi_arc[done], relevant[done],
                                     count[done]))
        split = split.nonzero()[0]
        if not split.size:
            break
        start, stop = lo_arc[split], hi_arc[split]
        parts = start[:, None] + ((stop - start) / _SPLIT)[:, None] * np.arange(_SPLIT + 1)
        parts[:, -1] = stop
        lo_arc, hi_arc = parts[:, :-1].ravel(), parts[:, 1:].ravel()
        lo, hi = _ranges(sin, lo_arc, hi_arc)
    if not found:
        return np.zeros((k, 0), dtype=np.int32)
    sets = _unique_sets(np.concatenate(found), n)
    return np.ascontiguousarray(sets.T, dtype=np.int32)


def _top_k_sets(sin, k, lo_arc, hi_arc, relevant, count) -> np.ndarray:
    """Top-k sets on every piece between crossings, per arc, from that arc's relevant
    indices (padded to a common width).  Returns an int array (sets, k), rows sorted."""
    width = int(count.max())
    if width == k and not np.count_nonzero(relevant != relevant[0]):
        return relevant[0].nonzero()[0].reshape(1, k)       # one set on every arc
    # Per arc, its relevant indices first, in increasing order.
    U = np.argsort(~relevant, axis=1, kind="stable")[:, :width]
    if width == k:
        return U
    iu, ju = _pairs(width)
    arc, pair = (ju < count[:, None]).nonzero()           # pairs present on each arc
    d = sin.abc[:, U[arc, iu[pair]]] - sin.abc[:, U[arc, ju[pair]]]
    r = np.hypot(d[1], d[2])
    with np.errstate(divide="ignore", invalid="ignore"):
        cosv = -d[0] / r
    cross = (np.abs(cosv) <= 1.0 + 1e-9).nonzero()[0]     # excludes r = 0 (nan or inf)
    base = np.arctan2(d[2, cross], d[1, cross])
    half = np.arccos(np.clip(cosv[cross], -1.0, 1.0))
    roots = np.mod(np.concatenate((base + half, base - half)), _TWO_PI)
    owner = np.concatenate((arc[cross], arc[cross]))
    inside = (roots >= lo_arc[owner]) & (roots <= hi_arc[owner])
    # Breakpoints per arc: its ends and the crossings inside; sample each piece's midpoint.
    arcs = np.arange(lo_arc.size)
    points = np.concatenate((lo_arc, hi_arc, roots[inside]))
    owner = np.concatenate((arcs, arcs, owner[inside]))
    order = np.lexsort((points, owner))
    points, owner = points[order], owner[order]
    same = owner[1:] == owner[:-1]
    phi = 0.5 * (points[1:] + points[:-1])[same]
    who = owner[1:][same]
    idx = U[who]
    coef = sin.abc[:, idx]
    g = coef[0] + np.cos(phi)[:, None] * coef[1] + np.sin(phi)[:, None] * coef[2]
    g[np.arange(width) >= count[who][:, None]] = -np.inf  # padding
    top = np.argpartition(g, width - k, axis=1)[:, width - k:]
    return np.sort(np.take_along_axis(idx, top, axis=1), axis=1)


def _isolate_fast(p: _Problem, k_max: int) -> IsolationResult:
    """Exact QS-FI (same flags as `exhaustive`) by a sweep over the scale factor.

    Polynomial: per level and per forced index at most O(n^2) crossings, each piece's top-k
    set found in O(n); in practice the bounds leave a few arcs and a handful of indices.
    Crossing angles are floating point, so a subset could be missed only if it were the
    best one solely on a piece narrower than rounding (a tie to ~1e-9).
    """
    n = p.n
    if p.passes_whole():
        return _no_fault(n)
    kmax = min(k_max, n - 1)
    if kmax < 1:
        return undecided(n)
    # eps > 1 always passes at k = 0, so here eps <= 1 and the reformulation holds.
    sin = _Sinusoids(p)
    tol = 1e-9 * max(float(np.max(np.abs(sin.high))), 1e-300)
    arcs = _prune(sin, n, kmax, tol)
    zero_both = (p.h == 0) & (p.x == 0)
    n_zero = int(np.count_nonzero(zero_both))
    k_first = min(int(arcs.kmin.min()) if arcs.kmin.size else kmax + 1, max(1, n - n_zero))
    for k in range(k_first, kmax + 1):
        # Subsets keeping only all-zero coordinates exist iff n - k <= n_zero; they pass.
        zero_rule = n - k <= n_zero
        on = (arcs.kmin <= k).nonzero()[0]
        if not on.size and not zero_rule:
            continue                                       # certified: nothing passes
        good = zero_both.copy() if zero_rule else np.zeros(n, dtype=bool)
        found = zero_rule
        if on.size:
            lo_arc, hi_arc = arcs.lo_arc[on], arcs.hi_arc[on]
            lo, hi = arcs.lo[on], arcs.hi[on]
            drops = _search(sin, k, n, lo_arc, hi_arc, lo, hi, tol, kth=arcs.top[on, k - 1])
            ok = p.passes(drops)
            if np.count_nonzero(ok):
                found = True
                cnt, rem = _union_of_kept(n, drops, ok)
                good |= rem < cnt
        if not found:
            continue
        # Indices not yet shown healthy: search again with each one forced to be kept.
        # Bound: the n-k smallest lo, or lo_j + the n-k-1 smallest if j is not among them.
        js = (~good).nonzero()[0]
        if on.size and js.size:
            top, top_cs, total = arcs.top[on], arcs.top_cs[on], arcs.total[on]
            lo_j = lo[:, js]
            bound = np.where(lo_j >= top[:, k - 1:k],
                             (total - top_cs[:, k])[:, None] + lo_j,
                             (total - top_cs[:, k - 1])[:, None])
            near = bound < tol
            for col in near.any(axis=0).nonzero()[0]:
                j = js[col]
                if good[j]:
                    continue
                sel = near[:, col]
                drops = _search(sin, k, n, lo_arc[sel], hi_arc[sel], lo[sel], hi[sel], tol,
                                forced=j, kth=top[sel, k])
                ok = p.passes(drops)
                if np.count_nonzero(ok):
                    cnt, rem = _union_of_kept(n, drops, ok)
                    good |= rem < cnt
        return _fault(good, k)
    return undecided(n)


# ---------------------------------------------------------------------------- relative
def _median(v: np.ndarray) -> float:
    m = v.size
    lo, hi = (m - 1) // 2, m // 2
    part = np.partition(v, (lo, hi))
    return 0.5 * (float(part[lo]) + float(part[hi]))


def _isolate_relative(x, h, k_max, rel_tol, zero_floor) -> IsolationResult:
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
    """
    n = x.size
    s, flagged = _relative_fit(x, h, rel_tol, zero_floor)
    if s == 0.0 or not math.isfinite(s):
        return undecided(n)
    bad = flagged(s)
    count = int(bad.sum())
    if count == 0:
        return _no_fault(n)
    if count > k_max:
        return undecided(n)
    return _fault(~bad, count)


def _relative_fit(x, h, rel_tol, zero_floor):
    """The relative method's common scale s (step 1) and its flag test `flagged(s)`."""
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
    s = _median(ratios)
    previous = None
    for _ in range(5):                                   # refit on the inliers until stable
        if s == 0.0:
            break
        inliers = ~flagged(s)[nonzero]
        if not inliers.any() or (previous is not None and np.array_equal(inliers, previous)):
            break
        s = float(np.mean(ratios[inliers]) if weights is None
                  else np.average(ratios[inliers], weights=weights[inliers]))
        previous = inliers
    return s, flagged


def relative_scale(theta_nominal, theta_hat, rel_tol=0.2, zero_floor=0.1) -> float:
    """The common scale s that the relative method fits between theta_hat and the nominal
    (theta_hat ~ s theta_nominal; 0 or non-finite when it cannot fit one)."""
    x, h, *_ = _validate(theta_nominal, theta_hat, "relative", 1.0, 0, rel_tol, zero_floor)
    return float(_relative_fit(x, h, rel_tol, zero_floor)[0])
