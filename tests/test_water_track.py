"""A measured water-relative velocity (``sensors.water_track``): the plant's ``v_water``,
its noisy sensor, the FDI systems' drag on it, the recorded-log columns ``vw_*`` and
their playback, and the one-line errors."""

import copy
import dataclasses
import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import yaml

from fdi_drake.app.analyze import analysis_scenario
from fdi_drake.app.recorded_log import (
    LogError,
    RecordedLog,
    read_log,
    require_water_track,
    water_column_names,
    write_csv,
)
from fdi_drake.config.scenario import (
    Scenario,
    load_scenario,
    load_scenario_text,
    scenario_warnings,
)
from fdi_drake.fdi import current_fit
from fdi_drake.fdi.current_fit import current_of
from fdi_drake.models import get_model
from fdi_drake.systems import NominalModelDetector, NsAidEstimator, VehiclePlant
from fdi_drake.systems.diagram import build_fdi_diagram, build_replay_diagram, make_simulator
from fdi_drake.systems.log_playback import LogPlayback
from fdi_drake.systems.sensors import water_track_seed

from _helpers import ports

ROOT = Path(__file__).resolve().parents[1]
MODEL = get_model("uuv3dof")
Q = np.array([1.0, -2.0, 0.4])
V = np.array([0.3, -0.2, 0.5])
XI = np.array([0.8, -0.5, 0.3])
CURRENT = np.array([0.2, -0.1])
STD_V = [0.005, 0.005, 0.002]


def cli(*args):
    return subprocess.run([sys.executable, "-m", "fdi_drake.app.cli", *map(str, args)],
                          capture_output=True, text=True, cwd=ROOT)


def scenario(duration=30.0, current=(0.2, 0.0), water_track=True, noise=False):
    s = Scenario(duration=duration)
    s.current.velocity = list(current)
    s.sensors.water_track = water_track
    if noise:
        s.sensors.noise_std.q = [0.05, 0.05, 0.002]
        s.sensors.noise_std.v = list(STD_V)
    return s


def run_logs(s):
    fdi = build_fdi_diagram(s)
    simulator = make_simulator(fdi, s)
    simulator.AdvanceTo(s.duration)
    return fdi.logs(simulator.get_context())


# ------------------------------------------------------------------ systems


def test_plant_v_water_is_the_relative_velocity_and_feeds_through_the_current_only():
    plant = VehiclePlant(MODEL, q0=Q, v0=V, with_current=True, water_track=True)
    context = plant.CreateDefaultContext()
    plant.GetInputPort("xi").FixValue(context, XI)
    plant.GetInputPort("theta_pa").FixValue(context, MODEL.theta_true)
    plant.GetInputPort("current").FixValue(context, CURRENT)
    # by hand: R(pitch) c = (cos c_x - sin c_z, sin c_x + cos c_z)
    s, c = np.sin(Q[2]), np.cos(Q[2])
    expected = V - [c * CURRENT[0] - s * CURRENT[1], s * CURRENT[0] + c * CURRENT[1], 0.0]
    np.testing.assert_allclose(plant.GetOutputPort("v_water").Eval(context), expected,
                               rtol=1e-14)
    index = plant.GetOutputPort("v_water").get_index()
    assert plant.HasDirectFeedthrough(plant.GetInputPort("current").get_index(), index)
    assert not plant.HasDirectFeedthrough(plant.GetInputPort("xi").get_index(), index)
    # still water: v itself, and no feedthrough at all
    still = VehiclePlant(MODEL, q0=Q, v0=V, water_track=True)
    context = still.CreateDefaultContext()
    np.testing.assert_array_equal(still.GetOutputPort("v_water").Eval(context), V)
    assert not still.HasAnyDirectFeedthrough()
    assert "v_water" not in ports(VehiclePlant(MODEL))[1]


