"""The command line: ``fdi-drake run SCENARIO.yaml --out DIR`` and friends.

Size: the parser and a handler per subcommand in one file; to be split into modules per
command (issue 18, item 5).
"""

import argparse
import dataclasses
import re
import sys
import tempfile
from pathlib import Path

from .engine import EngineError
from ..config.scenario import ScenarioError, load_scenario, scenario_warnings, validate, with_seed

EXIT_USAGE = 2      # the user's mistake: bad scenario, bad arguments
EXIT_FAILED = 1     # the run itself failed (diverged); what it logged is still written


class UsageError(Exception):
    """A mistake on the command line, reported in one line."""


def _number(text, option):
    """A command-line number, or a UsageError naming the option."""
    try:
        return float(text)
    except ValueError:
        raise UsageError(f"{option}: expected a number, got {text!r}") from None


def _seed(text, option):
    """A seed given on the command line: an integer >= 0, or a UsageError naming it."""
    try:
        seed = int(text)
    except ValueError:
        raise UsageError(f"{option}: expected an integer >= 0, got {text!r}") from None
    if seed < 0:
        raise UsageError(f"{option}: expected an integer >= 0, got {text!r}")
    return seed


def _check_out_dir(path):
    """The output folder, checked before any simulation: it (or the nearest existing
    folder above it, where it will be created) must take a file."""
    out = Path(path)
    if out.exists() and not out.is_dir():
        raise UsageError(f"--out: {out} exists and is not a folder")
    parent = out.resolve().parent
    while not parent.exists():
        parent = parent.parent
    if not parent.is_dir():
        raise UsageError(f"--out: {parent} is not a folder")
    # Outputs are staged beside `out` and moved into it: both places must be writable.
    for folder in (parent, out) if out.is_dir() else (parent,):
        try:
            with tempfile.TemporaryFile(dir=folder):
                pass
        except OSError as e:
            raise UsageError(f"--out: cannot write in {folder}: "
                             f"{e.strerror or e}") from None
    return out


def cmd_run(args):
    scenario = load_scenario(args.scenario)
    if args.seed is not None:  # a trial run: its own sensor noise and current
        scenario = with_seed(scenario, _seed(args.seed, "--seed"))
    if args.without_faults:  # a healthy trial log (calibrate --logs)
        scenario = dataclasses.replace(scenario, faults=[])
    out = _check_out_dir(args.out)
    for note in scenario_warnings(scenario, args.scenario):
        print(f"fdi-drake: warning: {note}", file=sys.stderr)
    from .run import simulate  # Drake loads here, after the checks

    if not args.quiet:
        print(f"fdi-drake: running {args.scenario} ({scenario.duration:g} s simulated)",
              file=sys.stderr)
    return _simulate_and_write(scenario, scenario.duration, out, args.quiet,
                               lambda progress: simulate(scenario, progress=progress))


def _simulate_and_write(scenario, duration, out, quiet, simulate):
    """`simulate(progress)` with a progress bar, its outputs written to `out`, and what it
    found on stderr: the exit status of run and analyze."""
    from .run import Progress, write_outputs

    _warm_up(scenario, quiet)
    progress = None if quiet else Progress(duration)
    try:
        result = simulate(progress)
    finally:
        if progress is not None:
            progress.close()
    write_outputs(result, out)
    if result.error is not None:
        print(f"fdi-drake: error: {result.error}; wrote what was logged to {out}",
              file=sys.stderr)
        return EXIT_FAILED
    if not quiet:
        _print_findings(result.summary, duration, out)
    return 0


def _print_findings(summary, duration, out):
    onsets = ", ".join(f"{d['signal']} at {d['time']:.1f} s" for d in summary["detections"])
    last = summary["isolations"][-1] if summary["isolations"] else None
    print(f"fdi-drake: detections: {onsets or 'none'}", file=sys.stderr)
    if last:
        found = {"fault": f"k = {last['k']}, faulty = {last['faulty']}",
                 "healthy": "k = 0 (healthy)", "undecided": "undecided",
                 "unexplained": "unexplained (a fault is detected, but no fault set "
                                "explains it)"}[last["status"]]
        print(f"fdi-drake: last isolation at {last['time']:.0f} s: {found}", file=sys.stderr)
        if last.get("component_status") == "fault":
            print(f"fdi-drake: changed components: {', '.join(last['components'])}",
                  file=sys.stderr)
    print(f"fdi-drake: {duration / max(summary['wall_time_s'], 1e-9):.0f} simulated s per "
          f"wall s; wrote {out}", file=sys.stderr)


def _warm_up(scenario, quiet):
    """Compile (or load from numba's cache) the model's kernels, saying so when it takes
    a while: the first run on a machine compiles, later ones load the cache."""
    seconds = scenario.vehicle().warm_up()
    if not quiet and seconds > 0.5:
        print(f"fdi-drake: compiled the {scenario.model} kernels in {seconds:.1f} s "
              "(numba; cached for later runs)", file=sys.stderr)


