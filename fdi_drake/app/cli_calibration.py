"""The command line's calibration and commissioning subcommands: calibrate (simulated or from
logs), identify-lag, tune-baseline, explore-gains (calibrate-isolation:
``cli_calibrate_isolation``).
"""

import sys
from pathlib import Path

from ..config.scenario import load_scenario
from .cli_common import (EXIT_FAILED, UsageError, _campaign_workers, _check_out_dir,
                         _check_scheduler, _number, _progress_printer, _read_log,
                         _refuse_auto_arm_time, _resolve_arm_time, _seed, _where)


DEFAULT_CALIBRATION_HOURS = "10"


def cmd_calibrate(args):
    scenario = load_scenario(args.scenario)
    if args.logs is not None and args.hours is not None:
        raise UsageError("--logs, --hours: give one, not both (--hours simulates the "
                         "scenario, --logs calibrates on recorded logs)")
    if args.logs is None and args.restarts is not None:
        raise UsageError("--restarts: only with --logs")
    if args.logs is None and args.nominal is not None:
        raise UsageError("--nominal: only with --logs (the simulated calibration uses the "
                         "scenario's nominal)")
    if args.logs is None and args.arm_time is not None:
        raise UsageError("--arm-time: only with --logs (the simulated calibration uses the "
                         "scenario's arm time)")
    out = _check_out_dir(args.out)
    rate = _number(args.false_alarms_per_hour, "--false-alarms-per-hour")
    if not 0.0 < rate < 1.0:
        raise UsageError("--false-alarms-per-hour: must be in (0, 1), got "
                         f"{args.false_alarms_per_hour}")
    if args.logs is not None:
        return _calibrate_from_logs(args, scenario, out, rate)
    import time

    from . import calibration  # no Drake systems are built in this process
    from .campaign import CampaignError, check_workers

    hours = _number(DEFAULT_CALIBRATION_HOURS if args.hours is None else args.hours,
                    "--hours")
    scenario, arm_basis = _resolve_arm_time(scenario, args.scenario, args.quiet)
    try:
        workers = check_workers(args.workers)
        runs = calibration.number_of_runs(scenario, hours)
    except CampaignError as e:
        raise UsageError(f"--workers: {e.problem}") from None
    except calibration.CalibrationError as e:
        option = "--hours" if e.setting == "hours" else args.scenario
        raise UsageError(f"{option}: {e.problem}") from None
    _check_scheduler(args)
    if not args.quiet:
        seeds = calibration.calibration_seeds(runs)
        print(f"fdi-drake: calibrating {args.scenario} ({scenario.detection.statistic}): "
              f"{runs} fault-free runs of {scenario.duration:g} s, seeds {seeds[0]}.."
              f"{seeds[-1]}, {min(workers, runs)} workers", file=sys.stderr)
    start = time.perf_counter()
    runs_logs = calibration.run_calibration(scenario, hours, workers=workers,
                                            scheduler=args.scheduler, progress=not args.quiet)
    try:
        fragment, numbers = calibration.calibration_fragment(scenario, runs_logs, rate)
    except calibration.CalibrationError as e:
        raise UsageError(f"{args.scenario}: {e}") from None
    numbers["wall_time_s"] = round(time.perf_counter() - start, 1)
    if arm_basis is not None:  # the thresholds hold from this arm time on: the fragment says so
        fragment["detection"]["arm_time"] = arm_basis["arm_time"]
        numbers["arm_time_auto"] = arm_basis
    calibration.write_calibration(fragment, numbers, out, scenario_source=args.scenario,
                                  scenario=scenario)
    if not args.quiet:
        d = fragment["detection"]
        print(f"fdi-drake: thresholds velocity_error {d['velocity_error_threshold']:g}, "
              f"nominal_error {d['nominal_error_threshold']:g} (largest seen "
              f"{numbers['velocity_error']['largest']:.4g}, "
              f"{numbers['nominal_error']['largest']:.4g}); wrote {out}", file=sys.stderr)
    _warn_arm_time(numbers, scenario)
    return 0


def _warn_arm_time(numbers, scenario):
    """The calibration's check on detection.arm_time, printed even with --quiet."""
    from .calibration import arm_time_warning

    warning = arm_time_warning(numbers, scenario.detection.arm_time)
    if warning:
        print(f"fdi-drake: warning: {warning}", file=sys.stderr)


