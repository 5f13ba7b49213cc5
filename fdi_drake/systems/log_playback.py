"""A recorded log played back as Drake output ports, for ``fdi-drake analyze``."""

import numpy as np
from pydrake.systems.framework import BasicVector, LeafSystem

from ..app.recorded_log import RecordedLog, cubic_hermite


class LogPlayback(LeafSystem):
    """Outputs ``q`` (nq), ``v`` (nv) and ``xi`` (nu): a RecordedLog's samples,
    interpolated in time by a cubic Hermite spline (``recorded_log.cubic_hermite``) and
    held outside the log. Outputs depend on time only; no state, no inputs.
    """

    def __init__(self, log: RecordedLog):
        super().__init__()
        self._t = np.ascontiguousarray(log.t, dtype=float)
        # Shift to the log's start, so a log that starts at t0 != 0 plays from t = 0.
        self.start_time = float(self._t[0])
        self._t = self._t - self.start_time
        self._signals = {name: np.ascontiguousarray(getattr(log, name), dtype=float)
                         for name in ("q", "v", "xi")}
        for name, values in self._signals.items():
            self.DeclareVectorOutputPort(
                name, values.shape[1], self._make_calc(values),
                prerequisites_of_calc={self.time_ticket()})

    def _make_calc(self, values):
        def calc(context, output: BasicVector):
            output.SetFromVector(cubic_hermite(self._t, values, context.get_time()))
        return calc
