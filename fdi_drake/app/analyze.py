"""FDI on recorded data: ``fdi-drake analyze LOG --scenario SCENARIO.yaml --out DIR``.

The log's measured q, v and commands xi (``recorded_log``) drive the same FDI systems as
the simulated study (``systems.diagram.build_replay_diagram``, which uses
`add_fdi_systems`), with the scenario's estimator, detection and isolation settings and
its nominal parameters and its ``actuator`` (the lag the FDI knows); the scenario's plant
(and ``plant:``), faults, sensors and current are not used (the log is the vehicle). The outputs are a run's (summary.json, logs.npz, figures,
diagram, scenario.yaml), without the true parameters.
"""

import dataclasses

from .recorded_log import (
    LogError,
    RecordedLog,
    check_sampled,
    read_log,
    require_water_track,
    write_csv,
)
from ..config.scenario import Scenario, ScenarioError


def analysis_scenario(scenario: Scenario, log: RecordedLog) -> Scenario:
    """The scenario as the analysis runs it: the log's duration, no faults, sensors,
    current or plant mismatch (those are the simulated vehicle's, and the log already has
    them); but the sensors' sampling (``sensors.sampled``, `period`), which says how to
    play the log, and ``sensors.water_track`` and `current_fit_time`, whether and how to
    play its water-track velocity."""
    sensors = type(scenario.sensors)(period=scenario.sensors.period,
                                     sampled=scenario.sensors.sampled,
                                     water_track=scenario.sensors.water_track,
                                     current_fit_time=scenario.sensors.current_fit_time)
    return dataclasses.replace(scenario, duration=log.duration, faults=[], sensors=sensors,
                               current=type(scenario.current)(), plant=type(scenario.plant)())


def analyze(scenario: Scenario, log: RecordedLog, progress=None):
    """Replay `log` through the FDI systems of `scenario`: a RunResult (``app.run``)
    whose summary also names the log and the time stamp it started at. With
    ``sensors.sampled`` the FDI systems see the log's samples as a run's saw them
    (``systems.diagram.sampled_measurements``; LogError if they are not every
    sensors.period s)."""
    from ..systems.diagram import build_replay_diagram
    from .run import simulate

    if scenario.sensors.sampled:  # LogError if it is not sampled so
        check_sampled(log, scenario.sensors.period)
    if scenario.sensors.water_track:  # the scenario's, so the command's one-line error
        try:
            require_water_track(log, scenario.vehicle())
        except LogError as e:
            raise ScenarioError(str(e)) from None
    scenario = analysis_scenario(scenario, log)
    fdi = build_replay_diagram(scenario, log)
    result = simulate(scenario, progress=progress, fdi=fdi)
    result.summary["log"] = log.source
    result.summary["log_start_time"] = fdi.playback.start_time
    return result


def export_csv(logs_npz, scenario: Scenario, out_csv) -> RecordedLog:
    """A run's logs.npz as a CSV log (the measured q, v when it had sensors), the form a
    vehicle's own logger would write: what ``fdi-drake analyze`` reads."""
    model = scenario.vehicle()
    log = read_log(logs_npz, model)
    write_csv(out_csv, model, log)
    return log
