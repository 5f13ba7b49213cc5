"""The command line's campaign subcommands: isolability, montecarlo, sweep.
"""

import dataclasses
import sys

from ..config.scenario import ScenarioError, load_scenario, validate
from .cli_common import (UsageError, _check_out_dir, _check_scheduler, _number,
                         _resolve_arm_time, _where)


def cmd_isolability(args):
    scenario = load_scenario(args.scenario)
    out = _check_out_dir(args.out)
    # a number before anything reads it (a pilot run for "auto")
    scenario, _ = _resolve_arm_time(scenario, args.scenario, args.quiet)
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
    # a number before anything reads it (a pilot run for "auto")
    scenario, _ = _resolve_arm_time(scenario, args.scenario, args.quiet)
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
        free_duration = None
        if args.fault_free_duration is not None:
            if not args.fault_free:
                raise UsageError("--fault-free-duration: needs --fault-free")
            free_duration = montecarlo.check_duration(scenario, args.fault_free_duration)
        if args.fault_cases is not None:
            cases = montecarlo.load_fault_cases(args.fault_cases, scenario)
            if args.fault_free and not any(not c.faults for c in cases):
                if any(c.name == montecarlo.FAULT_FREE_CASE for c in cases):
                    raise UsageError(f"--fault-free: {args.fault_cases} already has a case "
                                     f"named {montecarlo.FAULT_FREE_CASE!r} (with faults)")
                cases.append(montecarlo.FaultCase(montecarlo.FAULT_FREE_CASE, (),
                                                  free_duration))
        else:
            cases = montecarlo.default_fault_cases(scenario, args.fault_free, free_duration)
        estimators = montecarlo.check_estimators(args.estimators)
    except (campaign.CampaignError, montecarlo.MonteCarloError) as e:
        raise UsageError(f"--{e.setting.replace('_', '-')}: {e.problem}") from None
    _check_scheduler(args)
    tasks = montecarlo.montecarlo_tasks(scenario, seeds=seeds, estimators=estimators,
                                        methods=methods, noise_levels=noise,
                                        current_speeds=speeds, fault_cases=cases,
                                        detection_window=window)
    if not args.quiet:
        lengths = sorted({c.duration or scenario.duration for c in cases})
        print(f"fdi-drake: Monte Carlo of {args.scenario}: {len(tasks)} runs of "
              f"{' or '.join(f'{x:g}' for x in lengths)} s ({seeds} seeds x estimators "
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
                **({"case_durations_s": {c.name: c.duration for c in cases
                                         if c.duration is not None}}
                   if any(c.duration is not None for c in cases) else {}),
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


def cmd_sweep(args):
    scenario = load_scenario(args.scenario)
    out = _check_out_dir(args.out)
    # a number before anything reads it (a pilot run for "auto")
    scenario, _ = _resolve_arm_time(scenario, args.scenario, args.quiet)
    import time

    from . import campaign, mismatch_sweep as sweep, mismatch_sweep_report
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
    from .task_cache import TaskCache

    # Finished runs kept in OUT until the outputs are written: a sweep run again with the
    # same settings after an interruption runs only what is left.
    cache = TaskCache(out / sweep.TASKS_FOLDER)
    if cache.count() and not args.quiet:
        print(f"fdi-drake: resuming: {cache.count()} finished task(s) kept in "
              f"{cache.directory} (remove it to start afresh)", file=sys.stderr)
    start = time.perf_counter()
    results = sweep.run_sweep(rows, calibration_runs=k, seeds=seeds,
                              false_alarms_per_hour=rate, workers=workers,
                              scheduler=args.scheduler, progress=not args.quiet,
                              cache=cache)
    settings = {"scenario_file": str(args.scenario),
                "axes": {a: list(v) for a, v in axes.items()}, "told_lag": told,
                "calibration_seeds": k, "seeds": seeds, "false_alarms_per_hour": rate,
                "estimator": scenario.estimator.method,
                "methods": [sweep.own_method(scenario)],
                "wall_time_s": round(time.perf_counter() - start, 1)}
    mismatch_sweep_report.write_sweep(results, out, settings, sweep.base_values(scenario))
    cache.clear()
    if not args.quiet:
        diverged = sum(len(r["divergences"]["trial_runs"])
                       + len(r["divergences"]["evaluation_runs"]) for r in results)
        failed = sum(1 for r in results if r["calibration"]["error"])
        print(f"fdi-drake: {len(rows)} rows in {settings['wall_time_s']:g} s; "
              f"{failed} calibrations failed, {diverged} runs diverged; wrote {out}",
              file=sys.stderr)
    return 0
