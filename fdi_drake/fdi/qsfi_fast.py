"""QS-FI's ``fast`` method: exact (the same flags as ``exhaustive``) in polynomial time,
by a sweep over the scale factor (`_isolate_fast`; the reformulation below).
"""

from __future__ import annotations

import math
from functools import lru_cache

import numpy as np

from .isolation_result import IsolationResult, _fault, _no_fault, undecided
from .qsfi_subsets import _Problem, _union_of_kept

_TWO_PI = 2.0 * math.pi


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
