"""The RLS and EKF baselines: their math, their systems, and what they estimate."""

import copy
from pathlib import Path

import numpy as np
import pytest

from fdi_drake.fdi import ekf
from fdi_drake.fdi.nsaid import robust_rates
from fdi_drake.models import reference_nsaid_rates
from fdi_drake.models.uuv3dof import MODEL, regressor_signals
from fdi_drake.fdi import rls
from fdi_drake.models.uuv3dof import dynamics as uuv3dof
from fdi_drake.systems.diagram import build_fdi_diagram, make_simulator
from fdi_drake.models.uuv3dof.parameters import INDEX, NUM_PARAMETERS, PAPER_INITIAL_ESTIMATE, PAPER_TRUE
from fdi_drake.app.run import simulate
from fdi_drake.config.scenario import (Scenario, ScenarioError, load_scenario, load_scenario_text,
                                    validate)
from fdi_drake.systems import EkfEstimator, NsAidEstimator, RlsEstimator

from _helpers import ports

Q = np.array([1.0, -2.0, 0.4])
V = np.array([0.3, -0.2, 0.5])
XI = np.array([0.8, -0.5, 0.3])
FIXED = [INDEX["m11"], INDEX["m33"]]
ROOT = Path(__file__).resolve().parents[1]


def normalised_error(theta_hat, truth):
    return np.linalg.norm(theta_hat / np.linalg.norm(theta_hat) - truth / np.linalg.norm(truth))




DVL_NOISE = {"q": [0.05, 0.05, 0.002], "v": [0.005, 0.005, 0.002]}  # issue 7


def run(method, duration, noise=None, **estimator):
    scenario = Scenario(duration=duration)
    if noise:
        scenario.sensors.noise_std.q, scenario.sensors.noise_std.v = noise["q"], noise["v"]
    scenario.estimator.method = method
    for name, value in estimator.items():
        setattr(scenario.estimator, name, value)
    validate(scenario)
    fdi = build_fdi_diagram(scenario)
    simulator = make_simulator(fdi, scenario)
    simulator.AdvanceTo(duration)
    return fdi, simulator, fdi.logs(simulator.get_context())


# ----------------------------------------------------------------- numpy: regressor, RLS


@pytest.mark.parametrize("trial", range(10))
def test_regressor_from_signals_is_the_regressor(trial):
    rng = np.random.default_rng(trial)
    vdot, v, q, xi = rng.normal(size=(4, 3))
    np.testing.assert_allclose(
        regressor_signals.regressor_from_signals(vdot, regressor_signals.regressor_signals(v, q, xi)),
        uuv3dof.regressor(vdot, v, q, xi), atol=1e-14)


def test_the_pitch_row_has_a_scale_of_its_own_in_the_paper_plant():
    # Why the baselines fix a second parameter: scaling the pitch-only block of the
    # paper's truth keeps W theta = 0, so one fixed parameter leaves a free direction.
    rng = np.random.default_rng(5)
    pitch = [INDEX[name] for name in MODEL.pitch_only]
    scaled = PAPER_TRUE.copy()
    scaled[pitch] *= 0.25
    for _ in range(5):
        q, v, xi = rng.normal(size=(3, 3))
        vdot = np.array(uuv3dof.acceleration(PAPER_TRUE, q, v, xi))
        w = uuv3dof.regressor(vdot, v, q, xi)
        np.testing.assert_allclose(w @ scaled, 0.0, atol=1e-12)
    # ... which m12 != 0 ties again (the Coriolis term then reaches the pitch row).
    tied = PAPER_TRUE.copy()
    tied[INDEX["m12"]] = 0.3
    vdot = np.array(uuv3dof.acceleration(tied, Q, V, XI))
    skewed = tied.copy()
    skewed[pitch] *= 0.25
    assert np.abs(uuv3dof.regressor(vdot, V, Q, XI) @ skewed).max() > 1e-3


def test_fixed_parameters_split_and_insert():
    theta = np.arange(1.0, NUM_PARAMETERS + 1.0)
    w = np.random.default_rng(3).normal(size=(3, NUM_PARAMETERS))
    y, phi = rls.split_fixed(w, FIXED, theta[FIXED])
    free = np.delete(theta, FIXED)
    np.testing.assert_allclose(phi @ free - y, w @ theta, atol=1e-12)
    np.testing.assert_array_equal(rls.with_fixed(free, FIXED, theta[FIXED]), theta)