def test_estimator_and_detector_put_their_drag_on_v_water():
    v_water = V - np.array([0.2, 0.05, 0.0])
    theta_hat0 = MODEL.theta_initial_estimate
    vhat0 = V + 0.1
    estimator = NsAidEstimator(MODEL, theta_hat0, vhat0=vhat0, water_track=True)
    assert ports(estimator)[0] == {"q": 3, "v": 3, "xi": 3, "v_water": 3}
    assert "v_water" not in ports(NsAidEstimator(MODEL))[0]
    context = estimator.CreateDefaultContext()
    for name, value in (("q", Q), ("v", V), ("xi", XI), ("v_water", v_water)):
        estimator.GetInputPort(name).FixValue(context, value)
    rates = estimator.EvalTimeDerivatives(context).CopyToVector()
    gains = estimator.gains
    np.testing.assert_array_equal(
        rates, MODEL.nsaid_rates_water(gains, Q, V, v_water, XI, vhat0, theta_hat0))
    assert np.abs(rates - MODEL.nsaid_rates(gains, Q, V, XI, vhat0, theta_hat0)).max() > 1e-3

    detector = NominalModelDetector(MODEL, MODEL.theta_true, 1.0, 0.1, 0.1, 600.0, v0=vhat0,
                                    water_track=True)
    assert ports(detector)[0]["v_water"] == 3
    context = detector.CreateDefaultContext()
    for name, value in (("q", Q), ("v", V), ("xi", XI), ("v_water", v_water),
                        ("dv", np.zeros(3))):
        detector.GetInputPort(name).FixValue(context, value)
    np.testing.assert_array_equal(
        detector.EvalTimeDerivatives(context).CopyToVector(),
        MODEL.observer_acceleration_water(MODEL.theta_true, 1.0, Q, V, v_water, XI, vhat0))


def test_still_water_without_noise_the_water_track_changes_nothing():
    off = run_logs(scenario(duration=20.0, current=(0.0, 0.0), water_track=False))
    on = run_logs(scenario(duration=20.0, current=(0.0, 0.0)))
    assert set(on) - set(off) == {"v_water"}  # no noise: no v_water_measured
    np.testing.assert_array_equal(on["v_water"][1], on["v"][1])
    for name in off:
        np.testing.assert_array_equal(on[name][1], off[name][1], err_msg=name)


@pytest.mark.parametrize("study, current", [("paper_3dof", (0.2, 0.0)),
                                           ("bluerov2_heavy", (0.2, 0.1, 0.0))])
def test_in_a_current_the_nominal_model_with_the_water_track_stays_exact(study, current):
    """Fault-free plant (the noise-free study's) in a 0.2 m/s current, exact sensors: the
    nominal observer with the drag on v_water follows the plant (dv_nominal at the
    integrator's error), without it the current is a residual."""
    def run(water_track):
        s = dataclasses.replace(load_scenario(ROOT / "scenarios" / f"{study}.yaml"),
                                duration=20.0, faults=[])
        s.current.velocity = list(current)
        s.sensors.water_track = water_track
        return run_logs(s)
    on, off = run(True), run(False)
    late = on["dv_nominal"][0] > 5.0
    nominal_on = np.abs(on["dv_nominal"][1][late]).max()
    nominal_off = np.abs(off["dv_nominal"][1][late]).max()
    assert nominal_off > 1e-3
    assert nominal_on < 1e-3 * nominal_off
    # the relative velocity logged is the plant's: v - R(q) c
    model = get_model("uuv3dof" if study == "paper_3dof" else study)
    q, v = on["q"][1], on["v"][1]
    expected = np.array([model.relative_velocity(a, b, current) for a, b in zip(q, v)])
    np.testing.assert_allclose(on["v_water"][1], expected, atol=1e-12)


def test_water_track_noise_is_its_own_stream_and_leaves_the_other_noise_unchanged():
    s = scenario(duration=60.0, noise=True)
    on = run_logs(s)
    off = run_logs(scenario(duration=60.0, noise=True, water_track=False))
    # the q, v sensors' noise and the current are those of the run without (the plant
    # itself moves a little: error control steps the whole diagram, FDI included)
    for name in ("q", "v"):
        np.testing.assert_allclose(on[f"{name}_measured"][1] - on[name][1],
                                   off[f"{name}_measured"][1] - off[name][1], rtol=0,
                                   atol=1e-12, err_msg=name)
    np.testing.assert_array_equal(on["current"][1], off["current"][1])
    error = on["v_water_measured"][1] - on["v_water"][1]
    np.testing.assert_allclose(error.std(axis=0), STD_V, rtol=0.15)
    sensor_error = on["v_measured"][1] - on["v"][1]
    for i in range(3):
        assert abs(np.corrcoef(error[:, i], sensor_error[:, i])[0, 1]) < 0.15
    assert water_track_seed(1) != 1 and water_track_seed(1) == water_track_seed(1)
    # the same seed gives the same bits, another seed other noise
    again = run_logs(copy.deepcopy(s))
    np.testing.assert_array_equal(again["v_water_measured"][1], on["v_water_measured"][1])
    other = copy.deepcopy(s)
    other.sensors.seed = 2
    assert not np.array_equal(run_logs(other)["v_water_measured"][1], on["v_water_measured"][1])


