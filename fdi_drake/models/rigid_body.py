"""Pieces of the 6-DOF regressors that every such model writes the same way."""

import numpy as np


def skew(a):
    """S(a): S(a) b = a x b."""
    return np.array([[0.0, -a[2], a[1]], [a[2], 0.0, -a[0]], [-a[1], a[0], 0.0]])


def symmetric_mass_columns(a, entries):
    """(len(a), len(entries)): M a = columns theta_M for a symmetric M whose entries (i, j)
    are theta_M in order; column (i, j) is a_j e_i + a_i e_j (a_i e_i if i = j)."""
    w = np.zeros((len(a), len(entries)))
    for k, (i, j) in enumerate(entries):
        w[i, k] += a[j]
        if i != j:
            w[j, k] += a[i]
    return w
