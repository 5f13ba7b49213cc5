"""The QS-FI subset test ||E|| < eps (Alg. 2 lines 4-10) that `exhaustive` and `fast`
share (``fdi_drake.fdi.qsfi_exhaustive``, ``fdi_drake.fdi.qsfi_fast``), so they see
bit-identical values for a subset; its conventions are ``fdi_drake.fdi.isolation``'s.
"""

from __future__ import annotations

import math
from functools import cached_property

import numpy as np

_CANCEL = 1e-6                # kept sums below this fraction of the totals are re-summed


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
