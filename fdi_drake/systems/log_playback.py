"""A recorded log played back as Drake output ports, for ``fdi-drake analyze``."""

import numpy as np
from pydrake.systems.framework import BasicVector, LeafSystem

from ..fdi.interpolation import HermiteSpline


class LogPlayback(LeafSystem):
    """Outputs ``q`` (nq), ``v`` (nv) and ``xi`` (nu): a recorded log's samples (`log`
    has `t` (n,) and `q`, `v`, `xi` (n, width)), interpolated in time by a cubic Hermite
    spline (``fdi.interpolation.HermiteSpline``) and held outside the log. The log plays
    from t = 0 at its first sample (`start_time` is that sample's time stamp). Outputs
    depend on time only; no state, no inputs.
    """

    def __init__(self, log):
        super().__init__()
        t = np.ascontiguousarray(log.t, dtype=float)
        self.start_time = float(t[0])
        self._t = t - self.start_time
        # One spline over [q, v, xi]: the three ports are read at the same times, so the
        # last evaluation is kept (the outputs depend on time alone).
        self._spline = HermiteSpline(self._t, np.column_stack([log.q, log.v, log.xi]))
        self._last = (None, None)
        start = 0
        for name in ("q", "v", "xi"):
            width = np.shape(getattr(log, name))[1]
            self.DeclareVectorOutputPort(name, width, self._make_calc(start, start + width),
                                         prerequisites_of_calc={self.time_ticket()})
            start += width

    def _at(self, time):
        if self._last[0] != time:
            self._last = (time, self._spline(time))
        return self._last[1]

    def _make_calc(self, start, stop):
        def calc(context, output: BasicVector):
            output.SetFromVector(self._at(context.get_time())[start:stop])
        return calc
