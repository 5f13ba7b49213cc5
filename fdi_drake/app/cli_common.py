"""What every subcommand of the command line shares: the usage error, option parsing helpers,
the output folder check, the campaign engine's options.
"""

import sys
import tempfile
from pathlib import Path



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


def _warm_up(scenario, quiet):
    """Compile (or load from numba's cache) the model's kernels, saying so when it takes
    a while: the first run on a machine compiles, later ones load the cache."""
    seconds = scenario.vehicle().warm_up()
    if not quiet and seconds > 0.5:
        print(f"fdi-drake: compiled the {scenario.model} kernels in {seconds:.1f} s "
              "(numba; cached for later runs)", file=sys.stderr)


def _resolve_arm_time(scenario, source, quiet):
    """(`scenario` with ``detection.arm_time: auto`` chosen on a fault-free pilot run
    (``arm_pilot``), what the choice rests on); a number is kept (None). A UsageError
    naming `source` when the pilot gives no arm time."""
    from .arm_pilot import ArmTimeError, arm_time_note, is_auto, note_warns, resolve_arm_time

    if not is_auto(scenario.detection.arm_time):
        return scenario, None
    from .run import Progress

    if not quiet:
        print(f"fdi-drake: {source}: detection.arm_time auto: a fault-free pilot run of "
              f"{scenario.duration:g} s first", file=sys.stderr)
    progress = None if quiet else Progress(scenario.duration)
    try:
        resolved, basis = resolve_arm_time(scenario, progress)
    except ArmTimeError as e:
        raise UsageError(f"{source}: detection.arm_time: {e}") from None
    finally:
        if progress is not None:
            progress.close()
    warns = note_warns(basis, scenario)
    if not quiet or warns:  # a warning even with --quiet
        print(f"fdi-drake: {'warning: ' if warns else ''}{arm_time_note(basis, scenario)}",
              file=sys.stderr)
    return resolved, basis


def _refuse_auto_arm_time(scenario, source, what):
    """A UsageError when `scenario` arms "auto" for `what`, which has no pilot to run."""
    from .arm_pilot import is_auto

    if is_auto(scenario.detection.arm_time):
        raise UsageError(f"{source}: detection.arm_time: auto needs a simulated pilot run, "
                         f"which {what} does not have; choose it from healthy logs "
                         "(fdi-drake calibrate SCENARIO --logs LOG... --arm-time auto) and "
                         "merge the fragment")


def _read_log(path, scenario, to_play=False):
    """The log at `path` for `scenario`'s model; `to_play`: also checked as
    ``sensors.sampled`` plays it (``analyze`` checks it too, but only after Drake loads)."""
    from .recorded_log import LogError, check_sampled, read_log
    try:
        log = read_log(path, scenario.vehicle(), scenario.log)
        if to_play and scenario.sensors.sampled:
            check_sampled(log, scenario.sensors.period)
        return log
    except LogError as e:
        raise UsageError(str(e)) from None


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
