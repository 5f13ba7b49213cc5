"""The command line: ``fdi-drake run SCENARIO.yaml --out DIR`` and friends."""

import argparse
import sys
from pathlib import Path

from .scenario import ScenarioError, load_scenario

EXIT_USAGE = 2      # the user's mistake: bad scenario, bad arguments
EXIT_FAILED = 1     # the run itself failed (diverged); what it logged is still written


class UsageError(Exception):
    """A mistake on the command line, reported in one line."""


def _check_out_dir(path):
    out = Path(path)
    if out.exists() and not out.is_dir():
        raise UsageError(f"--out: {out} exists and is not a folder")
    parent = out.resolve().parent
    while not parent.exists():
        parent = parent.parent
    if not parent.is_dir():
        raise UsageError(f"--out: {parent} is not a folder")
    return out


def cmd_run(args):
    scenario = load_scenario(args.scenario)
    out = _check_out_dir(args.out)
    from .run import (  # Drake loads here, after the checks
        Progress,
        simulate,
        write_outputs,
    )

    progress = None if args.quiet else Progress(scenario.duration)
    if not args.quiet:
        print(f"fdi-drake: running {args.scenario} ({scenario.duration:g} s simulated)",
              file=sys.stderr)
    result = simulate(scenario, progress=progress)
    write_outputs(result, out)
    if result.error is not None:
        print(f"fdi-drake: error: {result.error}; wrote what was logged to {out}",
              file=sys.stderr)
        return EXIT_FAILED
    if not args.quiet:
        s = result.summary
        onsets = ", ".join(f"{d['signal']} at {d['time']:.1f} s" for d in s["detections"])
        last = s["isolations"][-1] if s["isolations"] else None
        print(f"fdi-drake: detections: {onsets or 'none'}", file=sys.stderr)
        if last:
            print(f"fdi-drake: last isolation at {last['time']:.0f} s: k = {last['k']}, "
                  f"faulty = {last['faulty']}", file=sys.stderr)
        print(f"fdi-drake: {scenario.duration / s['wall_time_s']:.0f} simulated s per wall s; "
              f"wrote {out}", file=sys.stderr)
    return 0


def cmd_diagram(args):
    scenario = load_scenario(args.scenario) if args.scenario else None
    out = _check_out_dir(args.out)
    from .diagram import build_fdi_diagram
    from .run import render_diagram
    from .scenario import Scenario

    out.mkdir(parents=True, exist_ok=True)
    fdi = build_fdi_diagram(scenario or Scenario())
    svg = render_diagram(fdi.diagram, out, stem=args.name)
    print(f"fdi-drake: wrote {out / (args.name + '.dot')}"
          + (f" and {out / (args.name + '.svg')}" if svg else " (no Graphviz 'dot': no SVG)"),
          file=sys.stderr)
    return 0


def cmd_isolability(args):
    scenario = load_scenario(args.scenario)
    out = _check_out_dir(args.out)
    import dataclasses
    import time

    from . import campaign  # no Drake systems are built in this process

    def number(text, option):
        try:
            return float(text)
        except ValueError:
            raise UsageError(f"{option}: expected a number, got {text!r}") from None

    base = dataclasses.replace(scenario, faults=[])
    try:
        cases = campaign.campaign_cases(
            base, args.parameters, [number(f, "--factors") for f in args.factors],
            number(args.fault_time, "--fault-time"))
        methods = campaign.check_methods(args.methods)
        workers = campaign.check_workers(args.workers)
    except campaign.CampaignError as e:
        raise UsageError(f"--{e.setting.replace('_', '-')}: {e.problem}") from None
    workers = min(workers, len(cases))
    if not args.quiet:
        parameters = len({c.parameter for c in cases})
        print(f"fdi-drake: isolability of {args.scenario}: {len(cases)} cases ({parameters} "
              f"parameters x {len(cases) // parameters} factors, fault at "
              f"{cases[0].fault_time:g} s of {scenario.duration:g} s), methods "
              f"{', '.join(methods)}, {workers} workers", file=sys.stderr)
    start = time.perf_counter()
    rows = campaign.run_campaign(base, cases, methods, workers,
                                 progress=None if args.quiet else campaign.progress_printer())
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
        diverged = len({(r["parameter"], r["factor"]) for r in rows if r["error"]})
        if diverged:
            print(f"fdi-drake: {diverged} cases diverged (see the note column)",
                  file=sys.stderr)
        print(f"fdi-drake: {len(cases)} cases in {wall:.0f} s; wrote {out}", file=sys.stderr)
    return 0


