"""The current fitted to a water track (``fdi_drake.fdi.current_fit``), numpy alone."""

import math

import numpy as np
import pytest

from fdi_drake.fdi import current_fit
from fdi_drake.models import get_model


def survey(model, rng, n, dt=0.1, current=(0.3, -0.2, 0.0), noise=0.02):
    """A vehicle turning through every heading at 1.5 m/s, its water track in a steady
    `current` with Gaussian noise of std `noise`."""
    t = dt * np.arange(n)
    q = np.zeros((n, model.nq))
    q[:, 5] = 2 * math.pi * t / 600.0          # one turn in 600 s
    q[:, 4] = 0.05 * np.sin(t / 30.0)           # and some pitch
    v = np.zeros((n, model.nv))
    v[:, 0] = 1.5
    v[:, 2] = 0.02 * np.sin(t / 7.0)
    v_water = np.array([model.relative_velocity(q[k], v[k], current) for k in range(n)])
    return t, q, v, v_water + noise * rng.normal(size=v_water.shape) * (np.arange(6) < 3)


def test_a_steady_current_is_found_and_the_noise_averaged_away():
    model = get_model("remus100")
    t, q, v, v_water = survey(model, np.random.default_rng(1), 6000)
    current = current_fit.fitted_current(model, t, q, v, v_water, 300.0)
    # 0.02 m/s per sample over ~6000 samples' memory: well under a millimetre per second
    assert np.abs(current[3000:] - [0.3, -0.2, 0.0]).max() < 0.002
    v_r = current_fit.water_velocity(model, t, q, v, v_water, 300.0)
    exact = np.array([model.relative_velocity(q[k], v[k], (0.3, -0.2, 0.0))
                      for k in range(len(t))])
    assert np.abs(v_r[3000:] - exact[3000:]).max() < 0.003
    assert np.abs(v_water[3000:] - exact[3000:]).std() > 0.005   # the water track is not
    # the fit's v_r is the model's relative velocity in the fitted current, sample by sample
    k = 4321
    np.testing.assert_allclose(v_r[k], model.relative_velocity(q[k], v[k], current[k]),
                               atol=1e-12)


def test_the_remus100_vertical_is_unseen_and_stays_zero():
    """Its model turns the current by the heading alone: a vertical current has no
    column, so it stays at zero and the heave through the water is the heave over ground."""
    model = get_model("remus100")
    phi = current_fit.current_columns(model, np.array([0, 0, 5.0, 0.1, 0.2, 0.7]))
    np.testing.assert_allclose(phi[:, 2], 0.0)
    t, q, v, v_water = survey(model, np.random.default_rng(2), 3000)
    current = current_fit.fitted_current(model, t, q, v, v_water, 300.0)
    np.testing.assert_array_equal(current[:, 2], 0.0)
    v_r = current_fit.water_velocity(model, t, q, v, v_water, 300.0)
    np.testing.assert_array_equal(v_r[:, 2], v[:, 2])


def test_the_fit_is_causal_and_forgets_over_its_time():
    """Changing later samples leaves earlier estimates alone; after a current step at a
    fixed heading the estimate moves 1 - exp(-dt / T) of the way (noise-free)."""
    model = get_model("uuv3dof")
    n, dt, fit_time = 4000, 0.1, 50.0
    t = dt * np.arange(n)
    q = np.zeros((n, model.nq))
    v = np.tile([1.0, 0.1, 0.0], (n, 1))
    before, after = np.array([0.2, 0.0]), np.array([-0.1, 0.05])
    current = np.where((t < 200.0)[:, None], before, after)
    v_water = np.array([model.relative_velocity(q[k], v[k], current[k]) for k in range(n)])
    fitted = current_fit.fitted_current(model, t, q, v, v_water, fit_time)
    np.testing.assert_allclose(fitted[1999], before, atol=1e-12)
    later = 200.0 + np.array([25.0, 50.0, 150.0])
    for elapsed in later:
        k = int(round(elapsed / dt)) - 1
        share = 1.0 - math.exp(-(t[k] - 199.9) / fit_time)
        np.testing.assert_allclose(fitted[k], before + share * (after - before), atol=2e-3)
    changed = v_water.copy()
    changed[3000:] += 1.0
    again = current_fit.fitted_current(model, t, q, v, changed, fit_time)
    np.testing.assert_array_equal(again[:3000], fitted[:3000])


@pytest.mark.parametrize("fit_time", [0.0, -1.0, float("nan")])
def test_a_fit_time_that_is_not_positive_is_refused(fit_time):
    model = get_model("uuv3dof")
    with pytest.raises(ValueError, match="fit_time must be > 0 s"):
        current_fit.fitted_current(model, [0.0, 0.1], np.zeros((2, 3)), np.zeros((2, 3)),
                                   np.zeros((2, 3)), fit_time)
