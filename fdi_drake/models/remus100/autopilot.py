"""A depth and heading autopilot for the REMUS 100 and a survey mission like the shared
logs' (MODELS-REMUS100.md, "The recorded logs": heading legs every 120 s, depth changes
every 300 s between 5 and 40 m, propeller speed changes every 400 s between 700 and 1500
rpm). It drives the model's own plant when the project writes logs of that format with
faults and currents the shared logs do not have (``tools/remus100_twin_logs.py``): the
FDI is then judged under an autopilot's excitation, as on the shared logs, not a designed
one. Plain numpy; ``systems.autopilot`` runs it at 10 Hz.

The laws (NED, z down, pitch positive nose up; a positive rudder angle turns to
starboard, a positive stern-plane angle pitches the nose down, as the model's fins do):

    rudder = clip(k_psi wrap(psi_ref - psi) - k_r r, +-15 deg)
    theta_ref = clip(k_z (z - z_ref), +-theta_max)        (deeper: nose down)
    stern = clip(k_theta (theta - theta_ref) + k_q q, +-15 deg)
    rpm = the mission's

Each loop is a PD on the fin's effect at cruise speed (1.5 m/s: 0.82 rad/s^2 of yaw
acceleration per rad of rudder, 1.15 of pitch per rad of stern planes), so that yaw and
pitch settle in about 10 s with little overshoot; the rudder saturates in the larger
turns, as the shared logs' did (2-7 % of the time).
"""

import math
from dataclasses import dataclass

import numpy as np

FIN_LIMIT = math.radians(15.0)  # rad: both fins (MODELS-REMUS100.md)


@dataclass(frozen=True)
class Gains:
    """The autopilot's gains (module docstring)."""
    k_psi: float = 0.6      # rad of rudder per rad of heading error
    k_r: float = 1.5        # rad per rad/s of yaw rate
    k_z: float = 0.05       # rad of pitch reference per m of depth error
    theta_max: float = 0.3  # rad: the steepest dive or climb asked for
    k_theta: float = 1.0    # rad of stern planes per rad of pitch error
    k_q: float = 1.5        # rad per rad/s of pitch rate


def wrap(angle):
    """An angle (rad) in [-pi, pi)."""
    return (angle + math.pi) % (2.0 * math.pi) - math.pi


def commands(q, v, psi_ref, z_ref, rpm, gains: Gains = Gains()):
    """[rudder, stern, rpm] (rad, rad, rpm) from the measured q = [x, y, z, phi, theta, psi],
    v = [u, v, w, p, q, r] and the references."""
    g = gains
    rudder = np.clip(g.k_psi * wrap(psi_ref - q[5]) - g.k_r * v[5], -FIN_LIMIT, FIN_LIMIT)
    theta_ref = np.clip(g.k_z * (q[2] - z_ref), -g.theta_max, g.theta_max)
    stern = np.clip(g.k_theta * (q[4] - theta_ref) + g.k_q * v[4], -FIN_LIMIT, FIN_LIMIT)
    return np.array([rudder, stern, rpm], dtype=float)


@dataclass(frozen=True)
class Mission:
    """A survey mission's references, drawn once from `seed`: a heading uniform on the
    circle for each leg, a depth uniform in `depth_range` and a propeller speed uniform
    in `rpm_range` (rounded to whole rpm), each held for its period."""
    duration: float
    seed: int = 0
    heading_period: float = 120.0
    depth_period: float = 300.0
    rpm_period: float = 400.0
    depth_range: tuple[float, float] = (5.0, 40.0)
    rpm_range: tuple[float, float] = (700.0, 1500.0)

    def __post_init__(self):
        rng = np.random.default_rng(self.seed)
        legs = lambda period: int(self.duration // period) + 1  # noqa: E731
        object.__setattr__(self, "_headings",
                           rng.uniform(-math.pi, math.pi, legs(self.heading_period)))
        object.__setattr__(self, "_depths", rng.uniform(*self.depth_range,
                                                        legs(self.depth_period)))
        object.__setattr__(self, "_rpms", np.round(rng.uniform(*self.rpm_range,
                                                               legs(self.rpm_period))))

    def references(self, t):
        """(psi_ref, z_ref, rpm) at time t (s)."""
        def at(values, period):
            return float(values[min(int(t // period), len(values) - 1)])
        return (at(self._headings, self.heading_period), at(self._depths, self.depth_period),
                at(self._rpms, self.rpm_period))
