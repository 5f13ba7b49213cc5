"""A tiny VehicleModel for the tests: a 1-DOF mass-damper with one thruster, to show that
no layer of fdi-drake assumes the 3-DOF vehicle.

    m vdot + d1 v + d2 |v| v = a xi,   theta = [m, d1, d2, a]

so W_pa(vdot, v, q, xi) = [vdot, v, |v| v, -xi] (no Coriolis term: A(v) = 0).
"""

import numpy as np

from fdi_drake.models import ParameterBlock, VehicleModel


class _MassDamperPlant(VehicleModel):
    """Everything of the mass-damper but its gains."""
    name = "mass_damper"
    nq = nv = nu = 1
    parameter_names = ("m", "d1", "d2", "a")
    blocks = (ParameterBlock("M", 0, 1, "mass"),
              ParameterBlock("D", 1, 3, "drag (linear, quadratic)"),
              ParameterBlock("a", 3, 4, "thruster gain"))
    q_labels, v_labels, xi_labels, current_labels = ("x",), ("u",), ("t1",), ("x",)
    theta_true = np.array([2.0, 0.5, 0.3, 4.0])
    theta_initial_estimate = np.array([2.0, 1.0, 1.0, 1.0])
    non_negative = (0, 1, 2)
    scale_indices = (0,)
    q0 = v0 = (0.0,)
    default_inputs = {"amplitude": [1.0], "frequency": [0.5], "phase": [0.0]}

    def w_mass(self, a):
        return np.array([[a[0]]], dtype=float)

    def coriolis_operator(self, v):
        return np.zeros((1, 1))

    def w_other(self, v, q, xi):
        return np.array([[v[0], abs(v[0]) * v[0], -xi[0]]], dtype=float)

    def mass_matrix(self, theta):
        return np.array([[theta[0]]], dtype=float)

    def acceleration(self, theta, q, v, xi, v_relative=None):
        m, d1, d2, a = theta
        u = v[0] if v_relative is None else v_relative[0]
        return np.array([(a * xi[0] - d1 * u - d2 * abs(u) * u) / m])

    def kinematics(self, q, v):
        return np.array([v[0]], dtype=float)

    def relative_velocity(self, q, v, current):
        return np.array([v[0] - current[0]])


class MassDamper(_MassDamperPlant):
    default_gains = {"alpha": 1.0, "gamma_M": 1.0, "gamma_D": 5.0, "gamma_a": 5.0}
    default_arm_time = 600.0  # s: a model that gives its own (NaturalMassDamper does not)


class NaturalMassDamper(_MassDamperPlant):
    """The mass-damper with its gains and arm time left out: ``models.natural_gains``
    gives the gains, a pilot run the arm time (``app.arm_pilot``)."""
    name = "natural_mass_damper"


MASS_DAMPER = MassDamper()

NATURAL_DAMPER = NaturalMassDamper()


class GuessedMassDamper(NaturalMassDamper):
    """The mass-damper whose values are guesses: its scenarios' nominals are latched."""
    name = "guessed_damper"
    trusted_values = False


GUESSED_DAMPER = GuessedMassDamper()