def test_scenario_key_default_off_and_checked():
    assert Scenario().sensors.water_track is False
    s = load_scenario_text("sensors: {water_track: true}")
    assert s.sensors.water_track is True
    with pytest.raises(ValueError, match="sensors.water_track"):
        load_scenario_text("sensors: {water_track: 3}", "bad.yaml")
    baseline = load_scenario_text("sensors: {water_track: true}\nestimator: {method: rls}")
    assert any("sensors.water_track" in note and "rls" in note
               for note in scenario_warnings(baseline))
    assert not scenario_warnings(s)
    rov = load_scenario_text("model: bluerov2_heavy\nsensors: {water_track: true}\n"
                             "isolation: {method: fast}")
    assert rov.sensors.water_track and len(rov.sensors.noise_std.v) == 6


# ------------------------------------------------------------------ recorded logs


def sample_log(n=6, water=True):
    rng = np.random.default_rng(3)
    return RecordedLog(np.arange(n) * 0.1, rng.normal(size=(n, 3)), rng.normal(size=(n, 3)),
                       rng.normal(size=(n, 3)), v_water=rng.normal(size=(n, 3)) if water else None)


def test_csv_water_columns_round_trip_all_or_none(tmp_path):
    log = sample_log()
    write_csv(tmp_path / "log.csv", MODEL, log)
    header = (tmp_path / "log.csv").read_text().splitlines()[0]
    assert header.endswith("vw_surge, vw_heave, vw_pitch_rate")
    back = read_log(tmp_path / "log.csv", MODEL)
    np.testing.assert_array_equal(back.v_water, log.v_water)
    np.testing.assert_array_equal(back.xi, log.xi)
    write_csv(tmp_path / "plain.csv", MODEL, sample_log(water=False))
    assert "vw_" not in (tmp_path / "plain.csv").read_text()
    assert read_log(tmp_path / "plain.csv", MODEL).v_water is None
    with pytest.raises(LogError, match="sensors.water_track needs .* vw_surge, vw_heave"):
        require_water_track(read_log(tmp_path / "plain.csv", MODEL), MODEL)
    assert water_column_names(get_model("bluerov2_heavy"))[0] == "vw_u"


@pytest.mark.parametrize("edit, message", [
    (lambda ls: [ls[0].replace("vw_heave", "vw_heavy")] + ls[1:],
     "missing water-track column(s) vw_heave"),
    (lambda ls: ls[:2] + [ls[2].rsplit(",", 1)[0] + ",fast"] + ls[3:],
     "column vw_pitch_rate: 'fast' is not a number"),
    (lambda ls: ls[:2] + [ls[2].rsplit(",", 1)[0] + ",inf"] + ls[3:],
     "v_water is not finite (NaN or inf) at sample 1"),
])
def test_bad_water_columns_are_one_line_naming_them(tmp_path, edit, message):
    write_csv(tmp_path / "log.csv", MODEL, sample_log())
    lines = (tmp_path / "log.csv").read_text().splitlines()
    (tmp_path / "bad.csv").write_text("\n".join(edit(lines)) + "\n")
    with pytest.raises(LogError) as info:
        read_log(tmp_path / "bad.csv", MODEL)
    assert message in str(info.value) and "\n" not in str(info.value)


