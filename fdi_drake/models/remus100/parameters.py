"""The 27 plant and actuator parameters of the REMUS 100 and their published values.

theta_pa = [M (8), drag (7), restoring (4), rudder (2), stern planes (2), propeller (4)]
(/work/shared/MODELS-REMUS100.md: Fossen 2021, section 8.4.2; Allen, Vorus and Prestero
2000 for the propeller and drag). Every force coefficient here multiplies a regressor of
the velocity through the water and the (lagged, clipped) commands: `structure`.
"""

import math

import numpy as np

RHO = 1026.0                    # kg/m^3
LENGTH = 1.6                    # m (hull, for the cross-flow strips)
DIAMETER = 0.19                 # m
CROSS_FLOW_STRIPS = 20
FIN_LIMIT = math.radians(15.0)  # rad: rudder and stern planes saturate here
RPM_LIMIT = 1525.0              # propeller speed range 0..RPM_LIMIT (rpm)
X_FIN = -0.8                    # m: rudder and stern planes, behind the origin CO

#: (i, j) of the mass matrix's entries (0-based), each symmetric: the diagonal (rigid body
#: plus added mass) and the centre of gravity's couplings m z_g between surge and pitch
#: and between sway and roll (r_bg = (0, 0, z_g)). Lamb's added mass is diagonal.
MASS_ENTRIES = ((0, 0), (1, 1), (2, 2), (3, 3), (4, 4), (5, 5), (0, 4), (1, 3))

PARAMETER_NAMES: tuple[str, ...] = (
    "m11", "m22", "m33", "m44", "m55", "m66", "m15", "m24",
    # drag: linear damping of heave, roll, pitch, yaw; the hull as a wing (zero-lift drag
    # and lift, 1/2 rho S C_D0 and 1/2 rho S C_L_alpha); cross-flow drag (1/2 rho C_d B)
    "dl3", "dl4", "dl5", "dl6", "hull_drag", "hull_lift", "cross_flow",
    "net_weight", "moment_x", "moment_y", "moment_z",   # W - B, c = r_g W - r_b B
    # fins: force and moment per U^2 delta (the force's coefficient also gives the fin's
    # drag in surge, U^2 delta^2)
    "rudder_y", "rudder_n", "stern_z", "stern_m",
    # propeller, n in rev/s: thrust and roll torque per |n| n and per U_r |n|
    "prop_x1", "prop_x2", "prop_k1", "prop_k2",
)

SLICE_M = slice(0, 8)
SLICE_DRAG = slice(8, 15)
SLICE_G = slice(15, 19)
SLICE_RUDDER = slice(19, 21)
SLICE_STERN = slice(21, 23)
SLICE_PROP = slice(23, 27)
SLICE_ACT = slice(19, 27)


def published() -> np.ndarray:
    """theta_pa from MODELS-REMUS100.md's numbers."""
    m, z_g = 31.03, 0.02
    mass = [31.87, 60.47, 60.47, 0.158, 7.466, 7.454, m * z_g, -m * z_g]
    area_hull = 0.2128
    drag = [3.023, 0.589, 10.79, 7.454,
            0.5 * RHO * area_hull * 0.0560,       # hull zero-lift drag
            0.5 * RHO * area_hull * 0.266,        # hull lift per rad
            0.5 * RHO * 1.198 * DIAMETER]         # cross-flow, per m of hull
    weight = 304.4
    restoring = [0.0, 0.0, 0.0, z_g * weight]     # neutral; c = r_g W, r_b = 0 at CO
    fin_area = 2 * 0.00665
    rudder = -0.5 * RHO * fin_area * 0.5          # Y_r = rudder_y U_rh^2 delta_r
    stern = -0.5 * RHO * fin_area * 0.7           # Z_s = stern_z U_rv^2 delta_s
    fins = [rudder, X_FIN * rudder,                # yaw moment x_r Y_r
            stern, -X_FIN * stern]                 # pitch moment -x_s Z_s
    d, deduction, wake = 0.14, 0.1, 0.944         # propeller diameter, thrust deduction,
    kt0, kt_max, kq0, kq_max, j_max = 0.4566, 0.1798, 0.0700, 0.0312, 0.6632  # advance
    advance = wake / d                             # V_a / D per U_r
    propeller = [(1 - deduction) * RHO * d ** 4 * kt0,
                 (1 - deduction) * RHO * d ** 4 * (kt_max - kt0) / j_max * advance,
                 RHO * d ** 5 * kq0 / 10.0,
                 RHO * d ** 5 * (kq_max - kq0) / j_max * advance / 10.0]
    return np.array(mass + drag + restoring + fins + propeller, dtype=float)


TRUE = published()