def test_rls_recovers_a_linear_model_and_forgets():
    rng = np.random.default_rng(4)
    truth = rng.normal(size=5)
    theta, cov = np.zeros(5), 1e8 * np.eye(5)  # a weak prior: the data decide
    for _ in range(40):
        phi = rng.normal(size=(3, 5))
        theta, cov = rls.rls_update(theta, cov, phi @ truth, phi, 1.0)
    np.testing.assert_allclose(theta, truth, atol=1e-4)
    # With forgetting, a change of the truth is tracked; without it, barely.
    changed = truth + 1.0
    tracked, stuck = (theta, cov), (theta, cov)
    for _ in range(200):
        phi = rng.normal(size=(3, 5))
        tracked = rls.rls_update(*tracked, phi @ changed, phi, 0.9)
        stuck = rls.rls_update(*stuck, phi @ changed, phi, 1.0)
    np.testing.assert_allclose(tracked[0], changed, atol=1e-6)
    assert np.abs(stuck[0] - changed).max() > np.abs(tracked[0] - changed).max()


# ----------------------------------------------------------------- numpy: EKF


@pytest.mark.parametrize("trial", range(10))
def test_ekf_jacobians_match_finite_differences(trial):
    rng = np.random.default_rng(50 + trial)
    theta = PAPER_INITIAL_ESTIMATE + 0.2 * rng.normal(size=NUM_PARAMETERS)
    q, v, xi = rng.normal(size=(3, 3))
    vdot, d_v, d_theta = ekf.acceleration_jacobians(MODEL, theta, q, v, xi)
    np.testing.assert_allclose(vdot, uuv3dof.acceleration(theta, q, v, xi))
    h = 1e-6

    def central(f, x, i):
        e = np.zeros(len(x))
        e[i] = h
        return (np.array(f(x + e)) - np.array(f(x - e))) / (2 * h)

    fd_theta = np.column_stack([central(lambda t: uuv3dof.acceleration(t, q, v, xi), theta, i)
                                for i in range(NUM_PARAMETERS)])
    fd_v = np.column_stack([central(lambda u: uuv3dof.acceleration(theta, q, u, xi), v, i)
                            for i in range(3)])
    np.testing.assert_allclose(d_theta, fd_theta, atol=1e-7)
    np.testing.assert_allclose(d_v, fd_v, atol=1e-7)


def test_ekf_update_moves_nothing_without_innovation_and_corrects_with_it():
    free = np.delete(PAPER_TRUE, FIXED)
    cov = ekf.initial_covariance(len(free), 0.01, [1e-3] * 3)
    args = (Q, V, XI, FIXED, PAPER_TRUE[FIXED], 0.1, 1e-2, 1e-3, np.full(3, 1e-3))
    v_post, theta, p = ekf.ekf_update(MODEL, V, free, cov, *args)
    np.testing.assert_allclose(v_post, V, atol=1e-15)
    np.testing.assert_allclose(theta, free, atol=1e-15)
    assert np.all(np.linalg.eigvalsh(p) > 0)
    # A prior 0.01 off: the posterior v moves most of the way to the measurement.
    v_post, theta, _ = ekf.ekf_update(MODEL, V + 0.01, free, cov, *args)
    assert np.abs(v_post - V).max() < 0.002 and np.abs(theta - free).max() > 0


def test_parameter_scales_are_sizes_and_zero_entries_take_their_blocks_at_their_order(
        mass_damper):
    theta = np.array([2.0, 0.0, 0.3, 4.0])       # mass, drag block (d1 zero, d2), gain
    # Non-zero entries: their size; the zero d1: its block's RMS of non-zero entries (0.3).
    np.testing.assert_allclose(ekf.parameter_scales(mass_damper, theta), [2.0, 0.3, 0.3, 4.0])
    # With weights (a size squared per entry) d2 is twice d1's dimension: d1 gets half.
    weighted = type("Weighted", (type(mass_damper),),
                    {"gain_weights": np.array([1.0, 1.0, 4.0, 1.0])})()
    np.testing.assert_allclose(ekf.parameter_scales(weighted, theta), [2.0, 0.15, 0.3, 4.0])
    with pytest.raises(ValueError, match="d1's block is all zero"):
        ekf.parameter_scales(mass_damper, np.array([2.0, 0.0, 0.0, 4.0]))


