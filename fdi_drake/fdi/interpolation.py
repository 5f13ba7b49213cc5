"""Interpolation of sampled signals (a recorded log played back in continuous time)."""

import numpy as np
from numba import njit


def node_slopes(t, values, half_width=2):
    """dy/dt at every sample: the derivative of the Lagrange polynomial through the
    2 * half_width + 1 samples around it (fewer, one-sided, at the ends). With 5 points the
    slopes are O(dt^4), so `HermiteSpline` is O(dt^4) too."""
    t = np.asarray(t, dtype=float)
    values = np.asarray(values, dtype=float)
    n = len(t)
    width = min(2 * half_width + 1, n)
    slopes = np.empty_like(values)
    for k in range(n):
        lo = min(max(k - half_width, 0), n - width)
        nodes = t[lo:lo + width]
        x = t[k]
        weights = np.empty(width)
        for j in range(width):
            if lo + j == k:
                weights[j] = sum(1.0 / (x - nodes[m]) for m in range(width) if lo + m != k)
                continue
            w = 1.0 / (nodes[j] - x)
            for m in range(width):
                if m != j and lo + m != k:
                    w *= (x - nodes[m]) / (nodes[j] - nodes[m])
            weights[j] = w
        slopes[k] = weights @ values[lo:lo + width]
    return slopes


class HermiteSpline:
    """values(t) by the cubic Hermite spline through the samples with `node_slopes`:
    exact at the samples, error O(dt^4) between them for smooth signals (4e-6 for the
    paper's fastest command, sin(2 t), sampled at 0.1 s, where a linear hold would be off
    by (omega dt)^2 / 8 = 0.5 %, which biases the thrust estimates). Held at the ends."""

    def __init__(self, t, values):
        self.t = np.ascontiguousarray(t, dtype=float)
        self.values = np.ascontiguousarray(values, dtype=float)
        self.slopes = _fast_slopes(self.t, self.values)

    def __call__(self, time):
        return _hermite_at(self.t, self.values, self.slopes, float(time))


@njit(cache=True)
def _hermite_at(t, values, slopes, time):
    """The spline at `time` (compiled: a replay evaluates it at every derivative
    evaluation)."""
    n = t.shape[0]
    if time <= t[0]:
        return values[0].copy()
    if time >= t[n - 1]:
        return values[n - 1].copy()
    k = np.searchsorted(t, time, side="right") - 1
    h = t[k + 1] - t[k]
    s = (time - t[k]) / h
    s2 = s * s
    s3 = s2 * s
    return ((2 * s3 - 3 * s2 + 1) * values[k] + (s3 - 2 * s2 + s) * h * slopes[k]
            + (-2 * s3 + 3 * s2) * values[k + 1] + (s3 - s2) * h * slopes[k + 1])


def _fast_slopes(t, values):
    """`node_slopes` (5 points), vectorised over the interior samples: a day-long log has
    ~10^6 of them."""
    n = len(t)
    if n < 5:
        return node_slopes(t, values)
    slopes = np.empty_like(values)
    edge = list(range(2)) + list(range(n - 2, n))
    slopes[edge] = node_slopes(t[np.r_[0:5, n - 5:n]], values[np.r_[0:5, n - 5:n]])[[0, 1, 8, 9]]
    k = np.arange(2, n - 2)
    x = t[k]
    nodes = [t[k + o] for o in (-2, -1, 0, 1, 2)]
    total = np.zeros((len(k),) + values.shape[1:])
    for j, o in enumerate((-2, -1, 0, 1, 2)):
        if o == 0:
            w = sum(1.0 / (x - nodes[m]) for m in range(5) if m != 2)
        else:
            w = 1.0 / (nodes[j] - x)
            for m in range(5):
                if m != j and m != 2:
                    w = w * (x - nodes[m]) / (nodes[j] - nodes[m])
        total += (w[:, None] if values.ndim > 1 else w) * values[k + o]
    slopes[2:n - 2] = total
    return slopes
