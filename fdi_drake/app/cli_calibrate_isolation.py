"""The command line's ``calibrate-isolation``: isolation tolerances and settle time from
runs, or recorded logs, with other faults (``calibrate_isolation``: the runs and the
files; ``fdi.other_fault_calibration``: the choice).
"""

import sys

from ..config.scenario import load_scenario, with_seed
from .cli_common import (EXIT_FAILED, UsageError, _campaign_workers, _check_out_dir, _number,
                         _progress_printer, _read_log, _resolve_arm_time, _where)


def cmd_calibrate_isolation(args):
    """Isolation tolerances and settle time from runs with other faults
    (``calibrate_isolation``: the runs; ``fdi.other_fault_calibration``: the choice)."""
    import math
    import time

    from . import calibrate_isolation as iso
    from ..fdi.other_fault_calibration import (DEFAULT_SETTLE_TIMES, choose_settle_time,
                                               tolerance_fragment)

    scenario = load_scenario(args.scenario)
    scenario, _ = _resolve_arm_time(scenario, args.scenario, args.quiet)
    if scenario.isolation.method != "relative" or not scenario.isolation.gate:
        raise UsageError(f"{args.scenario}: isolation.method must be relative with gate: "
                         "true (the tolerances are the relative method's, the settle time "
                         "the gate's)")
    source, logs_isolation = args.scenario, scenario.isolation
    if args.logs is not None:
        for given, option in ((args.twin, "--twin"), (args.fault_time, "--fault-time")):
            if given:
                raise UsageError(f"{option}: not with --logs (the logs are the runs, the "
                                 "case file gives their faults)")
        if args.cases is None:
            raise UsageError("--logs: give --cases, naming each faulted log and its faults")
    if args.twin:
        from .identified_twin import TwinError, identified_twin
        from .montecarlo import CALIBRATION_SEED_START

        try:
            scenario = with_seed(identified_twin(scenario), CALIBRATION_SEED_START)
        except TwinError as e:
            raise UsageError(f"--twin: {args.scenario}: {e}") from None
        source = f"{args.scenario} (its identified twin, seed {CALIBRATION_SEED_START})"
    out = _check_out_dir(args.out)
    if args.settle_time is not None and args.settle_times is not None:
        raise UsageError("--settle-time: not with --settle-times (one is given, the other "
                         "chosen among)")
    settle_times = sorted({_number(t, "--settle-times")
                           for t in args.settle_times or DEFAULT_SETTLE_TIMES})
    if not all(math.isfinite(t) and t >= 0.0 for t in settle_times):
        raise UsageError("--settle-times: expected finite numbers of seconds >= 0")
    given = None
    if args.settle_time is not None:
        given = _number(args.settle_time, "--settle-time")
        if not (math.isfinite(given) and given >= 0.0):
            raise UsageError("--settle-time: expected a finite number of seconds >= 0")
        settle_times = [given]
    judge = args.judge or JUDGES[0]
    if judge not in JUDGES:
        raise UsageError(f"--judge: must be one of {', '.join(JUDGES)}, got {judge!r}")
    if args.cases is not None and args.fault_time is not None:
        raise UsageError("--fault-time: only without --cases (a case file gives its "
                         "faults' times)")
    base = iso.calibration_base(scenario)
    recorded = None
    if args.logs is not None:
        recorded = _log_cases_logs(args, scenario)
        cases = iso.load_log_cases(args.cases, base, recorded)
        source = f"{args.scenario} (on {len(recorded)} logs)"
    elif args.cases is not None:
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
    say(f"calibrating the isolation of {source} on {len(cases)} "
        + ("replays" if recorded is not None else "runs") + ": "
        + "; ".join(f"{label} ({case.duration:g} s)" for label, case in cases.items())
        + ", " + _where(args, workers))
    start = time.perf_counter()
    if recorded is None:
        runs = iso.run_cases(cases, workers=workers, scheduler=args.scheduler,
                             progress=not args.quiet)
    else:
        runs = iso.run_cases(cases, logs=recorded, workers=workers,
                             scheduler=args.scheduler, progress=not args.quiet)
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
    widen = None
    widened = args.twin or recorded is not None
    if widened:  # the vehicle's healthy logs may show more spread than its twin
        from .identified_twin import no_tighter_than

        def widen(fragment):
            return no_tighter_than(fragment, logs_isolation)[0]
    try:
        chosen, held_out = choose_settle_time(base, cases, logs, tables, settle_times,
                                              pooled, held_out_line, widen,
                                              components=judge == "components")
        if given is not None:  # the held-out table is for the record
            chosen = given
        if chosen is None:
            raise ValueError(f"no settle time of {', '.join(f'{t:g}' for t in settle_times)}"
                             " s gives the held-out runs no wrong report")
        fragment, per_case = tolerance_fragment(base, tables, chosen, pooled=pooled)
    except ValueError as e:
        print(f"fdi-drake: error: {e}; nothing written", file=sys.stderr)
        return EXIT_FAILED
    kept = None
    if widened:  # the held-out check above used the same widening
        fragment, kept = no_tighter_than(fragment, logs_isolation)
    iso.write_isolation_calibration(
        out, fragment, scenario_source=source, scenario=base, cases=cases,
        held_out=held_out, per_case=per_case, kept_from_scenario=kept,
        wall_time_s=round(time.perf_counter() - start, 1), from_logs=recorded is not None,
        judge=judge, settle_time_given=given is not None)
    say(f"settle_time {chosen:g} s; tolerances of {len(fragment['rel_tols'])} non-zero and "
        f"{len(fragment['zero_floors'])} zero parameters"
        + ("" if kept is None else f" ({len(kept)} kept from the scenario's, wider than "
                                   "the twin's)") + f"; wrote {out}")
    return 0


#: What ``calibrate-isolation --judge`` counts wrong in a held-out run's reports: a
#: parameter, or a component (as the user reads them), that did not change.
JUDGES = ("parameters", "components")


def _log_cases_logs(args, scenario):
    """``calibrate-isolation --logs``: {case name: RecordedLog}, every log read and checked
    (sampled as the scenario plays it, reaching arming) before any replay."""
    from .calibrate_isolation import log_label

    if not args.logs:
        raise UsageError("--logs: no log files given")
    arm = scenario.detection.arm_time
    arm = 0.0 if isinstance(arm, str) else arm
    logs = {}
    for path in args.logs:
        label = log_label(path)
        if label in logs:
            raise UsageError(f"--logs: two logs named {label!r} (a case names its log by "
                             "file name)")
        log = _read_log(path, scenario, to_play=True)
        if log.duration <= arm:
            raise UsageError(f"{log.source}: {log.duration:g} s long, it does not reach "
                             f"detection.arm_time = {arm:g} s: nothing of it is armed")
        logs[label] = log
    return logs
