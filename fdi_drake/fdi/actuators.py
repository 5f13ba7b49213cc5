"""Thrusters that push differently in reverse: the command the model's thrust curve needs
to give a negative command's actual thrust.

A real thruster's reverse thrust is a fraction r (0.7-0.8 for propellers shaped for
forward thrust) of its forward thrust at the same |command|. With F_j the model's thrust
curve of input j (``VehicleModel.thrust_curve``), the plant's thrust at a negative command
x is r_j F_j(x); the plant's model only knows F_j, so the actuator stage hands it the
command x' with

    F_j(x') = r_j F_j(x)      (x < 0; x' = x for x >= 0).

x' is found once, at build time, on a uniform grid of commands in [-bound_j, 0] by
bisection on the curve's monotone branch (from 0 to its first extremum: the T200 curve
peaks at |xi| = 0.972 and falls slightly to 1; for r > 1 the branch is followed beyond
the commands' bound, up to r^2 times it), and linearly interpolated at run time: one
``np.interp`` per evaluation for all inputs. The map x -> x' is smooth, so interpolation
errs by O(grid step^2); `tests/test_plant_stage.py` states the thrust error for both
models' curves. A target beyond the branch's peak (r > 1 near full command) gets the
peak's command: a thruster cannot push harder than its curve.
"""

import numpy as np

#: Grid points per input on [-bound, 0].
GRID_POINTS = 2049
#: Bisection steps: 2^-60 of the command range, far below the interpolation error.
BISECTION_STEPS = 60
#: The map is x' = gain x (a homogeneous curve) when within this x the bound of it.
HOMOGENEOUS_TOLERANCE = 1e-12


def _monotone_branch_end(curve, grid):
    """Per input (columns), the index of the first extremum of |F| along `grid` (commands
    from 0 outwards, rows): where |F| stops growing."""
    magnitude = np.abs(curve(grid))
    growing = np.diff(magnitude, axis=0) > 0.0
    # the first non-growing step ends the branch; a branch growing throughout ends last
    ends = np.where(growing.all(axis=0), grid.shape[0] - 1, np.argmin(growing, axis=0))
    return ends


class ReverseThrust:
    """The command map x -> x' of the module docstring for `ratios` (nu, > 0) on commands
    within +-`bounds` (nu, > 0; `command_bounds`: a command below -bound, which the stage
    never sees, gets the shift x' - x of -bound), for the elementwise thrust `curve`
    (``VehicleModel.thrust_curve``).

    `negative_gains` (nu, or None): when the curve is homogeneous (linear: gain r; the
    signed square: sqrt(r)) the map is x' = gain x for x < 0, exactly, at any x."""

    def __init__(self, curve, ratios, bounds, grid_points=GRID_POINTS):
        self.ratios = np.asarray(ratios, dtype=float)
        self.bounds = np.asarray(bounds, dtype=float)
        nu = self.ratios.size
        if self.bounds.shape != (nu,) or not (np.all(self.ratios > 0)
                                              and np.all(self.bounds > 0)):
            raise ValueError("ratios and bounds: one positive number per input")
        # s in [-1, 0]: the command s * bound_j of input j (columns)
        s = np.linspace(-1.0, 0.0, grid_points)
        commands = np.outer(s, self.bounds)
        target = self.ratios * curve(commands)  # r_j F_j(x), rows of grid points
        # x' is searched on the curve's monotone branch within r^2 bound (r > 1 needs
        # more command; r^2 covers curves growing as fast as sqrt(|x|) or faster)
        reach = np.outer(s[::-1], self.bounds * np.maximum(1.0, self.ratios) ** 2)
        peak = reach[_monotone_branch_end(curve, reach), np.arange(nu)]
        # bisection of F_j(x') = target on [peak_j, 0], where F_j rises from F_j(peak_j)
        # < 0 to 0
        low = np.broadcast_to(peak, commands.shape).copy()  # F(low) <= target
        high = np.zeros_like(commands)
        for _ in range(BISECTION_STEPS):
            middle = 0.5 * (low + high)
            above = curve(middle) > target
            high = np.where(above, middle, high)
            low = np.where(above, low, middle)
        mapped = 0.5 * (low + high)  # = peak_j where the target is beyond its reach
        mapped[-1] = 0.0  # x = 0 exactly (bisection leaves ~1e-19)
        # A homogeneous curve (F(k x) = k^p F(x): linear, the 3-DOF's signed square) maps
        # x' = gain_j x exactly: a matrix gain, no table (the stage is then C++).
        gains = mapped[0] / commands[0]
        homogeneous = np.allclose(mapped, commands * gains, rtol=0.0,
                                  atol=HOMOGENEOUS_TOLERANCE * self.bounds)
        self.negative_gains = gains if homogeneous else None
        # one table for all inputs: input j's normalised grid shifted by 2 j, and x' - x
        # (0 at x = 0, so positive commands pass unchanged)
        self._offsets = 2.0 * np.arange(nu)
        self._keys = (s[:, None] + self._offsets).T.ravel()
        self._corrections = ((mapped - commands) / self.bounds).T.ravel()
        self._inverse_bounds = 1.0 / self.bounds

    def __call__(self, xi):
        """The commands the model's curve needs (nu): x' for x < 0, x otherwise."""
        xi = np.asarray(xi, dtype=float)
        # (in place, and no np.clip: this runs at every plant evaluation)
        s = np.minimum(xi * self._inverse_bounds, 0.0)
        np.maximum(s, -1.0, out=s)
        s += self._offsets
        correction = np.interp(s, self._keys, self._corrections)
        correction *= self.bounds
        correction += xi
        return correction


def command_bounds(amplitudes, limits=None):
    """The largest |command| (nu) the actuators can see: sum over the sinusoids of each
    input's |amplitude| (K x nu rows; a first-order lag or a hold never exceeds its input's
    bound), or its saturation `limit` when smaller."""
    bounds = np.abs(np.atleast_2d(np.asarray(amplitudes, dtype=float))).sum(axis=0)
    if limits is not None:
        bounds = np.minimum(bounds, np.asarray(limits, dtype=float))
    return np.where(bounds > 0.0, bounds, 1.0)  # an idle input: any bound maps 0 to 0
