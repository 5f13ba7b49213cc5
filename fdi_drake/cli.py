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
    return parser


def main(argv=None):
    args = make_parser().parse_args(argv)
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
