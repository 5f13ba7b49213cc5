"""Calibrating from a vehicle's own healthy logs: ``fdi-drake calibrate SCENARIO --logs LOG...``.

A user with a real vehicle has its logs, not a simulator of it. Each log (CSV or a run's
logs.npz, read as ``fdi-drake analyze`` reads it: ``recorded_log.read_log``) is replayed
through the scenario's FDI systems (``analyze.analyze``: the scenario's estimator,
detection and isolation settings; nothing of its plant, faults, sensors or current),
with the detector tweaked as in the simulated calibration
(``calibration.calibration_scenario``) so that it logs the residuals it samples. The
replays then take the place of the simulated runs in the same functions: thresholds
and channel scales (``calibration.calibration_fragment``: the Gumbel fit), isolation
tolerances and the gate's rate (``fdi.isolation_calibration.calibrate_isolation``). The
logs must be healthy: whatever they hold is what "no fault" means from then on.

**The healthy nominal** (`nominal="identified"`, the default): the vehicle is not its
published model, and a detector or isolator comparing with the published values reads
every difference as a fault. The logs' converged NS-AID estimates give the vehicle's own
model (``fdi.healthy_model.identified_nominal``: each log's armed mean, brought to the
scale of the model's first ``scale_indices`` parameter at its nominal value, median over
the logs, the nominal's zeros kept). The fragment has it as ``nominal:`` (every
parameter: the scenario's ``nominal:`` overrides the true parameters), and the logs are
replayed a second time with it, since the detector's nominal-model observer and the
isolator's relative method both use the nominal: the thresholds, scales and tolerances
are those of the identified nominal; a latched ``detection.nominal`` or
``isolation.nominal`` (a model without trusted values latches both) becomes ``given``
for it, in the replay and the fragment. `nominal="given"` keeps the scenario's (one
pass).

**The arm time** (`arm_time="auto"`, ``--arm-time auto``): armed while NS-AID still
converges, the thresholds are set by the convergence transient, whose size the logs do
not pin (``fdi.arming``). The arm time is then chosen from the logs (`choose_arm_time`, on
the first replays: NS-AID's residuals, the ones that converge, do not use the nominal),
the nominal identified from it on (`armed_estimates`), and the fragment sets
``detection.arm_time`` (calibrated again with the fragment pasted, the candidates start
there). (Identified from the settled part alone, 1500 s on the real 3-DOF, the
nominal fit the nominal-model observer better, its pitch RMS half as large, but left the
statistic's bursts larger against that RMS: held out, a log's largest value reached 0.98
x the others' threshold, against 0.83.)

**What the data support**: no calibrated threshold is exceeded on the logs it was fitted
to, and T armed hours without an alarm show a false-alarm rate below 3.0 / T per hour
at 95 % (``fdi.healthy_model.supported_false_alarm_rate``, the rule of three); a lower
target rests on the Gumbel fit's extrapolation alone. The header, the command's output
and ``supported_false_alarms_per_hour`` in calibration.json say which.
"""

import dataclasses

import numpy as np

from ..fdi.arming import arm_time_from_logs, settled_start
from ..fdi.detection import replay_statistic
from ..fdi.healthy_model import CONFIDENCE, armed_mean, identified_nominal
from ..fdi.healthy_model import supported_false_alarm_rate
from .calibration import (BLOCK_S, MARGIN, MIN_BLOCKS, SIGNALS, CalibrationError,
                          estimate_settled_times, uncapped_statistic,
                          calibration_fragment, calibration_logs, calibration_scenario,
                          fit_lines, merge_fragment, rounded)
from .engine import run_tasks
from .recorded_log import LogError, check_sampled
from ..config.scenario import Scenario, load_scenario_text, scenario_to_yaml, validate

NOMINAL_SOURCES = ("identified", "given")
NOMINAL_GIVEN = "given"  # a scenario's detection.nominal and isolation.nominal that use it
NOMINAL_DIGITS = 6  # significant digits of the identified nominal in the fragment