def _read_log(path, scenario, to_play=False):
    """The log at `path` for `scenario`'s model; `to_play`: also checked as
    ``sensors.sampled`` plays it (``analyze`` checks it too, but only after Drake loads)."""
    from .recorded_log import LogError, check_sampled, read_log
    try:
        log = read_log(path, scenario.vehicle())
        if to_play and scenario.sensors.sampled:
            check_sampled(log, scenario.sensors.period)
        return log
    except LogError as e:
        raise UsageError(str(e)) from None


def cmd_analyze(args):
    scenario = load_scenario(args.scenario)
    out = _check_out_dir(args.out)
    log = _read_log(args.log, scenario, to_play=True)
    from .analyze import analyze  # Drake loads here, after the checks

    if not args.quiet:
        print(f"fdi-drake: analysing {args.log} ({len(log.t)} samples, {log.duration:g} s) "
              f"with {args.scenario}", file=sys.stderr)
    return _simulate_and_write(scenario, log.duration, out, args.quiet,
                               lambda progress: analyze(scenario, log, progress=progress))


def cmd_export(args):
    scenario = load_scenario(args.scenario)
    if Path(args.log).suffix.lower() != ".npz":
        raise UsageError(f"{args.log}: expected a run's logs.npz")
    out = Path(args.out)
    if out.is_dir() or not out.parent.resolve().is_dir():
        raise UsageError(f"--out: {out} must be a file in an existing folder")
    log = _read_log(args.log, scenario)
    from .recorded_log import write_csv
    write_csv(out, scenario.vehicle(), log)
    print(f"fdi-drake: wrote {out} ({len(log.t)} samples)", file=sys.stderr)
    return 0


def diagram_stem(scenario, source):
    """The file stem of a scenario's diagram: its `name`, else its file's stem, else the
    default model's name; characters other than letters, digits, '.', '-' and '_' as '_'
    (so a name cannot reach outside --out)."""
    stem = scenario.name or (Path(source).stem if source else scenario.model)
    stem = re.sub(r"[^\w.-]+", "_", stem).lstrip(".")
    return stem or scenario.model


def cmd_diagram(args):
    scenario = load_scenario(args.scenario) if args.scenario else None
    out = _check_out_dir(args.out)
    from ..systems.diagram import build_fdi_diagram
    from .output import staged_folder
    from .run import render_diagram
    from ..config.scenario import Scenario

    scenario = scenario or Scenario()
    stem = args.name if args.name is not None else diagram_stem(scenario, args.scenario)
    if not stem or Path(stem).name != stem or stem.startswith("."):
        raise UsageError(f"--name: {stem!r} is not a plain file stem")
    fdi = build_fdi_diagram(scenario)
    with staged_folder(out) as folder:
        svg = render_diagram(fdi.diagram, folder, stem=stem)
    print(f"fdi-drake: wrote {out / (stem + '.dot')}"
          + (f" and {out / (stem + '.svg')}" if svg else " (no Graphviz 'dot': no SVG)"),
          file=sys.stderr)
    return 0


def cmd_explain(args):
    """The run's evaluations per time bin by cause (``explain.explain_run``), on stdout."""
    import math

    from . import explain

    bin_width, start = _number(args.bin, "--bin"), _number(args.start, "--from")
    if not (math.isfinite(bin_width) and bin_width > 0):
        raise UsageError(f"--bin: expected a number of seconds > 0, got {args.bin!r}")
    if not math.isfinite(start):
        raise UsageError(f"--from: expected a finite number of seconds, got {args.start!r}")
    try:
        counts = explain.explain_run(args.run, bin_width, start)
    except explain.RunFolderError as e:
        raise UsageError(str(e)) from None
    if args.json:
        print(explain.as_json(counts, bin_width, start))
    else:
        print("\n".join(explain.table(counts) + [""] + explain.advice(counts)).rstrip())
    return 0


def cmd_identify_lag(args):
    """The candidate lags' velocity errors and the identified lag (``lag_identification``),
    on stdout; progress on stderr."""
    import math

    import numpy as np

    from ..fdi.actuator_lag import identified_lag, lag_scores

    scenario = load_scenario(args.scenario)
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


def cmd_models(args):
    """One line per model: its name, where it comes from, nq nv nu and its number of
    parameters (or why it does not load)."""
    from ..models.registry import ModelError, find_model, installed_models, load_model

    if args.names:  # the ones named, each checked as a scenario's model: would be
        try:
            rows = [(s, load_model(s), None) for s in map(find_model, args.names)]
        except ModelError as e:
            raise UsageError(str(e)) from None
    else:
        rows = installed_models()
    names = max(len(source.name) for source, _, _ in rows)
    origins = max(len(source.describe()) for source, _, _ in rows)
    for source, model, problem in rows:
        what = problem or (f"nq {model.nq}  nv {model.nv}  nu {model.nu}  "
                           f"{model.num_parameters} parameters")
        print(f"{source.name:<{names}}  {source.describe():<{origins}}  {what}")
    return 0