def test_npz_carries_the_measured_water_track(tmp_path):
    log = sample_log()
    t = log.t
    np.savez(tmp_path / "logs.npz", q=log.q, q_t=t, v=log.v, v_t=t, xi=log.xi, xi_t=t,
             v_water=log.v_water + 1.0, v_water_t=t, v_water_measured=log.v_water,
             v_water_measured_t=t)
    np.testing.assert_array_equal(read_log(tmp_path / "logs.npz", MODEL).v_water, log.v_water)
    np.savez(tmp_path / "off.npz", q=log.q, q_t=t, v=log.v, v_t=t, xi=log.xi, xi_t=t,
             v_water=log.v_water, v_water_t=t[::-1])
    with pytest.raises(LogError, match="v_water and xi are not sampled at the same times"):
        read_log(tmp_path / "off.npz", MODEL)


def test_playback_outputs_v_water_and_the_replay_wires_it():
    n = 30
    t = np.arange(n) * 0.1
    log = RecordedLog(t, np.zeros((n, 3)), np.zeros((n, 3)), np.zeros((n, 3)),
                      v_water=np.column_stack([t, -t, 2 * t]))
    playback = LogPlayback(log)
    context = playback.CreateDefaultContext()
    context.SetTime(1.25)
    np.testing.assert_allclose(playback.GetOutputPort("v_water").Eval(context),
                               [1.25, -1.25, 2.5], atol=1e-12)
    replay = build_replay_diagram(scenario(current=(0.0, 0.0)), log)
    assert replay.estimator.HasInputPort("v_water")
    assert replay.detector.HasInputPort("v_water")
    assert "v_water" in replay.loggers
    # a log without it: named, and the FDI without the water track unchanged
    plain = RecordedLog(t, np.zeros((n, 3)), np.zeros((n, 3)), np.zeros((n, 3)))
    assert "v_water" not in ports(LogPlayback(plain))[1]
    with pytest.raises(ValueError, match="vw_surge"):
        build_replay_diagram(scenario(current=(0.0, 0.0)), plain)
    assert not build_replay_diagram(scenario(water_track=False), log).estimator.HasInputPort(
        "v_water")


def test_analyze_asking_for_a_water_track_the_log_lacks_is_one_line_exit_2(tmp_path):
    n = 20
    write_csv(tmp_path / "log.csv", MODEL, RecordedLog(
        np.arange(n) * 0.1, np.zeros((n, 3)), np.zeros((n, 3)), np.zeros((n, 3))))
    (tmp_path / "wt.yaml").write_text("sensors: {water_track: true}\n")
    out = tmp_path / "out"
    result = cli("analyze", tmp_path / "log.csv", "--scenario", tmp_path / "wt.yaml",
                 "--out", out, "--quiet")
    assert result.returncode == 2, result.stderr
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and "vw_surge, vw_heave, vw_pitch_rate" in lines[0]
    assert "Traceback" not in result.stderr and not out.exists()


def test_sampled_run_with_the_water_track_exported_and_analysed_replays_bit_for_bit(tmp_path):
    """A digital vehicle in a current with a noisy water track, on fixed steps: run,
    exported to CSV (with its vw_* columns) and analysed, the same estimates bit for bit."""
    spec = yaml.safe_load((ROOT / "scenarios" / "paper_3dof_noisy.yaml").read_text())
    spec.update(duration=40.0, faults=[])
    spec["sensors"].update(sampled=True, water_track=True)
    spec["current"].update(velocity=[0.2, 0.0], std=0.02)
    spec["integrator"]["use_error_control"] = False  # fixed steps at the samples (README)
    path = tmp_path / "wt.yaml"
    path.write_text(yaml.safe_dump(spec))
    assert cli("run", path, "--out", tmp_path / "run", "--quiet").returncode == 0
    exported = cli("export", tmp_path / "run" / "logs.npz", "--scenario", path,
                   "--out", tmp_path / "log.csv")
    assert exported.returncode == 0, exported.stderr
    assert "vw_surge" in (tmp_path / "log.csv").read_text().splitlines()[0]
    analysed = cli("analyze", tmp_path / "log.csv", "--scenario", path, "--out",
                   tmp_path / "an", "--quiet")
    assert analysed.returncode == 0, analysed.stderr
    with np.load(tmp_path / "run" / "logs.npz") as run, \
            np.load(tmp_path / "an" / "logs.npz") as replay:
        np.testing.assert_array_equal(replay["v_water"], run["v_water_measured"])
        np.testing.assert_array_equal(replay["theta_hat"], run["theta_hat"])
        np.testing.assert_array_equal(replay["dv_nominal"], run["dv_nominal"])
    summary = json.loads((tmp_path / "an" / "summary.json").read_text())
    assert summary["log"].endswith("log.csv")
    assert load_scenario(path).sensors.water_track


