"""The nominal-model detector (MB-FD) as a Drake system, for any `VehicleModel`."""

import math

import numpy as np
from pydrake.systems.framework import BasicVector, LeafSystem

from ..fdi.detection import (
    DETECTION_FIELDS,
    INITIAL_DETECTION,
    Statistic,
    advance_streams,
    initial_statistic_state,
    restarts_at_arming,
    signals_of_streams,
    update_detection,
)
from ._events import declare_one_shot_update
from ._fast import continuous_state_array, input_array

_ARMED = DETECTION_FIELDS.index("armed")


class NominalModelDetector(LeafSystem):
    """MB-FD: the fault signals ||dv|| and ||dv_nominal|| against thresholds.

    A nominal observer (notes section 6) integrates the velocity under the nominal
    parameters with the estimator's correction, M* vnom_dot = tau* - C* v - D* v - G* -
    alpha M* (vnom - v): zero while the plant is nominal, persistent under a fault.
    Every `sample_period` s the signals go through the alarm logic of
    ``fdi_drake.fdi.detection`` (arming after `arm_time`, alarms held for `hold_time`).
    `statistic` (``fdi_drake.fdi.detection.Statistic``, default instantaneous) says what is
    thresholded: the norms themselves, or their windowed RMS or CUSUM.

    With `water_track`, the drag of the nominal observer acts on a measured velocity
    relative to the water (input ``v_water``), as the plant's does in a current.

    With `latch_time` (``detection.nominal: latched``: the arm time) the nominal is the
    vehicle's own: the observer runs on the estimate (input ``theta_hat``) until then,
    so that nothing jumps when it stops following it, and on the estimate of that
    instant from then on (the given nominal's zeros kept, as the isolator's latched
    nominal; W theta = 0's scale does not change the acceleration).

    Input ports: ``q`` (nq), ``v`` (nv), ``xi`` (nu), ``dv`` (nv, from the estimator);
    ``v_water`` (nv) with `water_track`; ``theta_hat`` (p) with `latch_time`.
    Output ports: ``dv_nominal`` = vnom - v (nv); ``fault_signals`` = the two
    thresholded values: instantaneous, [||dv||, ||dv_nominal||] now; rms and cusum, the
    statistic the last sample thresholded (state only, like ``detection``);
    ``detection`` (DETECTION_FIELDS: the latest onset times, NaN before any;
    last_*_exceed_time = last sample above the threshold); rms and cusum only:
    ``sampled_residuals`` = [dv, dv_nominal] as the last sample read them (2 nv, state
    only). A sensor draws its noise at the same instants as the detector samples and
    before it, so the residuals sampled differ from those logged at that instant: these
    are the ones to calibrate and replay the statistic on.
    Continuous state: vnom (nv). Discrete state: the detection vector; for rms and cusum
    the statistic's memory and the last sample (residuals, signals); with `latch_time`,
    [latched (0 or 1), the latched nominal (p)].
    """

    def __init__(self, model, theta_nominal, alpha, velocity_error_threshold,
                 nominal_error_threshold, arm_time, hold_time=30.0, sample_period=0.1,
                 v0=None, statistic=None, water_track=False, latch_time=None):
        super().__init__()
        self.model = model
        nv = model.nv
        v0 = model.v0 if v0 is None else v0
        self._theta = np.array(theta_nominal, dtype=float)  # the kernels' type
        self._alpha = float(alpha)
        self.thresholds = (float(velocity_error_threshold), float(nominal_error_threshold))
        self.arm_time, self.hold_time = float(arm_time), float(hold_time)
        self._q = self.DeclareVectorInputPort("q", model.nq)
        self._v = self.DeclareVectorInputPort("v", nv)
        self._xi = self.DeclareVectorInputPort("xi", model.nu)
        self._dv = self.DeclareVectorInputPort("dv", nv)
        self._v_water = self.DeclareVectorInputPort("v_water", nv) if water_track else None
        self._latch = None
        if latch_time is not None:
            p = model.num_parameters
            self._theta_hat = self.DeclareVectorInputPort("theta_hat", p)
            self._latched_entries = (self._theta != 0.0) * 1.0
            self._latch = self.DeclareDiscreteState(np.concatenate([[0.0], np.zeros(p)]))
            declare_one_shot_update(self, float(latch_time), self._latch_nominal)
        self.DeclareContinuousState(BasicVector(np.array(v0, dtype=float)))
        self._detection = self.DeclareDiscreteState(np.array(INITIAL_DETECTION))
        self.statistic = statistic if statistic is not None else Statistic()
        self._memory = None  # the instantaneous statistic has none: no state, no cost
        if self.statistic.kind != "instantaneous":
            self._memory = self.DeclareDiscreteState(
                np.array(initial_statistic_state(self.statistic)))
            self._last_sample = self.DeclareDiscreteState(np.zeros(2 * nv + 2))
        self.DeclarePeriodicDiscreteUpdateEvent(
            period_sec=sample_period, offset_sec=0.0, update=self._sample)
        # Narrow prerequisites: the signals are cached between the logger's publish and
        # the sample at the same instant, so `_sample` reads them instead of recomputing.
        v_and_state = {self.xc_ticket(), self.input_port_ticket(self._v.get_index())}
        self.DeclareVectorOutputPort("dv_nominal", nv, self._calc_dv_nominal,
                                     prerequisites_of_calc=v_and_state)
        if self._memory is None:
            self._fault_signals = self.DeclareVectorOutputPort(
                "fault_signals", 2, self._calc_signals, prerequisites_of_calc=v_and_state
                | {self.input_port_ticket(self._dv.get_index())})
        else:
            self.DeclareVectorOutputPort("fault_signals", 2, self._calc_sampled_signals,
                                         prerequisites_of_calc={self.xd_ticket()})
        self.DeclareStateOutputPort("detection", self._detection)  # in C++: logged each sample
        if self._memory is not None:
            self.DeclareVectorOutputPort("sampled_residuals", 2 * nv, self._calc_sampled_residuals,
                                         prerequisites_of_calc={self.xd_ticket()})

    def DoCalcTimeDerivatives(self, context, derivatives):
        q, v = input_array(self._q, context), input_array(self._v, context)
        xi, v_obs = input_array(self._xi, context), continuous_state_array(context)
        theta = self._theta if self._latch is None else self._observer_theta(context)
        if self._v_water is None:
            rates = self.model.observer_acceleration(theta, self._alpha, q, v, xi, v_obs)
        else:
            rates = self.model.observer_acceleration_water(
                theta, self._alpha, q, v, input_array(self._v_water, context), xi, v_obs)
        derivatives.SetFromVector(rates)

    def _observer_theta(self, context):
        """The latched nominal once latched, the live estimate before."""
        latch = context.get_discrete_state(self._latch).value()
        if latch[0] == 1.0:
            return np.array(latch[1:])
        return np.array(input_array(self._theta_hat, context))

    def _latch_nominal(self, context, discrete_state):
        discrete_state.get_mutable_vector(self._latch).SetFromVector(np.concatenate(
            [[1.0], self._latched_entries * input_array(self._theta_hat, context)]))

    def _dv_nominal(self, context):
        return continuous_state_array(context) - input_array(self._v, context)

    def _calc_dv_nominal(self, context, output: BasicVector):
        output.SetFromVector(self._dv_nominal(context))

    def _residuals(self, context):
        return (input_array(self._dv, context).tolist(), self._dv_nominal(context).tolist())

    def _calc_signals(self, context, output: BasicVector):
        # sqrt(x . x): what np.linalg.norm computes for a vector, without its overhead.
        dv, dv_nominal = input_array(self._dv, context), self._dv_nominal(context)
        output.SetFromVector(np.array([math.sqrt(dv.dot(dv)),
                                       math.sqrt(dv_nominal.dot(dv_nominal))]))

    def _calc_sampled_signals(self, context, output: BasicVector):
        residuals = 2 * self.model.nv
        output.SetFromVector(context.get_discrete_state(self._last_sample).value()[residuals:])

    def _calc_sampled_residuals(self, context, output: BasicVector):
        residuals = 2 * self.model.nv
        output.SetFromVector(context.get_discrete_state(self._last_sample).value()[:residuals])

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