def test_ekf_takes_one_variance_and_process_noise_per_parameter():
    free = np.delete(PAPER_TRUE, FIXED)
    n = len(free)
    variances = np.linspace(1e-3, 1e-1, n)
    np.testing.assert_array_equal(np.diag(ekf.initial_covariance(n, variances, [1e-3] * 3)),
                                  np.concatenate([np.full(3, 1e-6), variances]))
    cov = ekf.initial_covariance(n, 0.01, [1e-3] * 3)
    head, tail = (Q, V, XI, FIXED, PAPER_TRUE[FIXED], 0.1, 1e-2), (np.full(3, 1e-3),)
    scalar = ekf.ekf_update(MODEL, V + 0.01, free, cov, *head, 1e-3, *tail)
    same = ekf.ekf_update(MODEL, V + 0.01, free, cov, *head, np.full(n, 1e-3), *tail)
    for a, b in zip(scalar, same):
        np.testing.assert_array_equal(a, b)
    # A larger random walk on one parameter leaves that parameter less certain.
    process = np.full(n, 1e-3)
    process[5] = 0.1
    _, _, p = ekf.ekf_update(MODEL, V + 0.01, free, cov, *head, process, *tail)
    assert p[3 + 5, 3 + 5] > scalar[2][3 + 5, 3 + 5] + 0.5 * 0.1 ** 2


# ----------------------------------------------------------------- Drake systems


@pytest.mark.parametrize("system", [
    RlsEstimator(MODEL, PAPER_INITIAL_ESTIMATE, FIXED, 1.0, 0.1, 0.999, 1.0, 100.0),
    EkfEstimator(MODEL, PAPER_INITIAL_ESTIMATE, FIXED, 1.0, 0.1, 0.01, 1e-2, 3e-3, [1e-3] * 3),
], ids=["rls", "ekf"])
def test_baseline_ports_state_and_feedthrough(system):
    assert ports(system) == ({"q": 3, "v": 3, "xi": 3}, {"vhat": 3, "theta_hat": 34, "dv": 3})
    context = system.CreateDefaultContext()
    np.testing.assert_array_equal(system.GetOutputPort("theta_hat").Eval(context),
                                  PAPER_INITIAL_ESTIMATE)
    n_free = NUM_PARAMETERS - 2
    n_cov = n_free if isinstance(system, RlsEstimator) else n_free + 3
    assert context.get_discrete_state_vector().size() == n_free + n_cov ** 2
    assert context.num_continuous_states() == (26 if isinstance(system, RlsEstimator) else 6)
    vhat = V + [0.1, -0.05, 0.02]
    x = context.get_continuous_state_vector().CopyToVector()
    x[:3] = vhat
    context.SetContinuousState(x)
    for name, value in (("q", Q), ("v", V), ("xi", XI)):
        system.GetInputPort(name).FixValue(context, value)
    # vhat follows NS-AID's observer law with theta held at the estimate.
    np.testing.assert_allclose(
        system.EvalTimeDerivatives(context).CopyToVector()[:3],
        uuv3dof.acceleration(PAPER_INITIAL_ESTIMATE, Q, V, XI) - (vhat - V))  # alpha = 1
    np.testing.assert_allclose(system.GetOutputPort("dv").Eval(context), vhat - V)
    v_port = system.GetInputPort("v").get_index()
    for port in ("vhat", "theta_hat"):
        assert not system.HasDirectFeedthrough(
            input_port=v_port, output_port=system.GetOutputPort(port).get_index())


def test_estimator_method_picks_the_system_and_nsaid_stays_as_it_was():
    for method, kind in (("nsaid", NsAidEstimator), ("rls", RlsEstimator),
                         ("ekf", EkfEstimator)):
        scenario = Scenario(duration=1.0)
        scenario.estimator.method = method
        fdi = build_fdi_diagram(scenario)
        assert type(fdi.estimator) is kind
        assert fdi.diagram.GetSubsystemByName("estimator") is fdi.estimator
    # The default diagram has the same states as before the baselines existed.
    context = build_fdi_diagram(Scenario(duration=1.0)).diagram.CreateDefaultContext()
    assert context.num_continuous_states() == 6 + 37 + 3