def _calibrate_from_logs(args, scenario, out, rate):
    """``calibrate --logs``: the calibration from recorded healthy logs
    (``log_calibration.calibrate_from_logs``), every log checked before any replay."""
    import time

    from . import calibration, log_calibration
    from .campaign import CampaignError, check_workers
    from .recorded_log import LogError

    if not args.logs:
        raise UsageError("--logs: no log files given")
    nominal = args.nominal or log_calibration.NOMINAL_SOURCES[0]
    if nominal not in log_calibration.NOMINAL_SOURCES:
        raise UsageError(f"--nominal: must be one of "
                         f"{', '.join(log_calibration.NOMINAL_SOURCES)}, got {nominal!r}")
    arm_time = args.arm_time or log_calibration.ARM_TIME_SOURCES[0]
    if arm_time not in log_calibration.ARM_TIME_SOURCES:
        raise UsageError(f"--arm-time: must be one of "
                         f"{', '.join(log_calibration.ARM_TIME_SOURCES)}, got {arm_time!r}")
    from .arm_pilot import is_auto
    if is_auto(scenario.detection.arm_time):  # the scenario's rule, on the logs
        if args.arm_time == "given":
            raise UsageError(f"--arm-time given: {args.scenario}'s detection.arm_time is "
                             "auto; give --arm-time auto (chosen from the logs) or a number "
                             "in the scenario")
        arm_time = "auto"
    try:
        workers = check_workers(args.workers)
    except CampaignError as e:
        raise UsageError(f"--workers: {e.problem}") from None
    restarts = 0 if args.restarts is None else _seed(args.restarts, "--restarts")
    logs = [_read_log(path, scenario) for path in args.logs]
    try:
        log_calibration.check_restarts(scenario, restarts, logs)
    except calibration.CalibrationError as e:
        raise UsageError(f"--restarts: {e.problem}") from None
    try:
        log_calibration.check_logs(scenario, logs)
    except LogError as e:
        raise UsageError(str(e)) from None
    except calibration.CalibrationError as e:
        raise UsageError(f"--logs: {e.problem}") from None
    _check_scheduler(args)
    workers = min(workers, len(logs))
    if not args.quiet:
        hours = sum(log.duration for log in logs) / 3600.0
        passes = "twice (the given, then the identified nominal)" if nominal == "identified" \
            else "once (the given nominal)"
        print(f"fdi-drake: calibrating {args.scenario} ({scenario.detection.statistic}) from "
              f"{len(logs)} log(s), {hours:.4g} h in all, each replayed {passes}"
              + (f", {restarts} of them restarted per component" if restarts else "")
              + ", " + _where(args, workers),
              file=sys.stderr)
    start = time.perf_counter()
    try:
        fragment, numbers = log_calibration.calibrate_from_logs(
            scenario, logs, rate, nominal, arm_time=arm_time, restarts=restarts,
            workers=workers,
            scheduler=args.scheduler, progress=not args.quiet)
    except LogError as e:
        raise UsageError(str(e)) from None
    except calibration.CalibrationError as e:
        raise UsageError(f"{args.scenario}: {e}") from None
    numbers["wall_time_s"] = round(time.perf_counter() - start, 1)
    calibration.write_calibration(fragment, numbers, out, scenario_source=args.scenario,
                                  scenario=scenario, header=log_calibration.yaml_header)
    if not args.quiet:
        d = fragment["detection"]
        print(f"fdi-drake: thresholds velocity_error {d['velocity_error_threshold']:g}, "
              f"nominal_error {d['nominal_error_threshold']:g} (largest seen "
              f"{numbers['velocity_error']['largest']:.4g}, "
              f"{numbers['nominal_error']['largest']:.4g})", file=sys.stderr)
        print(f"fdi-drake: {log_calibration.support_statement(numbers)}", file=sys.stderr)
        print(f"fdi-drake: {log_calibration.held_out_statement(numbers)}", file=sys.stderr)
        if "arm_time_choice" in numbers:
            print("fdi-drake: "
                  + log_calibration.arm_time_statement(numbers["arm_time_choice"]),
                  file=sys.stderr)
        elif "arm_time_auto" in numbers:
            print("fdi-drake: "
                  + log_calibration.auto_arm_time_statement(numbers["arm_time_auto"]),
                  file=sys.stderr)
        if restarts and numbers["restarts"]["settle_time"] is not None:
            print(f"fdi-drake: {log_calibration.restart_statement(numbers['restarts'])}",
                  file=sys.stderr)
        print(f"fdi-drake: {len(logs)} log(s) in {numbers['wall_time_s']:g} s; wrote {out}",
              file=sys.stderr)
    if not {"arm_time_choice", "arm_time_auto"} & set(numbers):  # a chosen one answers it
        _warn_arm_time(numbers, scenario)
    if numbers.get("outlier_logs"):  # even with --quiet
        print("fdi-drake: warning: "
              + log_calibration.outlier_statement(numbers["outlier_logs"]), file=sys.stderr)
    if restarts and numbers["restarts"]["settle_time"] is None:  # even with --quiet
        print(f"fdi-drake: warning: --restarts: "
              f"{log_calibration.restart_statement(numbers['restarts'])}", file=sys.stderr)
    return 0


