"""A steady current fitted to a water track (``sensors.current_fit_time``).

A DVL measures the vehicle's velocity over the ground v (bottom track) and through the
water v_w (water track). The water track is the noisier of the two and each of its
samples' noise is its own (the REMUS 100's logs: 0.02 against 0.01 m/s), so feeding it
to the laws sample by sample puts that noise on every drag, lift and fin term. The
current c itself is steady in the world frame, and

    v - v_w = Phi(q) c + noise,    Phi(q) c = v - relative_velocity(q, v, c)

(the model's `relative_velocity`, linear in c), so the FDI fits c by exponentially
forgetting least squares over `fit_time` T, causally (sample k uses samples up to k):

    c_k = argmin_c  sum_{i <= k} exp(-(t_k - t_i) / T) |v_i - v_w,i - Phi(q_i) c|^2

and takes its velocity through the water as v_r = relative_velocity(q, v, c_k): the
water track's noise averaged away (T = 300 s at 10 Hz: 0.02 m/s / sqrt(6000)), v_r's
noise that of v, one noise in both (NS-AID compensates it so:
``nsaid_compensated_state_rates_water(shared_noise=True)``).

A current direction that Phi never moves (the REMUS 100's vertical: its model turns the
current by the heading alone) stays at zero: the normal equations are solved by
pseudo-inverse.
"""

import numpy as np

#: relative singular value below which a current direction counts as unseen
UNSEEN = 1e-9


def current_columns(model, q) -> np.ndarray:
    """Phi(q) (nv, nc): v - relative_velocity(q, v, c) = Phi(q) c for any v."""
    zero = np.zeros(model.nv)
    return np.column_stack([-model.relative_velocity(q, zero, e)
                            for e in np.eye(len(model.current_labels))])


def fitted_current(model, t, q, v, v_water, fit_time, columns=None) -> np.ndarray:
    """c_k (n, nc) for the samples `t` (n,), `q` (n, nq), `v` and `v_water` (n, nv):
    the module docstring's running fit, forgetting over `fit_time` s (> 0); `columns`:
    the samples' Phi (n, nv, nc), if already at hand."""
    if not fit_time > 0.0:
        raise ValueError(f"fit_time must be > 0 s, got {fit_time!r}")
    t = np.asarray(t, dtype=float)
    phi = (np.array([current_columns(model, x) for x in q]) if columns is None
           else np.asarray(columns, dtype=float))
    difference = np.asarray(v, dtype=float) - np.asarray(v_water, dtype=float)
    gram = np.einsum("kia,kib->kab", phi, phi)        # Phi' Phi per sample
    moment = np.einsum("kia,ki->ka", phi, difference)  # Phi' (v - v_w) per sample
    forget = np.exp(-np.diff(t) / fit_time)
    for k in range(1, len(t)):                        # the forgetting sums, in place
        gram[k] += forget[k - 1] * gram[k - 1]
        moment[k] += forget[k - 1] * moment[k - 1]
    return np.einsum("kab,kb->ka", np.linalg.pinv(gram, rcond=UNSEEN, hermitian=True), moment)



def water_velocity(model, t, q, v, v_water, fit_time) -> np.ndarray:
    """v_r (n, nv) = v_k - Phi(q_k) c_k: relative_velocity(q_k, v_k, c_k) with c_k the
    `fitted_current`."""
    phi = np.array([current_columns(model, x) for x in q])
    current = fitted_current(model, t, q, v, v_water, fit_time, columns=phi)
    return np.asarray(v, dtype=float) - np.einsum("kia,ka->ki", phi, current)


def fit_step(gram, moment, phi, difference, forget):
    """One sample of the running fit: (gram, moment) <- forget (gram, moment) +
    (Phi' Phi, Phi' (v - v_w)); `forget` = exp(-dt / T) (0 for the first sample)."""
    return forget * gram + phi.T @ phi, forget * moment + phi.T @ difference


def current_of(gram, moment) -> np.ndarray:
    """c from the running sums: the pseudo-inverse's solution (unseen directions 0)."""
    return np.linalg.pinv(gram, rcond=UNSEEN, hermitian=True) @ moment