def cmd_calibrate(args):
    scenario = load_scenario(args.scenario)
    out = _check_out_dir(args.out)
    import time

    from . import calibration  # no Drake systems are built in this process
    from .campaign import CampaignError, check_workers

    def number(text, option):
        try:
            return float(text)
        except ValueError:
            raise UsageError(f"{option}: expected a number, got {text!r}") from None

    hours = number(args.hours, "--hours")
    rate = number(args.false_alarms_per_hour, "--false-alarms-per-hour")
    if not 0.0 < rate < 1.0:
        raise UsageError("--false-alarms-per-hour: must be in (0, 1), got "
                         f"{args.false_alarms_per_hour}")
    try:
        workers = check_workers(args.workers)
        runs = calibration.number_of_runs(scenario, hours)
    except CampaignError as e:
        raise UsageError(f"--workers: {e.problem}") from None
    except calibration.CalibrationError as e:
        option = "--hours" if e.setting == "hours" else args.scenario
        raise UsageError(f"{option}: {e.problem}") from None
    if not args.quiet:
        seeds = calibration.calibration_seeds(runs)
        print(f"fdi-drake: calibrating {args.scenario} ({scenario.detection.statistic}): "
              f"{runs} fault-free runs of {scenario.duration:g} s, seeds {seeds[0]}.."
              f"{seeds[-1]}, {min(workers, runs)} workers", file=sys.stderr)
    start = time.perf_counter()
    runs_logs = calibration.run_calibration(scenario, hours, workers=workers,
                                            progress=not args.quiet)
    fragment, numbers = calibration.calibration_fragment(scenario, runs_logs, rate)
    numbers["wall_time_s"] = round(time.perf_counter() - start, 1)
    calibration.write_calibration(fragment, numbers, out, scenario_source=args.scenario,
                                  scenario=scenario)
    if not args.quiet:
        d = fragment["detection"]
        print(f"fdi-drake: thresholds velocity_error {d['velocity_error_threshold']:g}, "
              f"nominal_error {d['nominal_error_threshold']:g} (largest seen "
              f"{numbers['velocity_error']['largest']:.4g}, "
              f"{numbers['nominal_error']['largest']:.4g}); wrote {out}", file=sys.stderr)
    return 0


def make_parser():
    parser = argparse.ArgumentParser(
        prog="fdi-drake",
        description="Model-based fault detection and isolation (NS-AID, MB-FD, QS-FI) "
                    "on Drake diagrams.")
    sub = parser.add_subparsers(dest="command", required=True)
    run = sub.add_parser("run", help="simulate a scenario and write its results")
    run.add_argument("scenario", help="scenario YAML file")
    run.add_argument("--out", required=True, help="output folder")
    run.add_argument("--quiet", action="store_true", help="no progress on stderr")
    run.set_defaults(func=cmd_run)
    diagram = sub.add_parser("diagram", help="render the FDI diagram (Graphviz source and SVG)")
    diagram.add_argument("scenario", nargs="?", help="scenario YAML (default: the paper's)")
    diagram.add_argument("--out", default="diagrams", help="output folder (default: diagrams)")
    diagram.add_argument("--name", default="paper_3dof", help="file stem (default: paper_3dof)")
    diagram.set_defaults(func=cmd_diagram)
    iso = sub.add_parser("isolability",
                         help="campaign: which single-parameter faults each method isolates")
    iso.add_argument("scenario", help="scenario YAML file (its faults are replaced)")
    iso.add_argument("--out", required=True, help="output folder")
    iso.add_argument("--factors", nargs="+", default=["0.7", "1.3"], metavar="F",
                     help="fault factors: the parameter is multiplied by each (default: 0.7 1.3)")
    iso.add_argument("--fault-time", default="1200", metavar="T",
                     help="time of the fault, s (default: 1200)")
    iso.add_argument("--parameters", nargs="+", metavar="NAME",
                     help="parameters to fault (default: every one with a non-zero nominal)")
    iso.add_argument("--methods", nargs="+", default=["exhaustive", "relative+gate"],
                     metavar="METHOD", help="isolation methods to compare: exhaustive, fast, "
                                            "relative, each optionally with +gate (the "
                                            "settling gate on); default: exhaustive "
                                            "relative+gate")
    iso.add_argument("--workers", metavar="N",
                     help="worker processes (default: the number of CPUs)")
    iso.add_argument("--quiet", action="store_true", help="no progress on stderr")
    iso.set_defaults(func=cmd_isolability)
    cal = sub.add_parser("calibrate", help="detection thresholds for a false-alarm rate, "
                                           "from fault-free runs at the scenario's noise")
    cal.add_argument("scenario", help="scenario YAML file (its faults are removed)")
    cal.add_argument("--out", required=True, help="output folder (calibration.yaml, .json)")
    cal.add_argument("--hours", default="10", metavar="H",
                     help="armed fault-free hours to simulate (default: 10)")
    cal.add_argument("--false-alarms-per-hour", default="0.01", metavar="RATE",
                     help="target false-alarm rate (default: 0.01)")
    cal.add_argument("--workers", metavar="N",
                     help="worker processes (default: the number of CPUs)")
    cal.add_argument("--quiet", action="store_true", help="no progress on stderr")
    cal.set_defaults(func=cmd_calibrate)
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
    except KeyboardInterrupt:
        print("fdi-drake: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
