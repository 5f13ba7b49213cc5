"""The nominal-model detector (MB-FD) as a Drake system."""

import math

import numpy as np
from pydrake.systems.framework import BasicVector, LeafSystem

from ..detection import (
    DETECTION_FIELDS,
    INITIAL_DETECTION,
    Statistic,
    advance_streams,
    initial_statistic_state,
    restarts_at_arming,
    signals_of_streams,
    update_detection,
)
from ..models.uuv3dof.kernels import observer_acceleration

_ARMED = DETECTION_FIELDS.index("armed")


class NominalModelDetector(LeafSystem):
    """MB-FD: the fault signals ||dv|| and ||dv_nominal|| against thresholds.

    A nominal observer (notes section 6) integrates the velocity under the nominal
    parameters with the estimator's correction, M* vnom_dot = tau* - C* v - D* v - G* -
    alpha M* (vnom - v): zero while the plant is nominal, persistent under a fault.
    Every `sample_period` s the signals go through the alarm logic of
    ``fdi_drake.detection`` (arming after `arm_time`, alarms held for `hold_time`).
    `statistic` (``fdi_drake.detection.Statistic``, default instantaneous) says what is
    thresholded: the norms themselves, or their windowed RMS or CUSUM.

    Input ports: ``q``, ``v``, ``xi`` (3 each), ``dv`` (3, from the estimator).
    Output ports: ``dv_nominal`` = vnom - v (3); ``fault_signals`` = the two
    thresholded values: instantaneous, [||dv||, ||dv_nominal||] now; rms and cusum, the
    statistic the last sample thresholded (state only, like ``detection``);
    ``detection`` (DETECTION_FIELDS: the latest onset times, NaN before any;
    last_*_exceed_time = last sample above the threshold); rms and cusum only:
    ``sampled_residuals`` = [dv, dv_nominal] as the last sample read them (6, state
    only). A sensor draws its noise at the same instants as the detector samples and
    before it, so the residuals sampled differ from those logged at that instant: these
    are the ones to calibrate and replay the statistic on.
    Continuous state: vnom (3). Discrete state: the detection vector; for rms and cusum
    the statistic's memory and the last sample (residuals, signals).
    """

    def __init__(self, theta_nominal, alpha, velocity_error_threshold,
                 nominal_error_threshold, arm_time, hold_time=30.0, sample_period=0.1,
                 v0=(0.0, 0.0, 0.0), statistic=None):
        super().__init__()
        self._theta = np.array(theta_nominal, dtype=float)
        self._alpha = float(alpha)
        self.thresholds = (float(velocity_error_threshold), float(nominal_error_threshold))
        self.arm_time, self.hold_time = float(arm_time), float(hold_time)
        self._q = self.DeclareVectorInputPort("q", 3)
        self._v = self.DeclareVectorInputPort("v", 3)
        self._xi = self.DeclareVectorInputPort("xi", 3)
        self._dv = self.DeclareVectorInputPort("dv", 3)
        self.DeclareContinuousState(BasicVector(np.array(v0, dtype=float)))
        self._detection = self.DeclareDiscreteState(np.array(INITIAL_DETECTION))
        self.statistic = statistic if statistic is not None else Statistic()
        self._memory = None  # the instantaneous statistic has none: no state, no cost
        if self.statistic.kind != "instantaneous":
            self._memory = self.DeclareDiscreteState(
                np.array(initial_statistic_state(self.statistic)))
            self._last_sample = self.DeclareDiscreteState(np.zeros(6 + 2))
        self.DeclarePeriodicDiscreteUpdateEvent(
            period_sec=sample_period, offset_sec=0.0, update=self._sample)
        self.DeclareVectorOutputPort("dv_nominal", 3, self._calc_dv_nominal)
        if self._memory is None:
            # Narrow prerequisites: the value logged at a sample instant stays cached for
            # the sample's own update (`_sample` reads it), whatever xd did meanwhile.
            self._fault_signals = self.DeclareVectorOutputPort(
                "fault_signals", 2, self._calc_signals, prerequisites_of_calc={
                    self.xc_ticket(), self.input_port_ticket(self._v.get_index()),
                    self.input_port_ticket(self._dv.get_index())})
        else:
            self.DeclareVectorOutputPort("fault_signals", 2, self._calc_sampled_signals,
                                         prerequisites_of_calc={self.xd_ticket()})
        self.DeclareVectorOutputPort("detection", len(DETECTION_FIELDS), self._calc_detection,
                                     prerequisites_of_calc={self.xd_ticket()})
        if self._memory is not None:
            self.DeclareVectorOutputPort("sampled_residuals", 6, self._calc_sampled_residuals,
                                         prerequisites_of_calc={self.xd_ticket()})

    def DoCalcTimeDerivatives(self, context, derivatives):
        derivatives.SetFromVector(observer_acceleration(
            self._theta, self._alpha, self._q.EvalBasicVector(context).value(),
            self._v.EvalBasicVector(context).value(),
            self._xi.EvalBasicVector(context).value(),
            context.get_continuous_state_vector().value()))

    # These run at every log sample, twice (the sample and the logged fault_signals):
    # views of the context's vectors rather than the copies Eval and CopyToVector make.
    def _dv_nominal(self, context):
        return (context.get_continuous_state_vector().value()
                - self._v.EvalBasicVector(context).value())

    def _signals(self, context):
        # sqrt(x . x): what np.linalg.norm computes for a vector, at a third of the cost.
        dv, dv_nominal = self._dv.EvalBasicVector(context).value(), self._dv_nominal(context)
        return math.sqrt(dv.dot(dv)), math.sqrt(dv_nominal.dot(dv_nominal))

    def _calc_dv_nominal(self, context, output: BasicVector):
        output.SetFromVector(self._dv_nominal(context))

    def _residuals(self, context):
        return (self._dv.EvalBasicVector(context).value().tolist(),
                self._dv_nominal(context).tolist())

    def _calc_signals(self, context, output: BasicVector):
        output.SetFromVector(np.array(self._signals(context)))

    def _calc_sampled_signals(self, context, output: BasicVector):
        output.SetFromVector(context.get_discrete_state(self._last_sample).value()[6:])

    def _calc_sampled_residuals(self, context, output: BasicVector):
        output.SetFromVector(context.get_discrete_state(self._last_sample).value()[:6])

    def _calc_detection(self, context, output: BasicVector):
        output.SetFromVector(context.get_discrete_state(self._detection).value())

    def _sample(self, context, discrete_state):
        d = context.get_discrete_state(self._detection).CopyToVector()
        t = context.get_time()
        if self._memory is None:
            signals = self._fault_signals.Eval(context).tolist()
        else:
            memory = context.get_discrete_state(self._memory).value().tolist()
            if restarts_at_arming(self.statistic) and not d[_ARMED] and t >= self.arm_time:
                memory = initial_statistic_state(self.statistic)
            residuals = self._residuals(context)
            streams = advance_streams(self.statistic, memory, residuals)
            signals = signals_of_streams(streams)
            discrete_state.get_mutable_vector(self._memory).SetFromVector(np.array(memory))
            discrete_state.get_mutable_vector(self._last_sample).SetFromVector(
                np.array([*residuals[0], *residuals[1], *signals]))
        update_detection(d, t, signals, self.thresholds, self.arm_time, self.hold_time,
                         nominal_channels=None if self._memory is None else streams[1:])
        discrete_state.get_mutable_vector(self._detection).SetFromVector(d)
