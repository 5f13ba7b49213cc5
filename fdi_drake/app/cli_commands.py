"""The command line's single-run subcommands: run, analyze, export, diagram, explain, models,
merge.
"""

import dataclasses
import re
import sys
from pathlib import Path

from ..config.scenario import load_scenario, scenario_warnings, with_seed
from .cli_common import (EXIT_FAILED, UsageError, _check_out_dir, _number, _read_log,
                         _refuse_auto_arm_time, _resolve_arm_time, _seed, _warm_up)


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

    _warm_up(scenario, args.quiet)
    scenario, arm_basis = _resolve_arm_time(scenario, args.scenario, args.quiet)
    if not args.quiet:
        print(f"fdi-drake: running {args.scenario} ({scenario.duration:g} s simulated)",
              file=sys.stderr)
    return _simulate_and_write(scenario, scenario.duration, out, args.quiet,
                               lambda progress: simulate(scenario, progress=progress),
                               summary_extra=arm_basis and {"arm_time_auto": arm_basis})


def _simulate_and_write(scenario, duration, out, quiet, simulate, summary_extra=None):
    """`simulate(progress)` with a progress bar, its outputs written to `out` (the
    summary with `summary_extra`'s entries), and what it found on stderr: the exit
    status of run and analyze."""
    from .run import Progress, write_outputs

    _warm_up(scenario, quiet)
    progress = None if quiet else Progress(duration)
    try:
        result = simulate(progress)
    finally:
        if progress is not None:
            progress.close()
    result.summary.update(summary_extra or {})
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


def cmd_analyze(args):
    scenario = load_scenario(args.scenario)
    _refuse_auto_arm_time(scenario, args.scenario, "a recorded log")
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


def cmd_merge(args):
    """The scenario with calibration fragments pasted in, in order
    (``calibration.merge_fragment``), written as a whole scenario file."""
    import yaml

    from ..config.scenario import scenario_to_yaml
    from .calibration import merge_fragment
    from .output import write_file_whole

    scenario = load_scenario(args.scenario)
    out = Path(args.out)
    if out.is_dir() or not out.parent.resolve().is_dir():
        raise UsageError(f"--out: {out} must be a file in an existing folder")
    if out.exists() and out.resolve() in {Path(p).resolve()
                                          for p in (args.scenario, *args.fragments)}:
        raise UsageError(f"--out: {out} is one of the inputs; write the merged scenario "
                         "elsewhere")
    for fragment in args.fragments:
        try:
            document = yaml.safe_load(Path(fragment).read_text(encoding="utf-8"))
        except FileNotFoundError:
            raise UsageError(f"{fragment}: no such file") from None
        except (OSError, UnicodeDecodeError) as e:
            raise UsageError(f"{fragment}: cannot read: {e}") from None
        except yaml.YAMLError as e:
            raise UsageError(f"{fragment}: invalid YAML: {' '.join(str(e).split())}") from None
        scenario = merge_fragment(scenario, document, source=fragment)
    header = (f"# fdi-drake merge: {args.scenario} with {', '.join(args.fragments)} "
              "pasted in, in that order\n")
    write_file_whole(out, header + scenario_to_yaml(scenario))
    print(f"fdi-drake: wrote {out}", file=sys.stderr)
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
    from .arm_pilot import is_auto, with_arm_time

    scenario = scenario or Scenario()
    stem = args.name if args.name is not None else diagram_stem(scenario, args.scenario)
    if not stem or Path(stem).name != stem or stem.startswith("."):
        raise UsageError(f"--name: {stem!r} is not a plain file stem")
    if is_auto(scenario.detection.arm_time):  # the drawing does not depend on its value
        scenario = with_arm_time(scenario, 0.0)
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


def cmd_convergence(args):
    """How the run's estimate converged (``convergence_report``), on stdout."""
    import math

    from . import convergence_report
    from .run_folder import RunFolderError

    latch = None if args.latch is None else _number(args.latch, "--latch")
    if latch is not None and not (math.isfinite(latch) and latch >= 0):
        raise UsageError(f"--latch: expected a time in seconds >= 0, got {args.latch!r}")
    try:
        report = convergence_report.convergence_of_run(args.run, args.against, latch=latch)
    except RunFolderError as e:
        raise UsageError(str(e)) from None
    print(convergence_report.as_json(report) if args.json
          else "\n".join(convergence_report.lines(report)))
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
