"""The outcome of QS-FI and the relative method: :class:`IsolationResult` (flags and the
fault set's size k), and the constructors every method returns through (`undecided`,
`no_fault`, `unexplained`).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np

#: k of an "unexplained" report: a fault is detected but the method finds no fault set.
UNEXPLAINED = -2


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
