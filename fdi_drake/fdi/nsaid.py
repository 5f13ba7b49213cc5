"""The NS-AID estimator's model-free parts: its gains, and the robust modification of its laws.

The laws are eqs. (24)-(30) re-derived from the Lyapunov function (33) for the plant as
written in (8) (notes, section 1), with psi2 built from the estimator's own vhat_dot
(notes, section 2), so that Vdot = -alpha dv^T M dv <= 0 and no acceleration is needed.
For any model they follow from the regressor's structure, written once in
``fdi_drake.models.base`` (module docstring, `reference_nsaid_rates`):

    M^ vhat_dot  = (the model's force under theta_hat at the measured v) - alpha M^ dv
    th_M_dot     = gamma_M (w_mass(v)^T A(v)^T dv + w_mass(dv)^T (vhat_dot + alpha dv))
    th_k_dot     = +gamma_k w_other(v, q, xi)[:, block k]^T dv      (every other block)

with dv = vhat - v; a model's `nsaid_rates` is their fast form (the 3-DOF's, eqs. (24)-
(30) with scalars, compiled: ``fdi_drake.models.uuv3dof.kernels``).

Robust adaptation (`robust_rates`, off by default): a dead zone scales the
theta_hat law by max(0, 1 - dead_zone / ||dv||), so adaptation stops while the velocity
error is at the noise level (continuous in dv, unlike a hard switch, which error-controlled
integration dislikes); leakage adds -leakage (theta_hat - s theta_hat0) with
s = theta_hat0.theta_hat / |theta_hat0|^2, i.e. towards the *scaled* initial estimate:
plain sigma-modification towards theta_hat0 would also pull the estimate's scale, which
the data cannot fix (W theta = 0 holds on a whole line), while this term is zero anywhere
on theta_hat0's line and only bounds the drift of the direction. Projection keeps the
parameters that are positive in any physical vehicle (the model's `non_negative`: for
the 3-DOF the mass and drag diagonals) from crossing zero: at theta_hat_i <= 0 an
outward rate is set to 0. Signs do not change with the free (positive) scale, so this
bound needs no knowledge of it, and it only removes terms that raise V while the plant's
theta_i >= 0.

Holding the scale (`NsAidGains.held`, off by default): W theta = 0 fixes theta only up to
its nullspace (the scale, and for the 3-DOF a second scale of the pitch row), and the laws
have no restoring term along it. On a plant that is not the model (a thruster lag of 0.3 s
the model lacks) the model error drives theta_hat along that free direction until a mass
entry reaches 0 and M^ turns singular: the run diverges (at 269 s on the noisy 3-DOF
study). Holding one parameter of each free scale at its initial estimate (the ones the
RLS and EKF baselines fix, the model's `scale_indices`) removes the direction without
changing the Lyapunov argument: the plant's parameters are then the point theta* of the
nullspace with those entries equal to their initial estimates, their dtheta_i is 0 at all
times, and Vdot = -alpha dv^T M* dv as before (M* the scaled plant mass matrix, positive
definite for positive scales). Nothing is lost for FDI: every test of QS-FI compares the
estimate with a scaled nominal, fitting the scale.

Noise compensation (`noise_compensated_rates`, off by default): with a measured
v_m = v + n, n zero-mean with independent channels of std sigma_i, the laws are biased.
They hold products of v_m with dv = vhat - v_m (w_other(v_m)^T dv: its linear-drag
column has E[v_m,i dv_i] = E[v_i dv_i] - sigma_i^2) and of dv with itself
(w_mass(dv)^T alpha dv): terms of second order in n whose mean does not vanish. On the
BlueROV2 at DVL-grade noise (0.01 m/s) they bias the estimate to a normalised error of
0.4-0.65 with the study's gains (0.013 noise-free). For a rate f(v_m) (vhat held: it
follows n only through alpha over a sample period, a few per cent),
E[f(v + n)] = f(v) + 1/2 sum_i sigma_i^2 d2f/dv_i^2 + O(sigma^4), and the second
difference of f at v_m +- sigma_i e_i is that term exactly for f of degree <= 3 in v_i.
So the compensated law

    f_c(v_m) = f(v_m) - 1/2 sum_i [f(v_m + sigma_i e_i) + f(v_m - sigma_i e_i) - 2 f(v_m)]

has E[f_c(v + n)] = f(v) to that order (errors-in-variables bias compensation, as in
bias-compensated least squares): the laws' mean is the noise-free law, along which the
Lyapunov function (33) decreases. It costs 2 nv more evaluations of the laws.
"""

import math
from dataclasses import dataclass, field

import numpy as np