def test_a_baseline_estimator_ignores_the_water_track_and_the_nominal_model_takes_it():
    s = scenario()
    s.estimator.method = "rls"
    fdi = build_fdi_diagram(s)
    assert not fdi.estimator.HasInputPort("v_water")
    assert fdi.detector.HasInputPort("v_water")


# ------------------------------------------------------------------ a fitted current


def test_current_fit_time_is_checked_and_needs_the_water_track():
    assert Scenario().sensors.current_fit_time == 0.0
    s = load_scenario_text("sensors: {water_track: true, current_fit_time: 300}")
    assert s.sensors.current_fit_time == 300.0
    with pytest.raises(ValueError, match="sensors.current_fit_time: .*needs sensors.water_track"):
        load_scenario_text("sensors: {current_fit_time: 300}", "bad.yaml")
    with pytest.raises(ValueError, match="sensors.current_fit_time: must be >= 0"):
        load_scenario_text("sensors: {water_track: true, current_fit_time: -1}", "bad.yaml")


def test_the_replay_plays_the_fitted_currents_v_r_and_compensates_one_noise():
    """With sensors.current_fit_time the estimator and the nominal model get v less the
    fitted current, not the water track as logged; a simulated run refuses it in one line."""
    n = 400
    rng = np.random.default_rng(4)
    t = np.arange(n) * 0.1
    q = np.column_stack([np.zeros(n), np.zeros(n), 0.01 * t])
    v = np.tile(V, (n, 1))
    v_water = (np.array([MODEL.relative_velocity(q[k], v[k], CURRENT) for k in range(n)])
               + 0.02 * rng.normal(size=(n, 3)))
    log = RecordedLog(t, q, v, np.tile(XI, (n, 1)), v_water=v_water)
    s = scenario(current=(0.0, 0.0))
    s.sensors.current_fit_time = 20.0
    s.gains.velocity_noise_std = list(STD_V)
    assert analysis_scenario(s, log).sensors.current_fit_time == 20.0  # what analyze plays
    replay = build_replay_diagram(s, log)
    assert replay.estimator._shared_water_noise
    played = replay.diagram.GetSubsystemByName("log_playback")
    context = played.CreateDefaultContext()
    context.SetTime(t[300])
    np.testing.assert_allclose(
        played.GetOutputPort("v_water").Eval(context),
        current_fit.water_velocity(MODEL, t, q, v, v_water, 20.0)[300], atol=1e-12)
    assert not build_replay_diagram(scenario(current=(0.0, 0.0)), log).estimator._shared_water_noise


def test_a_simulated_run_fits_the_current_as_its_replay_does():
    """In a steady current with a noisy water track, the fit (its sums updated every
    sensors.period) finds the current and the FDI's v_water is the plant's velocity
    through the water to within v's noise; its estimator compensates one noise."""
    s = scenario(duration=60.0, current=(0.2, -0.1), noise=True)
    s.sensors.current_fit_time = 20.0
    s.gains.velocity_noise_std = list(STD_V)
    fdi = build_fdi_diagram(s)
    assert fdi.estimator._shared_water_noise
    simulator = make_simulator(fdi, s)
    simulator.AdvanceTo(s.duration)
    fit = fdi.diagram.GetSubsystemByName("current_fit")
    context = fit.GetMyContextFromRoot(simulator.get_context())
    truth = fdi.diagram.GetSubsystemByName("plant").GetOutputPort("v_water").Eval(
        fdi.diagram.GetSubsystemByName("plant").GetMyContextFromRoot(simulator.get_context()))
    fitted = fit.GetOutputPort("v_water").Eval(context)
    # v's own noise (STD_V) is in the fit's v_r; the water track's is averaged away
    assert np.abs(fitted - truth).max() < 4 * max(STD_V)
    nc = len(MODEL.current_labels)
    sums = context.get_discrete_state(0).get_value()
    current = current_of(sums[:nc * nc].reshape(nc, nc), sums[nc * nc:])
    np.testing.assert_allclose(current, CURRENT, atol=0.003)
