"""NS-AID gains from a model's own scales, for a model that gives none.

With the observer's error settled to dv ~ -M^-1 W dtheta / alpha, parameter i's error
decays at about gamma_i sum_r E[W_ri^2] / (alpha m_r): its regressor column's power in
each row of W over that row's mass m_r (the diagonal of M). Per-parameter gains

    Gamma_i = gamma w_i,    w_i = 1 / (sum_r E[W_ri^2] / m_r)

then give every parameter the same nominal rate gamma / alpha, whatever its units
(a thrust coefficient, an inertia, a quadratic drag). `natural_gain_weights` measures
E[W_ri^2] along a short simulation of the plant under the model's `default_inputs`;
`natural_gains` is alpha 1 and one gamma of 0.3 for every block: the rule the worked
4-DOF example (examples/rov4dof) was built with, and on which its first run detects and
names a half-thrust fault. A model that leaves out `default_gains` gets both
(``VehicleModel.default_gains``, ``VehicleModel.gain_weights``).
"""

import numpy as np

NATURAL_ALPHA = 1.0   # the observer's gain: dv settles in about 1 s
NATURAL_GAMMA = 0.3   # each parameter's nominal rate gamma / alpha: 0.3 per s


def natural_gains(model) -> dict:
    """{"alpha": NATURAL_ALPHA, "gamma_<block>": NATURAL_GAMMA for every block}."""
    return {"alpha": NATURAL_ALPHA, **{b.gain_name: NATURAL_GAMMA for b in model.blocks}}


def natural_gain_weights(model, theta=None, duration=300.0, settle=50.0,
                         step=0.05) -> np.ndarray:
    """w_i = 1 / (sum_r E[W_ri^2] / m_r) (module docstring) along `duration` s of the
    plant (parameters `theta`, default the model's `theta_true`) under the model's
    `default_inputs` (sums of sinusoids when they are rows), from its `q0`, `v0`, after
    `settle` s; classical RK4 of `step` s. A parameter whose column stays 0 (the inputs
    never excite it) gets the geometric mean of its block's other weights, so that it
    still adapts when something does excite it. ValueError if the plant leaves finite
    values or no column is excited."""
    theta = np.asarray(model.theta_true if theta is None else theta, dtype=float)
    amplitude, frequency, phase = (np.atleast_2d(np.asarray(model.default_inputs[k], float))
                                   for k in ("amplitude", "frequency", "phase"))
    masses = np.abs(np.diag(np.asarray(model.mass_matrix(theta), dtype=float)))
    nq = model.nq

    def commands(t):
        return (amplitude * np.sin(frequency * t + phase)).sum(axis=0)

    def rates(t, x):
        xi = commands(t)
        return np.asarray(model.plant_rates(theta, x[:nq], x[nq:], xi), dtype=float), xi

    x = np.concatenate([np.asarray(model.q0, float), np.asarray(model.v0, float)])
    power, samples = np.zeros(model.num_parameters), 0
    with np.errstate(over="ignore", invalid="ignore"):  # an unbounded plant: said below
        for k in range(int(round((settle + duration) / step))):
            t = k * step
            k1, xi = rates(t, x)
            if t >= settle:
                w = np.asarray(model.regressor(k1[nq:], x[nq:], x[:nq], xi), dtype=float)
                power += (w ** 2 / masses[:, None]).sum(axis=0)
                samples += 1
            k2 = rates(t + step / 2, x + step / 2 * k1)[0]
            k3 = rates(t + step / 2, x + step / 2 * k2)[0]
            k4 = rates(t + step, x + step * k3)[0]
            x = x + step / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
            x[:nq] = model.normalize_q(x[:nq])
            if not (np.all(np.isfinite(x)) and np.all(np.isfinite(power))):
                raise ValueError(f"{model.name}: the plant left finite values at {t:g} s "
                                 "under its default_inputs: natural gain weights need a "
                                 "bounded motion")
    return weights_from_power(model, power, samples, "its default_inputs")


def weights_from_power(model, power, samples, source):
    """w_i = samples / power_i (module docstring; `power` the sum over `samples` states
    of sum_r W_ri^2 / m_r), a parameter never excited given its block's geometric mean.
    ValueError naming `source` (what moved the vehicle) if nothing is excited."""
    excited = power > 0.0
    if not excited.any():
        raise ValueError(f"{model.name}: {source} excite no column of W")
    weights = np.full(model.num_parameters, np.nan)
    weights[excited] = samples / power[excited]
    for block in model.blocks:
        own = weights[block.slice]
        known = own[np.isfinite(own)]
        fill = np.exp(np.mean(np.log(known))) if known.size else np.exp(
            np.mean(np.log(weights[excited])))
        own[~np.isfinite(own)] = fill
    return weights