class EstimatorDiverged(ArithmeticError):
    """The NS-AID state is no longer finite."""


@dataclass
class NsAidGains:
    """Adaptation gains of any model (paper Sec. V-C for the 3-DOF): alpha, one gamma per
    parameter block (``gamma_<block>``, `VehicleModel.gain_names`), and the robust terms."""
    alpha: float = 1.0
    gammas: dict[str, float] = field(default_factory=dict)  # gamma_<block> -> gain
    dead_zone: float = 0.0  # m/s; theta_hat stops adapting while ||dv|| is below this
    leakage: float = 0.0    # 1/s; pull of theta_hat towards the scaled initial estimate
    projection: bool = False  # keep the model's non_negative parameters >= 0
    # std of the measured v's noise per channel the laws are compensated for (empty: off)
    velocity_noise_std: tuple[float, ...] = ()
    # indices of theta_hat held at their initial estimates (one per free scale: module
    # docstring, "Holding the scale"); empty: every parameter adapts (the paper's laws)
    held: tuple[int, ...] = ()

    @classmethod
    def for_model(cls, model, **settings):
        """The model's default gains, with `settings` (alpha, gamma_<block>, dead_zone,
        leakage, projection) overriding them."""
        values = dict(model.default_gains)
        values.update(settings)
        robust = {k: values.pop(k) for k in ("dead_zone", "leakage", "projection",
                                             "velocity_noise_std", "held") if k in values}
        if "velocity_noise_std" in robust:
            robust["velocity_noise_std"] = tuple(float(x) for x in robust["velocity_noise_std"])
        if "held" in robust:
            robust["held"] = tuple(int(i) for i in robust["held"])
        alpha = values.pop("alpha")
        unknown = set(values) - set(model.gain_names)
        if unknown:
            raise ValueError(f"unknown gains for {model.name}: {', '.join(sorted(unknown))}")
        return cls(alpha=float(alpha), gammas={k: float(v) for k, v in values.items()},
                   **robust)

    def vector(self, model):
        """[alpha, gamma per block] in the model's order: what its `nsaid_rates` takes."""
        return model.gain_vector({"alpha": self.alpha, **self.gammas})

    def robust(self) -> bool:
        return self.dead_zone != 0.0 or self.leakage != 0.0 or self.projection

    def compensates_noise(self) -> bool:
        return any(sigma > 0.0 for sigma in self.velocity_noise_std)


def noise_compensated_rates(rates_at, v, noise_std):
    """The laws `rates_at(v)` (an array) at the measured `v`, with their mean bias under
    zero-mean noise of std `noise_std` (one per channel of v) removed (module docstring)."""
    v = np.asarray(v, dtype=float)
    rates = np.asarray(rates_at(v), dtype=float)
    correction = np.zeros_like(rates)
    for i, sigma in enumerate(noise_std):
        if sigma > 0.0:
            step = np.zeros_like(v)
            step[i] = sigma
            correction += (np.asarray(rates_at(v + step)) + np.asarray(rates_at(v - step))
                           - 2.0 * rates)
    return rates - 0.5 * correction


def robust_rates(rates, nv, dead_zone, leakage, theta_ref, v, vhat, theta_hat, non_negative=()):
    """The NS-AID `rates` [vhat_dot (nv), theta_hat_dot] with a dead zone, leakage and
    projection onto theta_hat_i >= 0 for i in `non_negative` (module docstring).

    vhat_dot keeps its law, so dv means the same; `theta_ref` is the initial estimate.
    """
    rates = list(rates)
    dv_norm = math.sqrt(sum((vhat[i] - v[i]) ** 2 for i in range(nv)))
    adapt = max(0.0, 1.0 - dead_zone / dv_norm) if dv_norm > 0.0 else 0.0 if dead_zone else 1.0
    if leakage:
        scale = (sum(r * h for r, h in zip(theta_ref, theta_hat))
                 / sum(r * r for r in theta_ref))
        theta_rates = [adapt * rate - leakage * (h - scale * r)
                       for rate, h, r in zip(rates[nv:], theta_hat, theta_ref)]
    else:
        theta_rates = [adapt * rate for rate in rates[nv:]]
    for i in non_negative:
        if theta_hat[i] <= 0.0 and theta_rates[i] < 0.0:
            theta_rates[i] = 0.0
    return rates[:nv] + theta_rates


def hold(rates, nv, held):
    """`rates` [vhat_dot (nv), theta_hat_dot] (an array, changed in place and returned)
    with the rates of the parameters `held` set to 0 (module docstring)."""
    for i in held:
        rates[nv + i] = 0.0
    return rates