def check_logs(scenario: Scenario, logs):
    """LogError for a log the calibration cannot use (naming it): not sampled as
    ``sensors.sampled`` plays it, or not reaching ``detection.arm_time`` (``auto``: from
    0 s, before it is chosen); CalibrationError when all of them give fewer than
    MIN_BLOCKS block maxima."""
    if not logs:
        raise CalibrationError("logs", "no log files given")
    arm = scenario.detection.arm_time
    arm = 0.0 if isinstance(arm, str) else arm
    for log in logs:
        if scenario.sensors.sampled:
            check_sampled(log, scenario.sensors.period)
        if log.duration <= arm:
            raise LogError(f"{log.source}: {log.duration:g} s long, it does not reach "
                           f"detection.arm_time = {arm:g} s: nothing of it is armed")
    armed = [log.duration - arm for log in logs]
    block = min(BLOCK_S, max(armed))
    blocks = sum(int(a // block) for a in armed)
    if blocks < MIN_BLOCKS:
        raise CalibrationError("logs", f"{len(logs)} log(s) with {sum(armed):g} s armed in "
                                       f"all give {blocks} block(s) of {block:g} s, fewer "
                                       f"than {MIN_BLOCKS} for the fit: give longer or more "
                                       "logs")


def _log_replay(scenario_yaml, log):
    """Worker: one log replayed through the FDI systems; what a calibration takes from
    it, and its mean estimate over the armed part (or why there is none)."""
    from .analyze import analyze  # Drake's systems: built here, in the worker

    scenario = calibration_scenario(load_scenario_text(scenario_yaml, "<calibration>"))
    result = analyze(scenario, log)
    try:
        replay = {"source": log.source, "duration": log.duration, **calibration_logs(result)}
        times, theta_hat = result.logs["theta_hat"]
        try:
            replay["estimate"] = armed_mean(times, theta_hat, scenario.detection.arm_time)
        except ValueError as e:
            replay["estimate_error"] = str(e)
        replay["wall_time_s"] = round(float(result.summary["wall_time_s"]), 2)
    finally:
        result.logs.close()
    return replay


def replay_logs(scenario: Scenario, logs, *, description, workers=1, scheduler=None,
                progress=True):
    """Each log replayed (`_log_replay`) on the campaign engine, in order."""
    text = scenario_to_yaml(scenario)
    return run_tasks(_log_replay, [(text, log) for log in logs], workers=workers,
                     scheduler=scheduler, description=description, progress=progress)


def identify_nominal(scenario: Scenario, replays):
    """(the identified nominal {name: value}, rounded for the fragment; its numbers)
    from the replays' armed mean estimates (`fdi.healthy_model.identified_nominal`)."""
    model = scenario.vehicle()
    usable = [r for r in replays if "estimate" in r and not r.get("error")]
    if not usable:
        reasons = "; ".join(f"{r['source']}: {r.get('error') or r.get('estimate_error')}"
                            for r in replays)
        raise CalibrationError("logs", f"no log gives a converged estimate ({reasons})")
    scale_index = model.scale_indices[0]
    reference = scenario.theta_nominal()
    for r in usable:  # the one-line error names the log
        own = r["estimate"][scale_index]
        if own == 0.0 or not np.isfinite(own):
            raise CalibrationError(
                "logs", f"{r['source']}: the estimate of {model.parameter_names[scale_index]} "
                        f"is {own:g}: it cannot fix the scale of the identified nominal")
    theta, scaled = identified_nominal([r["estimate"] for r in usable], reference,
                                       scale_index)
    names = model.parameter_names
    mapping = {name: rounded(float(x), NOMINAL_DIGITS) for name, x in zip(names, theta)}
    numbers = {"scale_parameter": names[scale_index],
               "scale_value": float(reference[scale_index]),
               "logs": [r["source"] for r in usable],
               "per_log": {r["source"]: dict(zip(names, map(float, row)))
                           for r, row in zip(usable, scaled)},
               "given": dict(zip(names, map(float, reference)))}
    return mapping, numbers


#: `choose_arm_time`'s candidates are this far apart, s.
ARM_TIME_STEP = 100.0
#: What ``calibrate --logs --arm-time`` takes: the scenario's arm time, or one chosen.
ARM_TIME_SOURCES = ("given", "auto")


def settled_from(replays, step=ARM_TIME_STEP):
    """When every replay's estimate has settled (``fdi.arming.settled_start``).
    CalibrationError when none did."""
    usable = [r for r in replays if not r.get("error")]
    try:
        return settled_start(list(estimate_settled_times(usable).values()), step)
    except ValueError as e:
        raise CalibrationError("detection.arm_time", str(e)) from None


def armed_estimates(replays, arm_time):
    """Each replay's mean estimate from `arm_time` on, in place of the one its worker took
    from the scenario's: from the thinned estimate (one sample per isolator evaluation)."""
    for replay in replays:
        if replay.get("error") or "isolation_logs" not in replay:
            continue
        replay.pop("estimate", None)
        try:
            replay["estimate"] = armed_mean(*replay["isolation_logs"]["theta_hat"], arm_time)
        except ValueError as e:
            replay["estimate_error"] = str(e)


def choose_arm_time(scenario: Scenario, replays, settled, step=ARM_TIME_STEP):
    """``fdi.arming.arm_time_from_logs`` on the replays: the detector's statistics with
    the scenario's settings and the channel scales of the logs' settled part (from
    `settled` s), candidates from ``detection.arm_time`` on. CalibrationError when no
    log reaches the settled part."""
    usable = [r for r in replays if not r.get("error")]
    d = scenario.detection
    statistic, _, _ = uncapped_statistic(dataclasses.replace(
        scenario, detection=dataclasses.replace(d, arm_time=settled)), usable)

    def statistic_of(replay, arm_time):
        times = np.asarray(replay["times"])
        return times, replay_statistic(statistic, times, replay["dv"], replay["dv_nominal"],
                                       arm_time)
    try:
        return arm_time_from_logs(statistic_of, usable, d.arm_time, settled, step, MARGIN)
    except ValueError as e:
        raise CalibrationError("detection.arm_time", str(e)) from None


def for_arm_time_choice(scenario: Scenario, replays):
    """`replays` as an arm-time choice reads them: with a latched ``detection.nominal``
    the nominal error zeroed, since that nominal is the estimate of the very arm time
    being chosen (the velocity error alone decides); as they are otherwise."""
    if scenario.detection.nominal == NOMINAL_GIVEN:
        return replays
    return [{**r, "dv_nominal": np.zeros_like(r["dv_nominal"])} for r in replays]


def check_restarts(scenario: Scenario, restarts, logs):
    """CalibrationError unless `restarts` is a whole number 0..len(logs), and, when > 0,
    the isolator is the relative method behind the gate (the settle time is the gate's)."""
    if isinstance(restarts, bool) or not isinstance(restarts, int) \
            or not 0 <= restarts <= len(logs):
        raise CalibrationError("restarts", f"must be a whole number 0..{len(logs)} (the "
                                           f"number of logs), got {restarts!r}")
    if restarts and (scenario.isolation.method != "relative" or not scenario.isolation.gate):
        raise CalibrationError("restarts", "needs isolation.method relative with gate: true "
                                           "(the settle time is the gate's)")


def calibrate_from_logs(scenario: Scenario, logs, false_alarms_per_hour,
                        nominal="identified", *, arm_time="given", restarts=0, workers=1,
                        scheduler=None, progress=True):
    """The calibration fragment of `scenario` from healthy RecordedLogs, and its numbers
    (as ``calibration.calibration_fragment``, plus the logs, the identified nominal and
    the supported rate). `nominal`: "identified" (the logs' healthy model, then a second
    replay with it) or "given" (the scenario's). `arm_time`: "given" (the scenario's
    ``detection.arm_time``) or "auto" (`choose_arm_time`, from the scenario's on; the
    fragment then sets it). `restarts` > 0: the first `restarts` logs also give restarted
    replays, from which the isolation's settle_time, rel_tols and zero_floors
    (``restart_calibration``; none when no settle time passes, the healthy tolerances
    then kept). LogError for a log that cannot be used, CalibrationError for data that
    cannot give a calibration."""
    if arm_time not in ARM_TIME_SOURCES:
        raise CalibrationError("arm_time", f"must be one of {', '.join(ARM_TIME_SOURCES)}, "
                                           f"got {arm_time!r}")
    check_restarts(scenario, restarts, logs)
    if nominal not in NOMINAL_SOURCES:
        raise CalibrationError("nominal", f"must be one of {', '.join(NOMINAL_SOURCES)}, "
                                          f"got {nominal!r}")
    if not 0.0 < false_alarms_per_hour < 1.0:
        raise CalibrationError("false_alarms_per_hour",
                               f"must be in (0, 1), got {false_alarms_per_hour!r}")
    from .arm_pilot import choose_on_healthy_runs, is_auto, with_arm_time

    scenario_auto = is_auto(scenario.detection.arm_time)
    if scenario_auto:  # the scenario's own rule, on the logs in place of a pilot run
        if arm_time == "given":
            raise CalibrationError("arm_time", "the scenario's detection.arm_time is auto: "
                                               "choose it from the logs (auto) or give a number")
        scenario = with_arm_time(scenario, 0.0)
    check_logs(scenario, logs)
    engine = dict(workers=workers, scheduler=scheduler, progress=progress)
    replays = replay_logs(scenario, logs, description="replaying logs (given nominal)",
                          **engine)
    choice = chosen = None
    if arm_time == "auto":  # on the first replays: the estimator's do not use the nominal
        if scenario_auto:
            chosen, auto_basis = choose_on_healthy_runs(
                scenario, replays, max(log.duration for log in logs))
        else:
            choice = choose_arm_time(scenario, for_arm_time_choice(scenario, replays),
                                     settled_from(replays))
            chosen = choice.arm_time
        scenario = with_arm_time(scenario, chosen)
        check_logs(scenario, logs)
        armed_estimates(replays, chosen)
    identified, now_given = None, {}
    if nominal == "identified":
        mapping, identified = identify_nominal(scenario, replays)
        # the identified healthy model takes the place of a latched nominal, the
        # detector's and the isolator's (a model without trusted values latches both)
        now_given = {section: {"nominal": NOMINAL_GIVEN}
                     for section in ("detection", "isolation")
                     if getattr(scenario, section).nominal != NOMINAL_GIVEN}
        scenario = validate(dataclasses.replace(scenario, nominal=mapping, **{
            section: dataclasses.replace(getattr(scenario, section), nominal=NOMINAL_GIVEN)
            for section in now_given}), "<identified nominal>")
        replays = replay_logs(scenario, logs, description="replaying logs (identified "
                                                          "nominal)", **engine)
    elif chosen is not None and scenario.detection.nominal != NOMINAL_GIVEN:
        # a latched detector again, latching at the chosen arm time as it will run
        replays = replay_logs(scenario, logs, description="replaying logs (latched nominal)",
                              **engine)
    fragment, numbers = calibration_fragment(scenario, replays, false_alarms_per_hour)
    if "isolation" not in fragment:
        raise CalibrationError("logs", "no isolator evaluation after detection.arm_time")
    if chosen is not None:
        fragment["detection"] = {**fragment["detection"], "arm_time": chosen}
    if choice is not None:
        numbers["arm_time_choice"] = choice._asdict()
    elif chosen is not None:
        numbers["arm_time_auto"] = auto_basis
    for section, setting in now_given.items():
        fragment[section] = {**fragment.get(section, {}), **setting}
    if identified is not None:
        fragment = {"nominal": mapping, **fragment}
    # The hours the detector actually watched: a replay that stopped early (its
    # estimator diverged) shows nothing about the rest of its log.
    watched = sum(log.duration - scenario.detection.arm_time
                  for log, r in zip(logs, replays) if not r.get("error")) / 3600.0
    if watched <= 0.0:
        raise CalibrationError("logs", "every replay stopped early: "
                               + "; ".join(f"{r['source']}: {r['error']}" for r in replays))
    supported = supported_false_alarm_rate(watched)
    numbers["outlier_logs"] = outlier_logs(replays, scenario.detection.arm_time)
    numbers.update({
        "nominal": nominal, "identified_nominal": identified,
        "log_durations_s": [float(log.duration) for log in logs],
        "watched_hours": round(watched, 6), "supported_false_alarms_per_hour": supported,
        "supported_confidence": CONFIDENCE,
        "target_supported": false_alarms_per_hour >= supported,
        "replay_wall_time_s": [r["wall_time_s"] for r in replays]})
    if restarts:
        from .restart_calibration import settle_time_from_restarts
        calibrated = merge_fragment(scenario, fragment, "<log calibration>")
        found, numbers["restarts"] = settle_time_from_restarts(calibrated, logs, restarts,
                                                               **engine)
        if found is not None:
            fragment["isolation"] = {**fragment["isolation"], **found}
    return fragment, numbers


#: How the header names the scenario's estimator.
ESTIMATOR_NAMES = {"nsaid": "NS-AID", "rls": "RLS", "ekf": "the EKF"}

#: A log whose armed velocity error (RMS of NS-AID's dv) is this many times the other
#: logs' median is named: on the BlueROV2 one replay whose estimate blew up (30 x the
#: others') set every channel scale and tolerance of the calibration.
OUTLIER_FACTOR = 5.0


def outlier_logs(replays, arm_time, factor=OUTLIER_FACTOR) -> dict:
    """{log source: its armed dv RMS over the median of the other logs'} for the replays
    above `factor` x (with 3 logs or more; fewer cannot say which one is off)."""
    rms = {}
    for r in replays:
        if r.get("error"):
            continue
        armed = np.asarray(r["times"]) >= arm_time
        dv = np.asarray(r["dv"])[armed]
        if dv.size:
            rms[str(r["source"])] = float(np.sqrt(np.mean(np.sum(dv ** 2, axis=1))))
    out = {}
    if len(rms) < 3:
        return out
    for source, x in rms.items():
        others = np.median([y for k, y in rms.items() if k != source])
        if others > 0.0 and x > factor * others:
            out[source] = round(x / others, 3)
    return out


def outlier_statement(outliers) -> str:
    """One line naming the logs `outlier_logs` found."""
    return ("NS-AID's velocity error on " + ", ".join(
        f"{log} is {ratio:.3g} x the other logs' median" for log, ratio in outliers.items())
        + ": a replay that diverged, or a log that is not healthy; its spread sets the "
        "scales and tolerances: leave it out and calibrate again")


def support_statement(numbers) -> str:
    """One line: the rate the logs show, and whether the target is shown or extrapolated."""
    hours, supported = numbers["watched_hours"], numbers["supported_false_alarms_per_hour"]
    target = numbers["false_alarms_per_hour"]
    shown = (f"no false alarm in {hours:.4g} h armed shows a rate below {supported:.3g} per "
             f"hour ({-np.log1p(-numbers['supported_confidence']):.2g} / T, "
             f"{100 * numbers['supported_confidence']:g} %)")
    if numbers["target_supported"]:
        return f"{shown}: the target {target:g} per hour is shown by the data"
    needed = supported * hours / target
    return (f"{shown}: the target {target:g} per hour is below it, an extrapolation of the "
            f"Gumbel fit that the data do not show (that needs {needed:.3g} h of healthy "
            "logs)")


def held_out_statement(numbers) -> str:
    """One line: each signal's worst held-out log (its largest value over the threshold
    the other logs give, ``calibration.held_out_ratios``), and which logs crossed it."""
    parts, crossed_any = [], False
    for signal in SIGNALS:
        ratios = {log: r for log, r in numbers[signal]["held_out_ratio"].items()
                  if r is not None}
        if not ratios:
            parts.append(f"{signal}: no log can be held out")
            continue
        crossed = [log for log, r in ratios.items() if r >= 1.0]
        crossed_any = crossed_any or bool(crossed)
        part = f"{signal} up to {max(ratios.values()):.3g} x"
        if crossed:
            part += f" (crossed by {len(crossed)} of {len(ratios)}: {', '.join(crossed)})"
        parts.append(part)
    line = ("held out, each log's largest value over the threshold from the others: "
            + "; ".join(parts))
    if crossed_any:
        line += (": the logs do not pin the statistic's tail; expect more false alarms "
                 "than the target until more healthy logs are added")
    return line


def auto_arm_time_statement(basis) -> str:
    """One line: the arm time of a scenario's ``detection.arm_time: auto`` chosen on the
    logs (``arm_pilot.choose_on_healthy_runs``) and why."""
    if "settled_from" in basis:
        return (f"arm time {basis['arm_time']:g} s (detection.arm_time auto): the logs' "
                f"statistics stay above the scenario's thresholds / {basis['margin']:g} to "
                f"their end, so armed where they reach their settled level (from "
                f"{basis['settled_from']:g} s)")
    return (f"arm time {basis['arm_time']:g} s (detection.arm_time auto): the earliest "
            f"100 s step from which every log's statistics stay within the scenario's "
            f"thresholds / {basis['margin']:g}")


def arm_time_statement(choice) -> str:
    """One line: the arm time chosen from the logs (`choose_arm_time`) and why."""
    settled = ", ".join(f"{s} {x:.4g}" for s, x in zip(SIGNALS, choice["settled_largest"]))
    tried = "; ".join(f"{t:g} s: " + ", ".join(f"{x:.4g}" for x in row)
                      for t, row in choice["candidates"].items())
    within = f"{choice['margin']:g} x them"
    if not choice["candidates"]:
        return (f"arm time {choice['arm_time']:g} s, the scenario's: every estimate had "
                f"settled before it in the logs (from {choice['settled_from']:g} s)")
    if choice["arm_time"] >= choice["settled_from"]:
        why = f"no earlier candidate stays within {within}"
    else:
        why = f"the earliest from which every log stays within {within}"
    return (f"arm time {choice['arm_time']:g} s, chosen from the logs (replayed with the "
            f"scenario's nominal): the largest values once every estimate had settled (from "
            f"{choice['settled_from']:g} s) are "
            f"{settled}; {why} (largest from each candidate until then: {tried})")


def restart_statement(r) -> str:
    """One line: the settle time the restarted replays gave (``restart_calibration``), or
    why there is none."""
    faulted = sum(1 for c in r["cases"].values() if c["component"] is not None)
    what = (f"restarted replays ({faulted} on {len(r['restarted_logs'])} log(s), NS-AID "
            f"started at the nominal with one component x{r['factor']:g}, armed from "
            f"{r['arm_time_s']:g} s)")
    if r["settle_time"] is None:
        return (f"{what}: no settle time ({r['problem']}); isolation keeps the healthy "
                "logs' tolerances and no settle_time")
    return (f"{what}: settle_time {r['settle_time']:g} s, the smallest candidate with no "
            "wrong report in any held-out restart; rel_tols and zero_floors from the "
            "restarts and the unperturbed replays with it")


def yaml_header(numbers, scenario_source, scenario: Scenario) -> str:
    """The comment header of calibration.yaml for a calibration from logs."""
    n = numbers
    logs = ", ".join(f"{name} ({duration:g} s)"
                     for name, duration in zip(n["logs"], n["log_durations_s"]))
    choice = n.get("arm_time_choice") or n.get("arm_time_auto")
    armed = choice["arm_time"] if choice else scenario.detection.arm_time
    lines = [
        f"fdi-drake calibrate --logs: FDI settings for {scenario_source}"
        + (f" ({scenario.name})" if scenario.name else "") + " from recorded healthy logs",
        f"statistic {n['statistic']}; {n['runs']} log(s), assumed fault-free: {logs}; "
        f"armed from {armed:g} s: {n['armed_hours']:.4g} h armed in all",
    ]
    if choice:
        lines.append(arm_time_statement(choice) if "arm_time_choice" in n
                     else auto_arm_time_statement(choice))
    if n["nominal"] == "identified":
        i = n["identified_nominal"]
        part = f"part from {choice['arm_time']:g} s" if choice else "armed part"
        estimator = ESTIMATOR_NAMES.get(scenario.estimator.method, scenario.estimator.method)
        lines.append(f"nominal: identified from the logs ({estimator}'s estimate averaged "
                     f"over each log's {part}, scaled to {i['scale_parameter']} = "
                     f"{i['scale_value']:g}, median over the logs, the scenario's zeros kept); "
                     "the thresholds and tolerances below are computed with it")
    else:
        lines.append("nominal: the scenario's (--nominal given)")
    lines += fit_lines(n)
    lines.append("what the data support: " + support_statement(n))
    lines.append(held_out_statement(n))
    if "restarts" in n:
        lines.append(restart_statement(n["restarts"]))
    lines.append("paste into the scenario:")
    return "".join(f"# {line}\n" for line in lines)
