"""The 34 plant and actuator parameters of the 3-DOF UUV model and the paper's values.

theta_pa = [theta_M (4), theta_D1 (6), theta_D2 (6), theta_D3 (6), theta_G (3), theta_a (9)],
eqs. (10), (16)-(17), (19), (22)-(23) of the paper.
"""

import numpy as np

_DRAG_ENTRIES = ("11", "12", "13", "22", "23", "33")

PARAMETER_NAMES: tuple[str, ...] = (
    ("m11", "m12", "m22", "m33")
    + tuple(f"d{i}_{e}" for i in (1, 2, 3) for e in _DRAG_ENTRIES)
    + ("net_weight", "buoy_x", "buoy_z")  # m - rho V, r_cb,x rho V, r_cb,z rho V
    + tuple(f"a{r}{c}" for r in (1, 2, 3) for c in (1, 2, 3))  # row: body axis, column: thruster
)
NUM_PARAMETERS = len(PARAMETER_NAMES)
INDEX = {name: i for i, name in enumerate(PARAMETER_NAMES)}

#: Parameters that are >= 0 for any vehicle: the diagonals of M and of each D_i.
NON_NEGATIVE = tuple(INDEX[name] for name in (
    "m11", "m22", "m33", *(f"d{i}_{e}" for i in (1, 2, 3) for e in ("11", "22", "33"))))

# Slices of theta_pa by block.
SLICE_M = slice(0, 4)
SLICE_D = slice(4, 22)
SLICE_G = slice(22, 25)
SLICE_A = slice(25, 34)

GRAVITY = 9.81  # g_c, notes section 4


def _theta(m, d1, d2, d3, dry_mass, rho_vol, r_cb, alphas):
    """Parameter vector from the paper's physical description (Sec. V-C)."""
    r_cb = np.asarray(r_cb, dtype=float)
    theta_g = [dry_mass - rho_vol, r_cb[0] * rho_vol, r_cb[1] * rho_vol]
    # Thruster j at r_j pushing along u_j: force alpha_j u_j, torque alpha_j (r_x u_z - r_z u_x).
    positions = np.array([[-1.0, -1.0], [-1.0, 1.0], [1.0, 0.0]])
    directions = np.array([[1.0, 0.0], [1.0, 0.0], [0.0, 1.0]])
    a = np.empty((3, 3))
    for j, (r, u, k) in enumerate(zip(positions, directions, alphas)):
        a[0, j] = k * u[0]
        a[1, j] = k * u[1]
        a[2, j] = k * (r[0] * u[1] - r[1] * u[0])
    return np.concatenate([m, d1, d2, d3, theta_g, a.ravel()]).astype(float)


#: The plant's true parameters in the paper's study (printed with hats there; notes 4).
PAPER_TRUE = _theta(
    m=[1, 0, 1, 1],
    d1=[2, 0, 0, 2, 0, 2],
    d2=[3, 0, 0, 3, 0, 3],
    d3=[4, 0, 0, 4, 0, 4],
    dry_mass=1.0, rho_vol=0.8, r_cb=[1.0, 1.2], alphas=[5.0, 5.0, 5.0],
)

#: The estimator's initial parameters (D2, D3 as D1: notes 4).
PAPER_INITIAL_ESTIMATE = _theta(
    m=[1, 0, 1, 1],
    d1=[1, 0, 0, 1, 0, 1],
    d2=[1, 0, 0, 1, 0, 1],
    d3=[1, 0, 0, 1, 0, 1],
    dry_mass=1.1, rho_vol=0.8, r_cb=[1.0, 1.2], alphas=[1.0, 1.0, 1.0],
)


def from_overrides(base: np.ndarray, overrides: dict[str, float]) -> np.ndarray:
    """A copy of `base` with the named entries replaced."""
    theta = np.array(base, dtype=float)
    for name, value in overrides.items():
        theta[INDEX[name]] = value
    return theta