def test_robust_gains_reach_the_nsaid_system():
    scenario = load_scenario_text("gains: {dead_zone: 0.01, leakage: 0.01, projection: true}")
    est = build_fdi_diagram(scenario).estimator
    context = est.CreateDefaultContext()
    vhat, theta_hat = V + [-0.03, 0.04, 0.0], 1.5 * PAPER_TRUE
    theta_hat[list(MODEL.non_negative[3:])] = 0.0  # the drag diagonals at their bound,
    # with this dv some of them pointing outwards
    context.SetContinuousState(np.concatenate([vhat, theta_hat]))
    for name, value in (("q", Q), ("v", V), ("xi", XI)):
        est.GetInputPort(name).FixValue(context, value)
    paper_laws = reference_nsaid_rates(MODEL, scenario.nsaid_gains().vector(MODEL), Q, V, XI,
                                       vhat, theta_hat)
    expected = robust_rates(paper_laws, 3, 0.01, 0.01, PAPER_INITIAL_ESTIMATE, V, vhat,
                            theta_hat, MODEL.non_negative)
    rates = est.EvalTimeDerivatives(context).CopyToVector()
    np.testing.assert_allclose(rates, expected)
    unprojected = robust_rates(paper_laws, 3, 0.01, 0.01, PAPER_INITIAL_ESTIMATE, V, vhat,
                               theta_hat)
    assert not np.allclose(rates, unprojected)  # the projection acted


def test_filtered_regressor_annihilates_the_truth_along_a_trajectory():
    fdi, simulator, _ = run("rls", 30.0)
    context = fdi.estimator.GetMyContextFromRoot(simulator.get_context())
    x = context.get_continuous_state_vector().CopyToVector()
    v = fdi.estimator.GetInputPort("v").Eval(context)
    y_f = rls.filtered_regressor(MODEL, 1.0, v, x[3:6], x[6:])
    scale = np.linalg.norm(y_f) * np.linalg.norm(PAPER_TRUE)
    assert np.linalg.norm(y_f @ PAPER_TRUE) < 1e-3 * scale
    assert np.linalg.norm(y_f @ PAPER_INITIAL_ESTIMATE) > 1e-2 * scale  # not trivially zero


@pytest.mark.parametrize("method, duration, bound, dv_median", [("rls", 300.0, 1e-5, 0.001),
                                                                ("ekf", 600.0, 0.003, 0.001)])
def test_baselines_recover_the_true_parameters_noise_free(method, duration, bound, dv_median):
    # Measured: rls 8e-9 at 300 s (median ||dv|| of the last 100 s 1e-8);
    # ekf 0.007 at 300 s, 0.0003 at 600 s (2.5e-4).
    _, _, logs = run(method, duration)
    t, theta_hat = logs["theta_hat"]
    assert t[-1] == pytest.approx(duration)
    # The fixed parameters equal the truth here, so the scale is the truth's too.
    np.testing.assert_array_equal(theta_hat[-1][FIXED], PAPER_TRUE[FIXED])
    assert normalised_error(theta_hat[-1], PAPER_TRUE) < bound
    assert normalised_error(theta_hat[0], PAPER_TRUE) > 0.3
    _, dv = logs["dv"]
    last = np.linalg.norm(dv[t > duration - 100.0], axis=1)
    # ... and dv is settled under the detection threshold (0.02): no alarm once converged.
    assert np.median(last) < dv_median and np.max(last) < 0.02, (np.median(last), last.max())


@pytest.mark.parametrize("method, bound", [("rls", 0.005), ("ekf", 0.02)])
def test_baselines_converge_under_dvl_grade_noise(method, bound):
    # Measured at 300 s: rls 0.0031, ekf 0.0082 (NS-AID: 0.146; 0.039 at 1200 s).
    fdi, _, logs = run(method, 300.0, noise=DVL_NOISE)
    assert fdi.sensors is not None
    t, theta_hat = logs["theta_hat"]
    assert t[-1] == pytest.approx(300.0)
    assert normalised_error(theta_hat[-1], PAPER_TRUE) < bound


