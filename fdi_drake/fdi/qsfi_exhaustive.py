"""QS-FI's ``exhaustive`` method: Algorithm 1, each level's C(n, k) subsets tested by a
compiled loop (`_isolate_exhaustive`), with the forms it is tested against: the same
test in numpy on chunks of subsets (`_isolate_exhaustive_chunked`) and Algorithms 1-2 as
a literal per-subset loop (`_exhaustive_reference`, the specification).
"""

from __future__ import annotations

import itertools
import math
from functools import lru_cache

import numpy as np
from numba import njit

from .isolation_result import IsolationResult, _fault, _no_fault, undecided
from .qsfi_subsets import _Problem, _union_of_kept

_CHUNK_ENTRIES = 1 << 20      # index entries per chunk of subsets in `exhaustive`
_CACHE_ENTRIES = 1 << 21      # combination arrays up to this size are cached per (n, k)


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
