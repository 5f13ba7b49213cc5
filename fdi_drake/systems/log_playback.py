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
        for name in ("q", "v", "xi"):
            spline = HermiteSpline(self._t, getattr(log, name))
            self.DeclareVectorOutputPort(name, spline.values.shape[1], self._make_calc(spline),
                                         prerequisites_of_calc={self.time_ticket()})

    @staticmethod
    def _make_calc(spline):
        def calc(context, output: BasicVector):
            output.SetFromVector(spline(context.get_time()))
        return calc