def cmd_identify_lag(args):
    """The candidate lags' velocity errors and the identified lag (``lag_identification``),
    on stdout; progress on stderr."""
    import math

    import numpy as np

    from ..fdi.actuator_lag import identified_lag, lag_scores

    scenario = load_scenario(args.scenario)
    _refuse_auto_arm_time(scenario, args.scenario, "identify-lag (recorded logs)")
    lags = [_number(v, "--lags") for v in args.lags]
    if len(lags) < 3 or any(not math.isfinite(v) or v < 0 for v in lags) \
            or any(b <= a for a, b in zip(lags, lags[1:])):
        raise UsageError("--lags: at least 3 finite lags >= 0 s in increasing order")
    if args.fragment and not Path(args.fragment).resolve().parent.is_dir():
        raise UsageError(f"--fragment {args.fragment}: its folder does not exist")
    logs = [_read_log(path, scenario) for path in args.logs]
    arm = scenario.detection.arm_time
    for log in logs:
        if log.duration <= arm:
            raise UsageError(f"{log.source}: {log.duration:g} s long, it does not reach "
                             f"detection.arm_time = {arm:g} s: nothing of it is armed")
    from . import lag_identification  # Drake loads here, after the checks

    def progress(lag, log):
        if not args.quiet:
            print(f"fdi-drake: lag {lag:g} s: replaying {log.source}", file=sys.stderr)

    try:
        powers = lag_identification.armed_powers(scenario, logs, lags, progress)
    except lag_identification.LagScanError as e:
        print(f"fdi-drake: {e}", file=sys.stderr)
        return EXIT_FAILED
    print("lag (s) | velocity error rms per channel | score")
    for lag, power, score in zip(lags, powers, lag_scores(powers)):
        print(f"{lag:7.3f} | " + " ".join(f"{v:.5f}" for v in np.sqrt(power))
              + f" | {score:.3f}")
    try:
        lag = identified_lag(lags, powers)
    except ValueError as e:
        print(f"fdi-drake: {e}", file=sys.stderr)
        return EXIT_FAILED
    print(f"identified lag: {lag:.3f} s")
    if args.fragment:
        lag_identification.write_fragment(args.fragment, lag, lags, powers, args.logs)
        if not args.quiet:
            print(f"fdi-drake: wrote {args.fragment}", file=sys.stderr)
    return 0