def test_relative_ekf_covariance_converges_on_the_bluerov2_where_the_absolute_stalls():
    # The BlueROV2's parameters span 0.01 to 400, so the 3-DOF's absolute P(0) of 0.01
    # barely moves the large ones. Measured on the noise-free study, error 0.186 at 0:
    # relative (1, 1e-4) 0.073 at 100 s (0.048 at 150 s, 0.020 at 300 s), absolute 0.185.
    scenario = load_scenario(ROOT / "scenarios" / "bluerov2_heavy.yaml")
    scenario.duration, scenario.faults = 100.0, []
    scenario.estimator.method = "ekf"
    truth = scenario.theta_true()

    def error_at_end(estimator):
        s = copy.deepcopy(scenario)
        for name, value in estimator.items():
            setattr(s.estimator, name, value)
        result = simulate(s)
        assert result.error is None
        t, theta_hat = result.logs["theta_hat"]
        assert t[-1] == pytest.approx(100.0)
        return normalised_error(theta_hat[0], truth), normalised_error(theta_hat[-1], truth)

    start, relative = error_at_end({"parameter_std_relative": 1.0,
                                    "process_noise_theta_relative": 1e-4})
    assert start > 0.18 and relative < 0.6 * start
    _, absolute = error_at_end({})
    assert absolute > 0.95 * start


# ----------------------------------------------------------------- scenario settings


@pytest.mark.parametrize("text, message", [
    ("estimator: {forgetting_factor: 0.0}",
     r"^<string>: estimator\.forgetting_factor: must be in \(0, 1\], got 0\.0 \(line 1\)$"),
    ("estimator: {forgetting_factor: 1.5}", r"forgetting_factor: must be in \(0, 1\]"),
    ("estimator: {sample_period: 0}", r"estimator\.sample_period: must be > 0"),
    ("estimator: {filter_bandwidth: -1}", r"estimator\.filter_bandwidth: must be > 0"),
    ("estimator: {initial_covariance: 0}", r"estimator\.initial_covariance: must be > 0"),
    ("estimator: {initial_parameter_variance: 0}", r"initial_parameter_variance: must be > 0"),
    ("estimator: {process_noise_v: -1e-3}", r"estimator\.process_noise_v: must be >= 0"),
    ("estimator: {process_noise_theta: -1}", r"estimator\.process_noise_theta: must be >= 0"),
    ("estimator: {measurement_noise_std: [0.1, 0.1]}",
     r"measurement_noise_std: expected exactly 3 entries"),
    ("estimator: {measurement_noise_std: [0.1, 0.0, 0.1]}",
     r"measurement_noise_std\[1\]: must be > 0"),
    ("estimator: {fixed_parameter: m1}",
     r"estimator\.fixed_parameter: unknown parameter 'm1' \(did you mean"),
    ("estimator: {method: rls, fixed_parameter: m12}",
     r"fixed_parameter: 'm12' is 0 in the initial estimate"),
    ("estimator: {method: ekf}\ninitial_estimate: {m33: 0.0}",
     r"estimator\.pitch_fixed_parameter: 'm33' is 0 in the initial estimate"),
    ("estimator: {fixed_parameter: a31}", r"fixed_parameter: 'a31' is in the pitch row"),
    ("estimator: {pitch_fixed_parameter: m22}",
     r"estimator\.pitch_fixed_parameter: must be one of the pitch row's own parameters"),
    ("estimator: {parameter_std_relative: -1}", r"parameter_std_relative: must be >= 0"),
    ("estimator: {parameter_std_relative: 1, process_noise_theta_relative: -1}",
     r"estimator\.process_noise_theta_relative: must be >= 0"),
    ("estimator: {process_noise_theta_relative: 1e-4}",
     r"process_noise_theta_relative: is used only with estimator\.parameter_std_relative > 0"),
    ("estimator: {method: ekf, parameter_std_relative: 1}\n"
     "initial_estimate: {a11: 0, a21: 0, a31: 0, a12: 0, a22: 0, a32: 0, a13: 0, a23: 0, "
     "a33: 0}", r"parameter_std_relative: block 'a' is zero throughout in the initial"),
    ("gains: {dead_zone: -0.01}", r"gains\.dead_zone: must be >= 0"),
    ("gains: {leakage: -1}", r"gains\.leakage: must be >= 0"),
])
def test_bad_estimator_settings_are_one_line_scenario_errors(text, message):
    with pytest.raises(ScenarioError, match=message) as info:
        load_scenario_text(text)
    assert "\n" not in str(info.value)


