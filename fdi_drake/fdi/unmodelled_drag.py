"""A quadratic drag the model lacks: what a plant with `plant.unmodelled_drag` adds.

The plant's body force on axis i is -c_i |v_r,i| v_r,i (v_r the velocity relative to the
water: over ground in still water), so its acceleration gains

    vdot_extra = M(theta)^-1 (-c * |v_r| * v_r)

with M the plant's (faulted) mass matrix. Both models have a diagonal quadratic drag of this
form (3-DOF: d1_11, d2_22, d3_33; BlueROV2: dq_1..6), so the plant behaves as if those
true parameters were c higher; unlike `true_parameters`, the nominal (the FDI's reference,
``Scenario.theta_nominal``) does not move with it: a vehicle whose drag its published
parameters underestimate.
"""

import numpy as np


def unmodelled_drag_acceleration(mass_matrix, coefficients, v_relative) -> np.ndarray:
    """M^-1 (-c |v_r| v_r) (nv): the extra acceleration of coefficients c (nv, >= 0)."""
    v_relative = np.asarray(v_relative, dtype=float)
    force = -np.asarray(coefficients, dtype=float) * np.abs(v_relative) * v_relative
    return np.linalg.solve(np.asarray(mass_matrix, dtype=float), force)


class UnmodelledDrag:
    """`unmodelled_drag_acceleration` at every plant evaluation: M(theta)^-1 is computed
    once per theta (the plant's parameters change only at faults), so a call costs a few
    vector operations instead of a linear solve."""

    def __init__(self, coefficients, mass_matrix):
        self._negative = -np.asarray(coefficients, dtype=float)
        self._mass_matrix = mass_matrix  # theta -> M(theta), the model's
        self._theta_key = None
        self._inverse = None

    def acceleration(self, theta, v_relative) -> np.ndarray:
        key = np.asarray(theta, dtype=float).tobytes()
        if key != self._theta_key:
            self._inverse = np.linalg.inv(self._mass_matrix(theta))
            self._theta_key = key
        v_relative = np.asarray(v_relative, dtype=float)
        return self._inverse @ (self._negative * np.abs(v_relative) * v_relative)
