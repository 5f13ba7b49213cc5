"""Parameter faults: the plant's true theta_pa(t) from its nominal value and a schedule.

A fault multiplies some parameters (`scale`) and/or adds to them (`offset`), abruptly or
along a linear ramp of `ramp` seconds (slow faults such as hull fouling). Faults compose
in time order: each acts on the parameters left by the ones before it.
"""

from dataclasses import dataclass, field

import numpy as np



@dataclass(frozen=True)
class ParameterFault:
    time: float
    scale: dict[str, float] = field(default_factory=dict)
    offset: dict[str, float] = field(default_factory=dict)
    ramp: float = 0.0

    def progress(self, t):
        """Fraction of the fault in effect at time t (0 before it, 1 once complete)."""
        if t < self.time:
            return 0.0
        if self.ramp <= 0.0 or t >= self.time + self.ramp:
            return 1.0
        return (t - self.time) / self.ramp


class FaultSchedule:
    """theta_pa(t) = the faults active at t applied, in order, to `theta_healthy`;
    `index` maps the faults' parameter names to positions (a model's ``index``)."""

    def __init__(self, index, theta_healthy, faults=()):
        self.theta_healthy = np.array(theta_healthy, dtype=float)
        n = len(index)
        if self.theta_healthy.shape != (n,):
            raise ValueError(f"theta_healthy must have {n} entries")
        self.faults = tuple(sorted(faults, key=lambda f: f.time))
        self._scale = np.ones((len(self.faults), n))
        self._offset = np.zeros((len(self.faults), n))
        for j, fault in enumerate(self.faults):
            for name, value in fault.scale.items():
                self._scale[j, index[name]] = value
            for name, value in fault.offset.items():
                self._offset[j, index[name]] = value
        # theta once the first j faults are complete, for j = 0..len(faults).
        self._settled = [self.theta_healthy]
        for j in range(len(self.faults)):
            self._settled.append(self._settled[-1] * self._scale[j] + self._offset[j])

    def event_times(self):
        """Times at which theta changes abruptly or a ramp starts or ends, sorted."""
        times = {f.time for f in self.faults}
        times |= {f.time + f.ramp for f in self.faults if f.ramp > 0.0}
        return sorted(times)

    def num_started(self, t):
        """How many faults have started by time t."""
        return sum(1 for f in self.faults if f.time <= t)

    def theta(self, t, num_started=None):
        """theta_pa at time t, counting only the first `num_started` faults if given."""
        if num_started is None:
            num_started = self.num_started(t)
        theta = self._settled[num_started]
        # Only a fault still on its ramp needs work; finished faults are precomputed.
        ramping = [j for j in range(num_started) if self.faults[j].progress(t) < 1.0]
        if not ramping:
            return theta
        theta = self._settled[ramping[0]]
        for j in range(ramping[0], num_started):
            r = self.faults[j].progress(t)
            theta = theta * (1.0 + (self._scale[j] - 1.0) * r) + self._offset[j] * r
        return theta
