"""Sampled signals (``sensors.sampled``): SampledSignal, the playback of a sampled log,
and their checks."""

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import yaml
from pydrake.common import RandomDistribution
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import Adder, LogVectorOutput, RandomSource, Sine

from fdi_drake.app.recorded_log import LogError, RecordedLog, check_sampled, write_csv
from fdi_drake.config.scenario import ScenarioError, load_scenario_text
from fdi_drake.models import get_model
from fdi_drake.systems import seed_random_source
from fdi_drake.systems.diagram import build_fdi_diagram, build_replay_diagram
from fdi_drake.systems.log_playback import LogPlayback
from fdi_drake.systems.sampled_signal import SampledSignal

ROOT = Path(__file__).resolve().parents[1]
PERIOD = 0.1


def test_sampled_signal_ports_and_state():
    system = SampledSignal(4, PERIOD)
    assert system.num_input_ports() == 1 and system.get_input_port(0).get_name() == "u"
    assert system.get_input_port(0).size() == 4
    ports = {system.get_output_port(i).get_name(): system.get_output_port(i).size()
             for i in range(system.num_output_ports())}
    assert ports == {"held": 4, "delayed": 4, "interpolated": 4}
    context = system.CreateDefaultContext()
    assert context.num_continuous_states() == 0
    assert context.num_discrete_state_groups() == 3


def _noisy_sine_sampled():
    """sin(t) plus RandomSource noise redrawn every PERIOD, through a SampledSignal, and a
    log of its input every PERIOD."""
    builder = DiagramBuilder()
    sine = builder.AddSystem(Sine(np.ones(1), np.ones(1), np.zeros(1)))
    noise = builder.AddSystem(RandomSource(RandomDistribution.kGaussian, 1, PERIOD))
    add = builder.AddSystem(Adder(2, 1))
    builder.Connect(sine.get_output_port(0), add.get_input_port(0))
    builder.Connect(noise.get_output_port(0), add.get_input_port(1))
    sampled = builder.AddSystem(SampledSignal(1, PERIOD))
    builder.Connect(add.get_output_port(0), sampled.get_input_port(0))
    u_log = LogVectorOutput(add.get_output_port(0), builder, PERIOD)
    diagram = builder.Build()
    simulator = Simulator(diagram)
    seed_random_source(noise, diagram, simulator.get_mutable_context(), 3)
    return simulator, sampled, u_log


