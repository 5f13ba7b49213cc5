"""Matrix-vector products for the models' numba kernels, without BLAS (numba's `@` needs
scipy, which fdi-drake does not depend on)."""

import numpy as np
from numba import njit


@njit(cache=True)
def matvec(a, x):
    """a @ x."""
    out = np.zeros(a.shape[0])
    for i in range(a.shape[0]):
        for j in range(x.shape[0]):
            out[i] += a[i, j] * x[j]
    return out


@njit(cache=True)
def tmatvec(a, x):
    """a.T @ x."""
    out = np.zeros(a.shape[1])
    for i in range(a.shape[0]):
        for j in range(a.shape[1]):
            out[j] += a[i, j] * x[i]
    return out
