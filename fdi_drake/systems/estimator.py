"""The NS-AID estimator as a Drake system, for any `VehicleModel`."""

import numpy as np
from pydrake.common.containers import namedview
from pydrake.systems.framework import BasicVector, LeafSystem

from ..fdi.nsaid import EstimatorDiverged, NsAidGains, hold, robust_rates
from ._fast import continuous_state_array, input_array


def estimator_state_view(model):
    """NS-AID's continuous state [vhat, theta_hat] as a namedview: ``vhat_<label>`` and
    the parameter names."""
    return namedview(f"{model.name}_nsaid_state",
                     [f"vhat_{n}" for n in model.v_labels] + list(model.parameter_names))


class NsAidEstimator(LeafSystem):
    """Nullspace-based adaptive identifier, eqs. (24)-(30) as corrected in the notes, by
    the model's `nsaid_rates`.

    Input ports: ``q`` (nq), ``v`` (nv), ``xi`` (nu); ``v_water`` (nv) with `water_track`.
    Output ports: ``vhat`` (nv), ``theta_hat`` (p) (state only), ``dv`` = vhat - v (nv).
    Continuous state: [vhat, theta_hat] (`estimator_state_view`); vhat(0) should equal
    v(0) (paper Sec. V-B). With `gains.dead_zone`, `gains.leakage` or `gains.projection`
    set, theta_hat adapts by ``robust_rates`` (leaking towards the scaled `theta_hat0`).
    With `gains.velocity_noise_std`, the laws are the model's
    `nsaid_compensated_state_rates` (their mean bias under that noise in the measured v
    removed: ``fdi_drake.fdi.nsaid.noise_compensated_rates``). With `gains.held`, those
    parameters stay at their initial estimates (the free scale held: ``fdi.nsaid.hold``).
    `gains` defaults to the model's. With `water_track`, an input port ``v_water`` (nv):
    a measured velocity relative to the water (a DVL's water track), on which the drag
    of the laws acts (the model's `nsaid_state_rates_water`), as the plant's does in a
    current. `shared_water_noise`: that v_water is v less a fitted current
    (``fdi.current_fit``), so the noise compensation moves v and v_water together.
    """

    def __init__(self, model, theta_hat0=None, gains=None, vhat0=None, water_track=False,
                 shared_water_noise=False):
        super().__init__()
        self.model = model
        theta_hat0 = model.theta_initial_estimate if theta_hat0 is None else theta_hat0
        gains = NsAidGains.for_model(model) if gains is None else gains
        vhat0 = model.v0 if vhat0 is None else vhat0
        nv = self._nv = model.nv
        self.gains = gains.vector(model)  # a float64 array: the kernels' type
        # None keeps the paper's laws exactly (and their cost) when nothing robust is set.
        self._robust = ((float(gains.dead_zone), float(gains.leakage),
                         [float(x) for x in theta_hat0]) if gains.robust() else None)
        self._non_negative = model.non_negative if gains.projection else ()
        self._noise_std = (np.asarray(gains.velocity_noise_std, dtype=float)
                           if gains.compensates_noise() else None)
        self._held = tuple(int(i) for i in gains.held)
        self._q = self.DeclareVectorInputPort("q", model.nq)
        self._v = self.DeclareVectorInputPort("v", nv)
        self._xi = self.DeclareVectorInputPort("xi", model.nu)
        self._v_water = self.DeclareVectorInputPort("v_water", nv) if water_track else None
        self._shared_water_noise = bool(shared_water_noise)
        self.DeclareContinuousState(
            BasicVector(np.concatenate([vhat0, theta_hat0]).astype(float)))
        state_only = {self.xc_ticket()}
        self.DeclareVectorOutputPort("vhat", nv, self._calc_vhat, prerequisites_of_calc=state_only)
        self.DeclareVectorOutputPort("theta_hat", model.num_parameters, self._calc_theta_hat,
                                     prerequisites_of_calc=state_only)
        self.DeclareVectorOutputPort("dv", nv, self._calc_dv, prerequisites_of_calc={
            self.xc_ticket(), self.input_port_ticket(self._v.get_index())})

    def DoCalcTimeDerivatives(self, context, derivatives):
        x = continuous_state_array(context)
        v = input_array(self._v, context)
        q, xi = input_array(self._q, context), input_array(self._xi, context)
        try:  # the model checks the state is finite in the same (compiled) call
            if self._v_water is not None:
                rates = self._water_rates(context, q, v, xi, x)
            elif self._noise_std is None:
                rates = self.model.nsaid_state_rates(self.gains, q, v, xi, x)
            else:
                rates = self.model.nsaid_compensated_state_rates(self.gains, q, v, xi, x,
                                                                 self._noise_std)
        except EstimatorDiverged:
            raise EstimatorDiverged(
                f"NS-AID state is not finite at t = {context.get_time():.6g} s") from None
        if self._robust is not None:
            nv = self._nv
            rates = np.array(robust_rates(rates, nv, *self._robust, v.tolist(),
                                          x[:nv].tolist(), x[nv:].tolist(),
                                          self._non_negative))
        if self._held:  # the laws return a new array each call: held in place
            rates = hold(rates if type(rates) is np.ndarray else np.array(rates, dtype=float),
                         self._nv, self._held)
        derivatives.SetFromVector(rates)

    def _water_rates(self, context, q, v, xi, x):
        v_water = input_array(self._v_water, context)
        if self._noise_std is None:
            return self.model.nsaid_state_rates_water(self.gains, q, v, v_water, xi, x)
        return self.model.nsaid_compensated_state_rates_water(
            self.gains, q, v, v_water, xi, x, self._noise_std,
            shared_noise=self._shared_water_noise)

    def _calc_vhat(self, context, output: BasicVector):
        output.SetFromVector(continuous_state_array(context)[:self._nv])

    def _calc_theta_hat(self, context, output: BasicVector):
        output.SetFromVector(continuous_state_array(context)[self._nv:])

    def _calc_dv(self, context, output: BasicVector):
        output.SetFromVector(continuous_state_array(context)[:self._nv]
                             - input_array(self._v, context))