def test_the_samples_are_the_input_logged_at_each_sample_time_noise_included():
    simulator, sampled, u_log = _noisy_sine_sampled()
    context = simulator.get_mutable_context()
    simulator.Initialize()
    seen = {}
    for t in (np.arange(1, 40) * 0.025 + 0.0125):  # four looks per sample, none on one
        simulator.AdvanceTo(t)
        sub = sampled.GetMyContextFromRoot(context)
        seen[t] = [sampled.GetOutputPort(name).Eval(sub)[0]
                   for name in ("held", "delayed", "interpolated")]
    u = u_log.FindLog(context).data()[0].copy()
    assert len(set(u)) == len(u)  # the noise is redrawn at every sample
    for t, (held, delayed, interpolated) in seen.items():
        k = int(t // PERIOD)
        assert held == u[k], (t, k)  # bit for bit: the sample logged at t_k
        before = u[max(k - 1, 0)]  # at t = 0 the sample before is the first
        assert delayed == before
        s = (t - k * PERIOD) / PERIOD
        assert interpolated == pytest.approx(before + s * (u[k] - before), abs=1e-12)


def test_interpolated_is_continuous_across_a_sample_time():
    """At the end of a step onto t_k, before that instant's sample, `interpolated` is the
    last sample (s = 1), as just after it (s = 0 of the next interval)."""
    simulator, sampled, u_log = _noisy_sine_sampled()
    context = simulator.get_mutable_context()
    simulator.Initialize()
    simulator.AdvanceTo(0.5)  # stops at 0.5 before the sample at 0.5
    sub = sampled.GetMyContextFromRoot(context)
    at_end = sampled.GetOutputPort("interpolated").Eval(sub)[0]
    simulator.AdvanceTo(0.5 + 1e-9)
    just_after = sampled.GetOutputPort("interpolated").Eval(sub)[0]
    u = u_log.FindLog(context).data()[0]
    assert at_end == pytest.approx(u[4], abs=1e-12)
    assert just_after == pytest.approx(u[4], abs=1e-6)


def test_playback_of_a_sampled_log_steps_at_k_times_the_period():
    n = 6
    t = 1.7e9 + np.arange(n) * PERIOD  # a clock's time stamps: rounded, not k P exactly
    q = np.arange(n, dtype=float)[:, None] * np.ones((1, 3))
    log = RecordedLog(t, q, 10 + q, 20 + q)
    playback = LogPlayback(check_sampled(log, PERIOD), sample_period=PERIOD)
    context = playback.CreateDefaultContext()
    for time, k in ((0.0, 0), (0.05, 0), (3 * PERIOD, 3), (np.nextafter(3 * PERIOD, 0), 2),
                    (0.45, 4), (5 * PERIOD, 5), (99.0, 5)):
        context.SetTime(time)
        assert playback.GetOutputPort("q").Eval(context)[0] == k, time
        assert playback.GetOutputPort("xi").Eval(context)[2] == 20 + k, time


def test_a_log_not_sampled_every_period_is_refused():
    n = 5
    t = np.arange(n) * PERIOD
    t[3] += 0.004
    log = RecordedLog(t, np.zeros((n, 3)), np.zeros((n, 3)), np.zeros((n, 3)), "log.csv")
    with pytest.raises(LogError, match=r"log.csv: sample 3 is 0.304 s after the first, not "
                                       r"0.3 s: with sensors.sampled"):
        check_sampled(log, PERIOD)


def test_sampled_needs_the_log_period_as_the_sensors_period():
    with pytest.raises(ScenarioError, match="sensors.period: must equal log_period"):
        load_scenario_text("log_period: 0.1\nsensors: {sampled: true, period: 0.2}\n")


def _sources(diagram):
    """{(system, input port): (source system, output port)} of `diagram`'s connections."""
    return {(sink.get_name(), sink.get_input_port(i).get_name()):
            (source.get_name(), source.get_output_port(j).get_name())
            for (sink, i), (source, j) in diagram.connection_map().items()}


SEEN = [("sampled_q_v_split", "y0"), ("sampled_q_v_split", "y1"), ("sampled_xi", "delayed")]


def test_sampled_diagrams_sample_commands_and_measurements():
    scenario = load_scenario_text("duration: 10.0\nsensors: {sampled: true}\n")
    sources = _sources(build_fdi_diagram(scenario).diagram)
    # The plant gets the commands held; the FDI systems see q, v interpolated a period
    # late and the commands of that period.
    assert sources[("plant", "xi")] == ("sampled_xi", "held")
    assert sources[("sampled_xi", "u")][0] == "control_input"
    assert sources[("sampled_q_v_split", "u0")] == ("sampled_q_v", "interpolated")
    assert sources[("sampled_q_v", "u")][0] == "measurements"
    assert sources[("measurements", "u0")][0] == "plant_state_split"
    for system in ("estimator", "detector"):
        assert [sources[(system, port)] for port in ("q", "v", "xi")] == SEEN
    n = 30
    log = RecordedLog(np.arange(n) * PERIOD, np.zeros((n, 3)), np.zeros((n, 3)),
                      np.zeros((n, 3)))
    replay = build_replay_diagram(scenario, log)
    sources = _sources(replay.diagram)
    assert [sources[("estimator", port)] for port in ("q", "v", "xi")] == SEEN
    assert sources[("sampled_xi", "u")] == ("log_playback", "xi")
    assert replay.playback.sample_period == PERIOD
    plain = build_replay_diagram(load_scenario_text("duration: 10.0\n"), log)
    assert plain.playback.sample_period is None
    assert _sources(plain.diagram)[("estimator", "q")] == ("log_playback", "q")


def test_analyze_with_sampled_sensors_refuses_an_irregular_log_one_line(tmp_path):
    spec = yaml.safe_load((ROOT / "scenarios" / "paper_3dof.yaml").read_text())
    spec["sensors"]["sampled"] = True
    scenario = tmp_path / "sampled.yaml"
    scenario.write_text(yaml.safe_dump(spec))
    n = 8
    t = np.arange(n) * PERIOD
    t[5:] += 0.05
    csv_file = tmp_path / "log.csv"
    write_csv(csv_file, get_model("uuv3dof"), RecordedLog(t, np.zeros((n, 3)),
                                                          np.zeros((n, 3)), np.zeros((n, 3))))
    out = tmp_path / "out"
    result = subprocess.run([sys.executable, "-m", "fdi_drake.app.cli", "analyze",
                             str(csv_file), "--scenario", str(scenario), "--out", str(out)],
                            capture_output=True, text=True, cwd=ROOT)
    assert result.returncode == 2
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and "sample 5 is 0.55 s after the first" in lines[0], result.stderr
    assert not out.exists()