def cmd_tune_baseline(args):
    """A baseline estimator's setting scored on calibration runs with another fault
    (``baseline_tuning``: the runs; ``fdi.baseline_tuning``: the criterion and choice)."""
    import time

    from . import baseline_tuning as tune

    scenario = load_scenario(args.scenario)
    scenario, _ = _resolve_arm_time(scenario, args.scenario, args.quiet)
    method = args.estimator
    if method not in tune.ESTIMATORS:
        raise UsageError(f"--estimator: expected {' or '.join(tune.ESTIMATORS)} (the "
                         f"baselines), got {method!r}")
    values = [_number(v, "--values") for v in args.values]
    seeds = [_seed(s, "--seeds") for s in args.seeds]
    checks = (("--values", lambda: tune.check_values(method, values)),
              ("--seeds", lambda: tune.check_seeds(seeds)))
    for option, check in checks:
        try:
            check()
        except ValueError as e:
            raise UsageError(f"{option}: {e}") from None
    try:
        fault_time = tune.fault_time_of(scenario, None if args.fault_time is None
                                        else _number(args.fault_time, "--fault-time"))
    except ValueError as e:
        raise UsageError(f"{'--fault-time' if args.fault_time else args.scenario}: "
                         f"{e}") from None
    try:
        component = tune.fault_component(scenario, args.fault)
    except ValueError as e:
        raise UsageError(f"{'--fault' if args.fault else args.scenario}: {e}") from None
    out = _check_out_dir(args.out)
    runs = len(values) * len(seeds)
    workers = _campaign_workers(args, runs)
    setting = tune.tuned_setting(scenario, method)
    if not args.quiet:
        print(f"fdi-drake: tuning {method} {setting} on {args.scenario}: {len(values)} "
              f"values x seeds {', '.join(map(str, seeds))}, {component} at half at "
              f"{fault_time:g} s, runs of {scenario.duration:g} s, "
              + _where(args, workers),
              file=sys.stderr)
    start = time.perf_counter()
    numbers = tune.run_tuning(scenario, method, values, seeds, component=component,
                              fault_time=fault_time, workers=workers,
                              scheduler=args.scheduler, progress=not args.quiet)
    numbers["scenario_file"] = str(args.scenario)
    numbers["wall_time_s"] = round(time.perf_counter() - start, 1)
    tune.write_tuning(out, numbers)
    for v in numbers["values"]:
        print(f"{setting} {v['value']:g}: criterion {v['criterion']:.4f}, ratio off the "
              f"truth's by {v['ratio_offset']:.3f}")
    if numbers["chosen"] is None:
        print(f"fdi-drake: error: every value's runs stopped or diverged; nothing chosen "
              f"(wrote {out})", file=sys.stderr)
        return EXIT_FAILED
    print(f"chosen: {setting} {numbers['chosen']:g}")
    print(f"paste into the scenario: {tune.fragment_line(numbers)}")
    if not args.quiet:
        print(f"fdi-drake: {runs} runs in {numbers['wall_time_s']:g} s; wrote {out}",
              file=sys.stderr)
    return 0


def cmd_explore_gains(args):
    """NS-AID's gains by a greedy search on runs of the scenario (``gain_exploration``:
    the runs; ``fdi.gain_search``: the cost and the search)."""
    import math
    import time

    from . import gain_exploration as explore

    scenario = load_scenario(args.scenario)
    scenario, _ = _resolve_arm_time(scenario, args.scenario, args.quiet)
    try:
        names = explore.check_gains(scenario, args.gains)
    except ValueError as e:
        raise UsageError(f"--gains: {e}") from None
    factors = [_number(f, "--factors") for f in args.factors]
    if not factors or not all(math.isfinite(f) and f > 0.0 and f != 1.0 for f in factors):
        raise UsageError("--factors: expected finite numbers > 0 other than 1")
    try:
        rounds = int(args.rounds)
    except ValueError:
        rounds = 0
    if rounds < 1:
        raise UsageError(f"--rounds: expected an integer >= 1, got {args.rounds!r}")
    out = _check_out_dir(args.out)
    workers = _campaign_workers(args, len(factors))
    say = _progress_printer(args)
    say(f"searching {', '.join(names)} of {args.scenario} by factors "
        f"{', '.join(f'{f:g}' for f in factors)}, at most {rounds} rounds of "
        f"{len(names) * len(factors)} runs of {scenario.duration:g} s, "
        + _where(args, workers))
    start = time.perf_counter()
    numbers = explore.explore_gains(scenario, names, factors=factors, rounds=rounds,
                                    workers=workers, scheduler=args.scheduler,
                                    progress=not args.quiet, report=say)
    numbers["scenario_file"] = str(args.scenario)
    numbers["wall_time_s"] = round(time.perf_counter() - start, 1)
    explore.write_search(out, numbers)
    if numbers["fragment"] is None:
        print(f"fdi-drake: error: every trial stopped (diverged); nothing found (wrote "
              f"{out})", file=sys.stderr)
        return EXIT_FAILED
    print(f"cost: {numbers['best_cost']:.4g} (from {numbers['trials'][0]['cost']:.4g})")
    print(f"paste into the scenario: {explore.fragment_line(numbers)}")
    say(f"{len(numbers['trials'])} runs in {numbers['wall_time_s']:g} s; wrote {out}")
    return 0
