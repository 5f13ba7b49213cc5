"""The QS-FI isolator as a Drake system."""

import math

import numpy as np
from pydrake.systems.framework import BasicVector, LeafSystem

from .. import isolation
from ..parameters import NUM_PARAMETERS
from ..settling import is_settled
from .detector import DETECTION_FIELDS

_NEVER_AGAIN = 1e12  # period of a one-shot "periodic" event, s
_LAST_EXCEED = DETECTION_FIELDS.index("last_velocity_exceed_time")


class QsFiIsolator(LeafSystem):
    """Quotient-space fault isolation (Algorithms 1-2, corrected per the notes), run as a
    periodic discrete update on theta_hat against the nominal theta*.

    The nominal is `theta_nominal` when given, else theta_hat latched at `latch_time`
    (until then every report is undecided). With `gate`, a report is made only while the
    estimator is settled (``fdi_drake.settling``), else it is undecided.

    Input ports: ``theta_hat`` (34); ``detection`` (from NominalModelDetector; only
    read by the gate).
    Output ports: ``flags`` (34: -1 undecided, 0 healthy, k member of a k-fault); ``k``
    (1: -1 undecided); ``report`` = [evaluation time, k, flags] (36, for logging);
    ``theta_nominal`` (34; NaN until latched).
    Discrete state: the report; the nominal; the recent estimates the gate compares.
    """

    def __init__(self, theta_nominal=None, *, method="exhaustive", eps=0.05, k_max=5,
                 period=10.0, latch_time=None, rel_tol=0.1, zero_floor=0.02,
                 gate=False, gate_window=50.0, gate_rate_tol=1e-3):
        super().__init__()
        if theta_nominal is None and latch_time is None:
            raise ValueError("QsFiIsolator needs theta_nominal or latch_time")
        self.method, self.eps, self.k_max = method, float(eps), int(k_max)
        self._options = dict(rel_tol=rel_tol, zero_floor=zero_floor)
        self.gate, self.gate_window, self.gate_rate_tol = gate, gate_window, gate_rate_tol
        self._theta_hat = self.DeclareVectorInputPort("theta_hat", NUM_PARAMETERS)
        self._detection = self.DeclareVectorInputPort("detection", len(DETECTION_FIELDS))

        report0 = np.concatenate([[math.nan, -1.0], np.full(NUM_PARAMETERS, -1.0)])
        self._report = self.DeclareDiscreteState(report0)
        nominal0 = (np.full(NUM_PARAMETERS, math.nan) if theta_nominal is None
                    else np.asarray(theta_nominal, dtype=float))
        self._nominal = self.DeclareDiscreteState(nominal0)
        # The gate compares theta_hat now with theta_hat one window ago: keep the last
        # ceil(window / period) evaluations' estimates, oldest first.
        self._history_len = max(1, math.ceil(gate_window / period)) if gate else 0
        if gate:
            self._history = self.DeclareDiscreteState(
                np.full(self._history_len * NUM_PARAMETERS, math.nan))
        self.DeclarePeriodicDiscreteUpdateEvent(
            period_sec=period, offset_sec=period, update=self._evaluate)
        if theta_nominal is None:
            self.DeclarePeriodicDiscreteUpdateEvent(
                period_sec=_NEVER_AGAIN, offset_sec=latch_time, update=self._latch)

        discrete = {self.xd_ticket()}
        self.DeclareVectorOutputPort("flags", NUM_PARAMETERS, self._calc_flags,
                                     prerequisites_of_calc=discrete)
        self.DeclareVectorOutputPort("k", 1, self._calc_k, prerequisites_of_calc=discrete)
        self.DeclareVectorOutputPort("report", 2 + NUM_PARAMETERS, self._calc_report,
                                     prerequisites_of_calc=discrete)
        self.DeclareVectorOutputPort("theta_nominal", NUM_PARAMETERS, self._calc_nominal,
                                     prerequisites_of_calc=discrete)

    def _latch(self, context, discrete_state):
        discrete_state.get_mutable_vector(self._nominal).SetFromVector(
            self._theta_hat.Eval(context))

    def _evaluate(self, context, discrete_state):
        t = context.get_time()
        theta_hat = np.array(self._theta_hat.Eval(context))
        nominal = context.get_discrete_state(self._nominal).CopyToVector()
        result = None
        if self.gate:
            history = context.get_discrete_state(self._history).CopyToVector().reshape(
                self._history_len, NUM_PARAMETERS)
            oldest = None if np.isnan(history[0, 0]) else history[0]
            last_exceed = self._detection.Eval(context)[_LAST_EXCEED]
            shifted = np.vstack([history[1:], theta_hat])
            discrete_state.get_mutable_vector(self._history).SetFromVector(shifted.ravel())
            if not is_settled(t, last_exceed, theta_hat, oldest, self.gate_window,
                              self.gate_rate_tol):
                result = isolation.undecided(NUM_PARAMETERS)
        if result is None and np.isnan(nominal[0]):
            result = isolation.undecided(NUM_PARAMETERS)  # nominal not latched yet
        if result is None:
            result = isolation.isolate(nominal, theta_hat, method=self.method, eps=self.eps,
                                       k_max=self.k_max, **self._options)
        k = -1.0 if result.k is None else float(result.k)
        discrete_state.get_mutable_vector(self._report).SetFromVector(
            np.concatenate([[t, k], result.flags]))

    def _calc_flags(self, context, output: BasicVector):
        output.SetFromVector(context.get_discrete_state(self._report).CopyToVector()[2:])

    def _calc_k(self, context, output: BasicVector):
        output.SetFromVector(context.get_discrete_state(self._report).CopyToVector()[1:2])

    def _calc_report(self, context, output: BasicVector):
        output.SetFromVector(context.get_discrete_state(self._report).CopyToVector())

    def _calc_nominal(self, context, output: BasicVector):
        output.SetFromVector(context.get_discrete_state(self._nominal).CopyToVector())
