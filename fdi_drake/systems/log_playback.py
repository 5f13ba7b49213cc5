"""A recorded log played back as Drake output ports, for ``fdi-drake analyze``."""

import math

import numpy as np
from pydrake.systems.framework import BasicVector, LeafSystem

from ..fdi.interpolation import HermiteSpline


class LogPlayback(LeafSystem):
    """Outputs ``q`` (nq), ``v`` (nv) and ``xi`` (nu), and ``v_water`` (nv) when the log
    has a water-track velocity: a recorded log's samples (`log` has `t` (n,) and `q`,
    `v`, `xi`, `v_water` (n, width)), held outside the log. The log plays from
    t = 0 at its first sample (`start_time` is that sample's time stamp). Between samples:

    - `sample_period` None: a cubic Hermite spline (``fdi.interpolation.HermiteSpline``);
    - `sample_period` P (a log sampled every P s, as ``recorded_log.check_sampled`` checks):
      sample k from t = k P (Drake's periodic event times, the same floats) to the next,
      so a ``SampledSignal`` of period P behind it samples what the vehicle's did.

    Outputs depend on time only; no state, no inputs.
    """

    def __init__(self, log, sample_period=None):
        super().__init__()
        t = np.ascontiguousarray(log.t, dtype=float)
        self.start_time = float(t[0])
        self._t = t - self.start_time
        self.sample_period = None if sample_period is None else float(sample_period)
        # [q, v, xi] in one table: the three ports are read at the same times, so the last
        # evaluation is kept (the outputs depend on time alone).
        signals = ["q", "v", "xi"] + ([] if getattr(log, "v_water", None) is None
                                      else ["v_water"])
        samples = np.column_stack([getattr(log, name) for name in signals])
        if self.sample_period is None:
            self._spline = HermiteSpline(self._t, samples)
        else:
            self._samples = samples
        self._last = (None, None)
        start = 0
        for name in signals:
            width = np.shape(getattr(log, name))[1]
            self.DeclareVectorOutputPort(name, width, self._make_calc(start, start + width),
                                         prerequisites_of_calc={self.time_ticket()})
            start += width

    def _sample_index(self, time):
        """The k with k P <= time < (k + 1) P (products as Drake forms event times),
        within the log."""
        period = self.sample_period
        k = math.floor(time / period)
        if (k + 1) * period <= time:
            k += 1
        elif k * period > time:
            k -= 1
        return min(max(k, 0), len(self._samples) - 1)

    def _at(self, time):
        if self._last[0] != time:
            value = (self._spline(time) if self.sample_period is None
                     else self._samples[self._sample_index(time)])
            self._last = (time, value)
        return self._last[1]

    def _make_calc(self, start, stop):
        def calc(context, output: BasicVector):
            output.SetFromVector(self._at(context.get_time())[start:stop])
        return calc