def cmd_isolability(args):
    scenario = load_scenario(args.scenario)
    out = _check_out_dir(args.out)
    import dataclasses
    import time

    from . import campaign  # no Drake systems are built in this process

    base = dataclasses.replace(scenario, faults=[])
    try:
        cases = campaign.campaign_cases(
            base, args.parameters, [_number(f, "--factors") for f in args.factors],
            _number(args.fault_time, "--fault-time"),
            offsets=[_number(d, "--offsets") for d in args.offsets or ()])
        methods = campaign.check_methods(args.methods)
        workers = campaign.check_workers(args.workers)
    except campaign.CampaignError as e:
        raise UsageError(f"--{e.setting.replace('_', '-')}: {e.problem}") from None
    for m in methods:  # e.g. --methods exhaustive on a scenario whose k_max only suits fast
        try:
            validate(dataclasses.replace(base, isolation=campaign.method_settings(base, m)),
                     args.scenario)
        except ScenarioError as e:
            raise UsageError(f"--methods {m}: {e}") from None
    workers = min(workers, len(cases))
    _check_scheduler(args)
    if not args.quiet:
        kinds = []
        for is_offset, what in ((False, "parameters x {} factors"),
                                (True, "zero parameters x {} offsets")):
            mine = [c for c in cases if (c.factor is None) == is_offset]
            names = len({c.parameter for c in mine})
            if names:
                kinds.append(f"{names} " + what.format(len(mine) // names))
        kinds = ", ".join(kinds)
        print(f"fdi-drake: isolability of {args.scenario}: {len(cases)} cases ({kinds}, fault at "
              f"{cases[0].fault_time:g} s of {scenario.duration:g} s), methods "
              f"{', '.join(methods)}, "
              + _where(args, workers),
              file=sys.stderr)
    start = time.perf_counter()
    rows = campaign.run_campaign(base, cases, methods, workers,
                                 progress=None if args.quiet else campaign.progress_printer(),
                                 scheduler=args.scheduler, progress_bar=not args.quiet)
    wall = time.perf_counter() - start
    settings = {"scenario_file": str(args.scenario), "workers": workers,
                "wall_time_s": round(wall, 1)}
    campaign.write_campaign(rows, out, scenario=base, cases=cases, methods=methods,
                            settings=settings)
    if not args.quiet:
        for m in methods:
            s = campaign.method_summary(rows, m)
            median = s["median_isolation_delay_s"]
            print(f"fdi-drake: {m}: {s['isolated']}/{s['cases']} isolated"
                  + ("" if median is None else f", median delay {median:.4g} s")
                  + f", {s['with_wrong_reports']} cases with wrong reports", file=sys.stderr)
        diverged = len({(r["parameter"], r["factor"], r.get("offset"))
                        for r in rows if r["error"]})
        if diverged:
            print(f"fdi-drake: {diverged} cases diverged (see the note column)",
                  file=sys.stderr)
        print(f"fdi-drake: {len(cases)} cases in {wall:.0f} s; wrote {out}", file=sys.stderr)
    return 0


def cmd_montecarlo(args):
    scenario = load_scenario(args.scenario)
    out = _check_out_dir(args.out)
    import time

    from . import campaign
    from . import montecarlo

    try:
        seeds = montecarlo.check_seeds(args.seeds)
        methods = campaign.check_methods(args.methods)
        workers = campaign.check_workers(args.workers)
        noise = (None if args.noise_levels is None
                 else montecarlo.check_noise_levels(scenario, args.noise_levels))
        speeds = (None if args.current_speeds is None
                  else montecarlo.check_current_speeds(args.current_speeds))
        window = montecarlo.check_detection_window(args.detection_window)
        if args.fault_cases is not None:
            cases = montecarlo.load_fault_cases(args.fault_cases, scenario)
            if args.fault_free and not any(not c.faults for c in cases):
                if any(c.name == montecarlo.FAULT_FREE_CASE for c in cases):
                    raise UsageError(f"--fault-free: {args.fault_cases} already has a case "
                                     f"named {montecarlo.FAULT_FREE_CASE!r} (with faults)")
                cases.append(montecarlo.FaultCase(montecarlo.FAULT_FREE_CASE, ()))
        else:
            cases = montecarlo.default_fault_cases(scenario, args.fault_free)
        estimators = montecarlo.check_estimators(args.estimators)
    except (campaign.CampaignError, montecarlo.MonteCarloError) as e:
        raise UsageError(f"--{e.setting.replace('_', '-')}: {e.problem}") from None
    _check_scheduler(args)
    tasks = montecarlo.montecarlo_tasks(scenario, seeds=seeds, estimators=estimators,
                                        methods=methods, noise_levels=noise,
                                        current_speeds=speeds, fault_cases=cases,
                                        detection_window=window)
    if not args.quiet:
        print(f"fdi-drake: Monte Carlo of {args.scenario}: {len(tasks)} runs of "
              f"{scenario.duration:g} s ({seeds} seeds x estimators "
              f"{', '.join(estimators)} x "
              f"{len(noise or [None])} noise levels x {len(speeds or [None])} current speeds "
              f"x {len(cases)} fault cases), methods {', '.join(methods)}, "
              + (f"on {args.scheduler}" if args.scheduler
                 else f"{min(workers, len(tasks))} workers"), file=sys.stderr)
    start = time.perf_counter()
    runs = montecarlo.run_montecarlo(
        scenario, seeds=seeds, estimators=estimators, methods=methods, noise_levels=noise,
        current_speeds=speeds, fault_cases=cases, detection_window=window,
        workers=min(workers, len(tasks)), scheduler=args.scheduler, progress=not args.quiet)
    wall = time.perf_counter() - start
    settings = {"scenario_file": str(args.scenario), "seeds": seeds,
                "estimators": list(estimators), "methods": list(methods),
                "noise_levels": None if noise is None else list(noise),
                "current_speeds": None if speeds is None else list(speeds),
                "fault_cases": [c.name for c in cases], "detection_window_s": window,
                "wall_time_s": round(wall, 1)}
    document = montecarlo.summarize(runs, scenario, settings)
    montecarlo.write_montecarlo(document, runs, out)
    if not args.quiet:
        for e, by_method in document["results"].items():
            for m, a in by_method.items():
                fa = a["false_alarms_per_hour"]
                missed = a["missed_detection_rate"]
                correct = a["isolation_correct_at_end_rate"]
                print(f"fdi-drake: {e}, {m}: "
                      + ("" if fa is None else f"{fa:.3g} false alarms/h, ")
                      + ("" if missed is None else f"{100 * missed:.0f} % missed, ")
                      + ("" if correct is None else f"{100 * correct:.0f} % correct at the end"),
                      file=sys.stderr)
        diverged = sum(1 for r in runs if r["error"])
        if diverged:
            print(f"fdi-drake: {diverged} runs diverged (see runs.json)", file=sys.stderr)
        print(f"fdi-drake: {len(runs)} runs in {wall:.0f} s; wrote {out}", file=sys.stderr)
    return 0


def _check_scheduler(args):
    """--workers and --scheduler exclude each other; an unreachable scheduler is refused
    before anything is printed or started."""
    if args.scheduler is None:
        return
    if args.workers is not None:
        raise UsageError("--scheduler: give --workers or --scheduler, not both")
    from .engine import probe_scheduler

    probe_scheduler(args.scheduler)


def _campaign_workers(args, tasks):
    """The local workers for `tasks` runs (at most one each), --workers and --scheduler
    checked before anything is printed or started."""
    from .campaign import CampaignError, check_workers

    try:
        workers = min(check_workers(args.workers), tasks)
    except CampaignError as e:
        raise UsageError(f"--workers: {e.problem}") from None
    _check_scheduler(args)
    return workers


def _progress_printer(args):
    """say(text): a "fdi-drake: " line on stderr, or nothing with --quiet."""
    if args.quiet:
        return lambda text: None
    return lambda text: print(f"fdi-drake: {text}", file=sys.stderr)


def _where(args, workers):
    """Where a campaign runs, for its first progress line."""
    return f"on {args.scheduler}" if args.scheduler else f"{workers} workers"


def _add_engine_arguments(parser):
    parser.add_argument("--workers", metavar="N",
                        help="worker processes of a local Dask cluster (default: the number "
                             "of CPUs; 1 runs serially in this process)")
    parser.add_argument("--scheduler", metavar="ADDRESS",
                        help="run on an existing Dask cluster (e.g. tcp://host:8786) "
                             "instead of a local one")
    parser.add_argument("--quiet", action="store_true", help="no progress on stderr")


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


def cmd_sweep(args):
    scenario = load_scenario(args.scenario)
    out = _check_out_dir(args.out)
    import time

    from . import campaign, mismatch_sweep as sweep
    from .montecarlo import MonteCarloError, check_seeds

    try:
        axes = sweep.check_axes(scenario, args.lags, args.reverse_ratios,
                                args.current_speeds, args.noise_levels)
        told = sweep.check_told_lag(args.told_lag)
        k = sweep.check_calibration_seeds(scenario, args.calibration_seeds)
        seeds = check_seeds(args.seeds)
        rate = sweep.check_false_alarms_per_hour(args.false_alarms_per_hour)
        workers = campaign.check_workers(args.workers)
        rows = sweep.sweep_rows(scenario, axes, told)
    except (sweep.SweepError, MonteCarloError, campaign.CampaignError) as e:
        raise UsageError(f"--{e.setting.replace('_', '-')}: {e.problem}") from None
    _check_scheduler(args)
    if not args.quiet:
        print(f"fdi-drake: sweep of {args.scenario}: {len(rows)} rows x ({k} healthy trial "
              f"runs, {2 * k} log replays, {seeds} evaluation seeds with and without the "
              f"faults), runs of {scenario.duration:g} s, "
              + _where(args, workers),
              file=sys.stderr)
    start = time.perf_counter()
    results = sweep.run_sweep(rows, calibration_runs=k, seeds=seeds,
                              false_alarms_per_hour=rate, workers=workers,
                              scheduler=args.scheduler, progress=not args.quiet)
    settings = {"scenario_file": str(args.scenario),
                "axes": {a: list(v) for a, v in axes.items()}, "told_lag": told,
                "calibration_seeds": k, "seeds": seeds, "false_alarms_per_hour": rate,
                "estimator": scenario.estimator.method,
                "methods": [sweep.own_method(scenario)],
                "wall_time_s": round(time.perf_counter() - start, 1)}
    sweep.write_sweep(results, out, settings, sweep.base_values(scenario))
    if not args.quiet:
        diverged = sum(len(r["divergences"]["trial_runs"])
                       + len(r["divergences"]["evaluation_runs"]) for r in results)
        failed = sum(1 for r in results if r["calibration"]["error"])
        print(f"fdi-drake: {len(rows)} rows in {settings['wall_time_s']:g} s; "
              f"{failed} calibrations failed, {diverged} runs diverged; wrote {out}",
              file=sys.stderr)
    return 0


def cmd_calibrate_isolation(args):
    """Isolation tolerances and settle time from runs with other faults
    (``calibrate_isolation``: the runs; ``fdi.other_fault_calibration``: the choice)."""
    import math
    import time

    from . import calibrate_isolation as iso
    from ..fdi.other_fault_calibration import choose_settle_time, tolerance_fragment

    scenario = load_scenario(args.scenario)
    if scenario.isolation.method != "relative" or not scenario.isolation.gate:
        raise UsageError(f"{args.scenario}: isolation.method must be relative with gate: "
                         "true (the tolerances are the relative method's, the settle time "
                         "the gate's)")
    out = _check_out_dir(args.out)
    settle_times = sorted({_number(t, "--settle-times") for t in args.settle_times})
    if not all(math.isfinite(t) and t >= 0.0 for t in settle_times):
        raise UsageError("--settle-times: expected finite numbers of seconds >= 0")
    if args.cases is not None and args.fault_time is not None:
        raise UsageError("--fault-time: only without --cases (a case file gives its "
                         "faults' times)")
    base = iso.calibration_base(scenario)
    if args.cases is not None:
        cases = iso.load_cases(args.cases, base)
    else:
        try:
            cases = iso.default_cases(base, None if args.fault_time is None
                                      else _number(args.fault_time, "--fault-time"))
        except ValueError as e:
            option = "--fault-time" if args.fault_time is not None else args.scenario
            raise UsageError(f"{option}: {e}") from None
    workers = _campaign_workers(args, len(cases))
    say = _progress_printer(args)
    say(f"calibrating the isolation of {args.scenario} on {len(cases)} runs: "
        + "; ".join(f"{label} ({case.duration:g} s)" for label, case in cases.items())
        + ", " + _where(args, workers))
    start = time.perf_counter()
    runs = iso.run_cases(cases, workers=workers, scheduler=args.scheduler,
                         progress=not args.quiet)
    stopped = [f"{label}: {r['error']}" for label, r in runs.items() if r["error"]]
    if stopped:
        print(f"fdi-drake: error: a calibration run stopped ({'; '.join(stopped)}); "
              "nothing written", file=sys.stderr)
        return EXIT_FAILED
    tables = iso.tables_of(cases, runs)
    for label, table in tables.items():
        say(f"{label}: {len(table.times)} evaluations after arming, wall "
            f"{runs[label]['wall_time_s']:.1f} s")

    def held_out_line(settle_time, row):
        say(f"settle_time {settle_time:g} s: " + "; ".join(
            f"{label} held out: {r.wrong} wrong of {r.decided}, {r.named:.2f} named"
            for label, r in row.items()))

    pooled = not args.no_pooling
    logs = {label: r["logs"] for label, r in runs.items()}
    try:
        chosen, held_out = choose_settle_time(base, cases, logs, tables, settle_times,
                                              pooled, held_out_line)
        if chosen is None:
            raise ValueError(f"no settle time of {', '.join(f'{t:g}' for t in settle_times)}"
                             " s gives the held-out runs no wrong report")
        fragment, per_case = tolerance_fragment(base, tables, chosen, pooled=pooled)
    except ValueError as e:
        print(f"fdi-drake: error: {e}; nothing written", file=sys.stderr)
        return EXIT_FAILED
    iso.write_isolation_calibration(
        out, fragment, scenario_source=args.scenario, scenario=base, cases=cases,
        held_out=held_out, per_case=per_case,
        wall_time_s=round(time.perf_counter() - start, 1))
    say(f"settle_time {chosen:g} s; tolerances of {len(fragment['rel_tols'])} non-zero and "
        f"{len(fragment['zero_floors'])} zero parameters; wrote {out}")
    return 0


def cmd_tune_baseline(args):
    """A baseline estimator's setting scored on calibration runs with another fault
    (``baseline_tuning``: the runs; ``fdi.baseline_tuning``: the criterion and choice)."""
    import time

    from . import baseline_tuning as tune

    scenario = load_scenario(args.scenario)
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


def _version():
    """The installed package's version (its metadata: pyproject.toml's `version`)."""
    from importlib.metadata import PackageNotFoundError, version
    try:
        return version("fdi-drake")
    except PackageNotFoundError:  # run from a source tree that was never installed
        return "(not installed: version unknown)"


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
        if restarts and numbers["restarts"]["settle_time"] is not None:
            print(f"fdi-drake: {log_calibration.restart_statement(numbers['restarts'])}",
                  file=sys.stderr)
        print(f"fdi-drake: {len(logs)} log(s) in {numbers['wall_time_s']:g} s; wrote {out}",
              file=sys.stderr)
    if "arm_time_choice" not in numbers:  # a chosen arm time answers the check itself
        _warn_arm_time(numbers, scenario)
    if restarts and numbers["restarts"]["settle_time"] is None:  # even with --quiet
        print(f"fdi-drake: warning: --restarts: "
              f"{log_calibration.restart_statement(numbers['restarts'])}", file=sys.stderr)
    return 0


def make_parser():
    from .mismatch_sweep import DEFAULT_VALUES as sweep_defaults
    from ..fdi.other_fault_calibration import DEFAULT_SETTLE_TIMES as settle_time_defaults
    from . import gain_exploration as explore_defaults

    parser = argparse.ArgumentParser(
        prog="fdi-drake",
        description="Model-based fault detection and isolation (NS-AID, MB-FD, QS-FI) "
                    "on Drake diagrams.")
    parser.add_argument("--version", action="version", version=f"%(prog)s {_version()}")
    sub = parser.add_subparsers(dest="command", required=True)
    run = sub.add_parser("run", help="simulate a scenario and write its results")
    run.add_argument("scenario", help="scenario YAML file")
    run.add_argument("--out", required=True, help="output folder")
    run.add_argument("--quiet", action="store_true", help="no progress on stderr")
    run.add_argument("--seed", metavar="N",
                     help="seed of the sensor noise and the current (sensors.seed and "
                          "current.seed; default: the scenario's): a trial run")
    run.add_argument("--without-faults", action="store_true",
                     help="remove the scenario's faults: a healthy trial log for "
                          "calibrate --logs")
    run.set_defaults(func=cmd_run)
    analyze = sub.add_parser("analyze", help="FDI on a recorded log of q, v and commands "
                                             "(CSV or a run's logs.npz)")
    analyze.add_argument("log", help="CSV with a header t, q_*, v_*, xi_* (the model's "
                                     "labels), or a run's logs.npz")
    analyze.add_argument("--scenario", required=True,
                         help="scenario YAML: the model, estimator, detection and isolation "
                              "settings and nominal parameters")
    analyze.add_argument("--out", required=True, help="output folder")
    analyze.add_argument("--quiet", action="store_true", help="no progress on stderr")
    analyze.set_defaults(func=cmd_analyze)
    export = sub.add_parser("export", help="a run's logs.npz as a CSV log for analyze")
    export.add_argument("log", help="a run's logs.npz")
    export.add_argument("--scenario", required=True, help="the scenario of the run (its model)")
    export.add_argument("--out", required=True, help="CSV file to write")
    export.set_defaults(func=cmd_export)
    diagram = sub.add_parser("diagram", help="render the FDI diagram (Graphviz source and SVG)")
    diagram.add_argument("scenario", nargs="?", help="scenario YAML (default: the paper's)")
    diagram.add_argument("--out", required=True, help="output folder")
    diagram.add_argument("--name", help="file stem (default: the scenario's name, else its "
                                        "file's stem)")
    diagram.set_defaults(func=cmd_diagram)
    explain = sub.add_parser("explain", help="why a run's isolator reports are undecided: "
                                             "its evaluations per time bin by cause")
    explain.add_argument("run", metavar="RUN_DIR",
                         help="a run's --out folder (logs.npz, scenario.yaml)")
    explain.add_argument("--bin", default="1000", metavar="S",
                         help="bin width, s (default 1000)")
    explain.add_argument("--from", dest="start", default="0", metavar="S",
                         help="first time counted, s (default 0)")
    explain.add_argument("--json", action="store_true",
                         help="print the counts as JSON instead of the table")
    explain.set_defaults(func=cmd_explain)
    lag = sub.add_parser("identify-lag", help="the thrusters' lag from healthy logs: the "
                                              "candidate under which NS-AID's velocity "
                                              "error is least")
    lag.add_argument("scenario", help="the vehicle's scenario (its model and actuator:)")
    lag.add_argument("--logs", nargs="+", required=True, metavar="LOG",
                     help="healthy logs (CSV or a run's logs.npz), each reaching "
                          "detection.arm_time")
    lag.add_argument("--lags", nargs="+", required=True, metavar="S",
                     help="candidate lags, s, increasing (at least 3; the least error must "
                          "not be at an end)")
    lag.add_argument("--fragment", metavar="FILE",
                     help="also write the scenario fragment `actuator: {time_constant: "
                          "[LAG]}` to FILE (its folder must exist)")
    lag.add_argument("--quiet", action="store_true", help="no progress on stderr")
    lag.set_defaults(func=cmd_identify_lag)
    models = sub.add_parser("models", help="the models a scenario can name: built-in, "
                                           "from installed packages, or package.module:NAME")
    models.add_argument("names", nargs="*", metavar="MODEL",
                        help="models to check and describe (default: every installed one)")
    models.set_defaults(func=cmd_models)
    iso = sub.add_parser("isolability",
                         help="campaign: which single-parameter faults each method isolates")
    iso.add_argument("scenario", help="scenario YAML file (its faults are replaced)")
    iso.add_argument("--out", required=True, help="output folder")
    iso.add_argument("--factors", nargs="+", default=["0.7", "1.3"], metavar="F",
                     help="fault factors: the parameter is multiplied by each (default: 0.7 1.3)")
    iso.add_argument("--fault-time", default="1200", metavar="T",
                     help="time of the fault, s (default: 1200)")
    iso.add_argument("--offsets", nargs="+", metavar="D",
                     help="offsets for the parameters that are 0 in the plant (which a factor "
                          "cannot move): each gets D x its natural scale (the size of its "
                          "block's non-zero entries, see VehicleModel.natural_scales) added, per D; "
                          "with offsets the default parameters are all of them")
    iso.add_argument("--parameters", nargs="+", metavar="NAME",
                     help="parameters to fault (default: every one with a non-zero nominal, "
                          "or every one with --offsets)")
    iso.add_argument("--methods", nargs="+", default=["exhaustive", "relative+gate"],
                     metavar="METHOD", help="isolation methods to compare: exhaustive, fast, "
                                            "relative, each optionally with +gate (the "
                                            "settling gate on); default: exhaustive "
                                            "relative+gate")
    _add_engine_arguments(iso)
    iso.set_defaults(func=cmd_isolability)
    mc = sub.add_parser("montecarlo", help="Monte Carlo evaluation: detection and isolation "
                                           "metrics over seeds, estimators, noise, currents")
    mc.add_argument("scenario", help="scenario YAML file")
    mc.add_argument("--out", required=True, help="output folder")
    mc.add_argument("--seeds", default="20", metavar="N",
                    help="evaluation seeds 1..N for the sensor noise and current (default 20)")
    mc.add_argument("--estimators", nargs="+", metavar="NAME",
                    help="estimators: nsaid, rls, ekf (default: all three)")
    mc.add_argument("--methods", nargs="+", default=list(("relative+gate", "exhaustive")),
                    metavar="METHOD", help="isolation methods, as for isolability (default: "
                                           "relative+gate exhaustive)")
    mc.add_argument("--noise-levels", nargs="+", metavar="F",
                    help="factors on the scenario's sensors.noise_std (0: exact; default: "
                         "the scenario's noise)")
    mc.add_argument("--current-speeds", nargs="+", metavar="U",
                    help="current velocities [U, 0] in m/s (default: the scenario's current)")
    mc.add_argument("--fault-cases", metavar="FILE",
                    help="YAML list of {name, faults} cases replacing the scenario's faults")
    mc.add_argument("--fault-free", action="store_true",
                    help="also run every configuration without faults (false alarms)")
    mc.add_argument("--detection-window", default="60", metavar="S",
                    help="a fault not detected within S s counts as missed (default 60)")
    _add_engine_arguments(mc)
    mc.set_defaults(func=cmd_montecarlo)
    cal = sub.add_parser("calibrate", help="detection thresholds for a false-alarm rate "
                                           "and isolation tolerances, from fault-free runs "
                                           "at the scenario's noise or recorded healthy logs")
    cal.add_argument("scenario", help="scenario YAML file (its faults are removed)")
    cal.add_argument("--out", required=True, help="output folder (calibration.yaml, .json)")
    cal.add_argument("--hours", metavar="H",
                     help=f"armed fault-free hours to simulate (default: "
                          f"{DEFAULT_CALIBRATION_HOURS}; not with --logs)")
    cal.add_argument("--logs", nargs="*", metavar="LOG",
                     help="calibrate on these recorded healthy logs instead of simulating "
                          "(CSV or logs.npz, as analyze reads them)")
    cal.add_argument("--nominal", metavar="SOURCE",
                     help="with --logs: identified (default: the logs' healthy model, "
                          "written as nominal:) or given (the scenario's)")
    cal.add_argument("--arm-time", metavar="SOURCE",
                     help="with --logs: given (default: the scenario's detection.arm_time) "
                          "or auto (the earliest from which every log's statistics stay "
                          "within their settled values; written into the fragment)")
    cal.add_argument("--restarts", metavar="N",
                     help="with --logs: restart NS-AID on the first N logs, one component "
                          "displaced at a time, to calibrate isolation.settle_time and the "
                          "tolerances (default 0: the healthy replays only)")
    cal.add_argument("--false-alarms-per-hour", default="0.01", metavar="RATE",
                     help="target false-alarm rate (default: 0.01)")
    _add_engine_arguments(cal)
    cal.set_defaults(func=cmd_calibrate)
    ci = sub.add_parser("calibrate-isolation",
                        help="isolation tolerances and settle time from runs with other "
                             "faults than the scenario's (held-out choice of settle time)")
    ci.add_argument("scenario", help="scenario YAML file (relative method with the gate; "
                                     "its faults are never run)")
    ci.add_argument("--out", required=True,
                    help="output folder (calibration.yaml, isolation_tolerances.json)")
    ci.add_argument("--cases", metavar="FILE",
                    help="YAML list of {name, faults, duration} runs with other faults "
                         "(default: each thruster the scenario's faults leave unchanged at "
                         "half thrust; the fault-free run is always made)")
    ci.add_argument("--fault-time", metavar="T",
                    help="without --cases: the default cases' fault time, s (default: the "
                         "scenario's first fault's)")
    ci.add_argument("--settle-times", nargs="+", metavar="S",
                    default=[f"{t:g}" for t in settle_time_defaults],
                    help="settle-time candidates, s (default 0 100 ... 1000)")
    ci.add_argument("--no-pooling", action="store_true",
                    help="a tolerance per parameter (default: symmetric thrusters' entries "
                         "share theirs)")
    _add_engine_arguments(ci)
    ci.set_defaults(func=cmd_calibrate_isolation)
    tb = sub.add_parser("tune-baseline",
                        help="a baseline estimator's setting (RLS forgetting factor, EKF "
                             "random walk q) scored on calibration runs with a fault the "
                             "scenario does not have")
    tb.add_argument("scenario", help="scenario YAML file (its faults are never run)")
    tb.add_argument("--estimator", required=True, metavar="NAME",
                    help="rls (tunes forgetting_factor) or ekf (process_noise_theta_relative "
                         "when the scenario sets it, else process_noise_theta)")
    tb.add_argument("--values", nargs="+", required=True, metavar="V",
                    help="the setting's candidate values")
    tb.add_argument("--seeds", nargs="+", required=True, metavar="S",
                    help="calibration seeds (1001 and up) for the sensor noise and current")
    tb.add_argument("--fault", metavar="COMPONENT",
                    help="the model's component at half (default: the first thruster the "
                         "scenario's faults leave unchanged)")
    tb.add_argument("--fault-time", metavar="T",
                    help="the fault's time, s (default: the scenario's first fault's)")
    tb.add_argument("--out", required=True, help="output folder (tuning.json, tuning.md)")
    _add_engine_arguments(tb)
    tb.set_defaults(func=cmd_tune_baseline)
    eg = sub.add_parser("explore-gains",
                        help="NS-AID's gains by a greedy search (log steps) on runs of the "
                             "scenario: the worst per-block error before each fault")
    eg.add_argument("scenario", help="scenario YAML file (run as written, with NS-AID)")
    eg.add_argument("--out", required=True, help="output folder (gains.json, search.md)")
    eg.add_argument("--gains", nargs="+", metavar="NAME",
                    help="the gains searched (default: all of the model's, alpha first)")
    eg.add_argument("--factors", nargs="+", metavar="F",
                    default=[f"{f:g}" for f in explore_defaults.DEFAULT_FACTORS],
                    help="the steps tried on each gain (default: 0.3 3)")
    eg.add_argument("--rounds", default=str(explore_defaults.DEFAULT_ROUNDS), metavar="N",
                    help="at most this many rounds over the gains (default 3; fewer when "
                         "a round improves nothing)")
    _add_engine_arguments(eg)
    eg.set_defaults(func=cmd_explore_gains)
    sw = sub.add_parser("sweep", help="model mismatch one at a time (plant lag, reverse "
                                      "thrust, current, noise), each row calibrated from "
                                      "its own healthy trial logs, then Monte Carlo")
    sw.add_argument("scenario", help="scenario YAML file (the base row)")
    sw.add_argument("--out", required=True, help="output folder (rows.json, sweep.md, "
                                                 "sweep.png)")
    for option, axis, what in (("--lags", "lag", "plant thruster lags, s"),
                               ("--reverse-ratios", "reverse_ratio",
                                "plant reverse thrust ratios"),
                               ("--current-speeds", "current_speed",
                                "current velocities [U, 0], m/s"),
                               ("--noise-levels", "noise_level",
                                "factors on the scenario's sensors.noise_std")):
        default = sweep_defaults[axis]
        sw.add_argument(option, nargs="*", default=[f"{x:g}" for x in default], metavar="X",
                        help=f"{what} (default: {' '.join(f'{x:g}' for x in default)}; "
                             "no values: leave the axis out)")
    sw.add_argument("--told-lag", default="both", metavar="WHICH",
                    help="rows with a plant lag: the FDI told it (yes), not (no) or both "
                         "variants (default both)")
    sw.add_argument("--calibration-seeds", default="4", metavar="K",
                    help="healthy trial runs per row, seeds 1001..1000+K (default 4)")
    sw.add_argument("--seeds", default="3", metavar="N",
                    help="evaluation seeds 1..N per row, with and without the faults "
                         "(default 3)")
    sw.add_argument("--false-alarms-per-hour", default="0.01", metavar="RATE",
                    help="calibration target (default: 0.01)")
    _add_engine_arguments(sw)
    sw.set_defaults(func=cmd_sweep)
    return parser


def main(argv=None):
    args = make_parser().parse_args(argv)
    import matplotlib
    matplotlib.use("Agg")  # the command line only writes figures to files
    try:
        return args.func(args)
    except (ScenarioError, UsageError) as e:
        print(f"fdi-drake: error: {e}", file=sys.stderr)
        return EXIT_USAGE
    except EngineError as e:
        print(f"fdi-drake: error: --{e.setting}: {e.problem}", file=sys.stderr)
        return EXIT_USAGE
    except KeyboardInterrupt:
        print("fdi-drake: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