def test_estimator_settings_load_and_measurement_noise_defaults():
    scenario = load_scenario_text(
        "estimator: {method: ekf, pitch_fixed_parameter: '', forgetting_factor: 1.0}\n"
        "sensors: {noise_std: {v: [0.005, 0.0, 0.002]}}\n")
    assert scenario.estimator.fixed_indices(MODEL) == [INDEX["m11"]]
    np.testing.assert_array_equal(scenario.measurement_noise_std(), [0.005, 1e-3, 0.002])
    assert Scenario().estimator.fixed_indices(MODEL) == FIXED
    # NS-AID fixes nothing, so its scenarios may start the baselines' fixed parameters at 0.
    assert load_scenario_text("initial_estimate: {m11: 0.0}").estimator.method == "nsaid"
    scenario.estimator.measurement_noise_std = [0.1, 0.2, 0.3]
    np.testing.assert_array_equal(scenario.measurement_noise_std(), [0.1, 0.2, 0.3])


def test_ekf_parameter_noise_is_absolute_by_default_and_relative_on_request():
    assert Scenario().ekf_parameter_noise() == (0.01, 3e-3)  # the 3-DOF's, as before
    scenario = load_scenario_text("model: bluerov2_heavy\nisolation: {method: relative}\n"
                                  "estimator: {method: ekf, "
                                  "parameter_std_relative: 0.5, "
                                  "process_noise_theta_relative: 1e-4}\n")
    model = scenario.vehicle()
    variance, process = scenario.ekf_parameter_noise()
    names = [n for n in model.parameter_names if n != "m11"]  # m11 is fixed
    assert len(variance) == len(process) == len(names) == 84
    theta0 = scenario.theta_initial_estimate()
    # A non-zero entry: relative to its own size (dq1 starts at 100, a moment row at 0.057).
    for name in ("dq1", "a41", "m44"):
        i = names.index(name)
        size = abs(theta0[model.index[name]])
        assert variance[i] == pytest.approx((0.5 * size) ** 2)
        assert process[i] == pytest.approx(1e-4 * size)
    # A zero cross-inertia is sized as an inertia, a zero cross-mass as a mass.
    assert 0.1 < np.sqrt(variance[names.index("m45")]) / 0.5 < 1.0
    assert np.sqrt(variance[names.index("m12")]) / 0.5 > 10.0


@pytest.mark.slow
@pytest.mark.parametrize("method", ["rls", "ekf"])
def test_baselines_in_the_paper_study_detect_and_isolate_both_faults(method):
    # Measured: both give the paper's reports (exhaustive QS-FI) in the last 100 s before
    # each fault and at the end, and detections at 1200.1 s (both signals) and 2400.1 s.
    from pathlib import Path

    from fdi_drake.app.run import simulate
    from fdi_drake.config.scenario import load_scenario

    scenario = load_scenario(Path(__file__).resolve().parents[1] / "scenarios/paper_3dof.yaml")
    scenario.estimator.method = method
    result = simulate(scenario)
    assert result.error is None
    reports = result.summary["isolations"]
    for start, end, truth in ((1100.0, 1200.0, set()), (2300.0, 2400.0, {"a11", "a31"}),
                              (3500.0, 3600.0, {"a11", "a31", "d2_11", "d2_22", "d2_33"})):
        interval = [r for r in reports if start <= r["time"] <= end]
        assert len(interval) >= 9
        assert all(set(r["faulty"]) == truth and r["k"] == len(truth) for r in interval)
    onsets = result.summary["detections"]
    assert not [d for d in onsets if scenario.detection.arm_time <= d["time"] < 1200.0]
    for fault_time in (1200.0, 2400.0):
        assert any(d["signal"] == "velocity_error" and fault_time <= d["time"] <= fault_time + 1
                   for d in onsets), onsets
