"""``fdi-drake explain RUN_DIR``: why a run's isolator reports are undecided.

Reads a run's ``logs.npz`` and ``scenario.yaml`` (an ``fdi-drake run`` or ``analyze``
``--out`` folder), counts its evaluations per time bin by cause
(``fdi_drake.fdi.undecided_causes``) and formats them as a table, a few lines of what to
look at, or JSON. Writes nothing.
"""

import json
import zipfile
from pathlib import Path

from ..config.scenario import load_scenario
from ..fdi.isolation_report import REPLAY_SIGNALS
from ..fdi.isolation_report import scale_blocks
from ..fdi.undecided_causes import CAUSES, LOOK_AT, cause_counts
from .logstore import read_npz

RUN_FILES = ("logs.npz", "scenario.yaml")


class RunFolderError(ValueError):
    """A folder that is not a readable run (one line: the file, what is wrong)."""


def read_run(run_dir, signals):
    """(scenario, logs) of the run in `run_dir`: its scenario.yaml and its logs.npz as a
    LogStore (close it, e.g. `with logs:`), checked to have `signals`; a RunFolderError
    for a missing or unreadable file (ScenarioError for the scenario)."""
    run_dir = Path(run_dir)
    for name in RUN_FILES:
        if not (run_dir / name).is_file():
            raise RunFolderError(f"{run_dir / name}: not found (expected a run's --out "
                                 f"folder, with {' and '.join(RUN_FILES)})")
    scenario = load_scenario(run_dir / "scenario.yaml")
    path = run_dir / "logs.npz"
    try:
        logs = read_npz(path)
    except (OSError, ValueError, zipfile.BadZipFile) as e:
        raise RunFolderError(f"{path}: not a readable logs.npz ({e})") from None
    missing = [name for name in signals if name not in logs]
    if missing:
        logs.close()
        raise RunFolderError(f"{path}: missing signal(s) {', '.join(missing)} (a "
                             "logs.npz written by fdi-drake run or analyze has them)")
    return scenario, logs


def explain_run(run_dir, bin_width, start=0.0):
    """`cause_counts` of the run in `run_dir`, replayed with its own scenario.yaml;
    a RunFolderError for a missing or unreadable file (ScenarioError for the scenario)."""
    scenario, logs = read_run(run_dir, REPLAY_SIGNALS)
    with logs:
        model = scenario.vehicle()
        return cause_counts(scenario.isolation, model.index, logs, bin_width, start,
                            scale_blocks(scenario.isolation, model))


def table(counts):
    """The counts as lines: a header of CAUSES, then one row per bin."""
    return (["from (s) | " + " | ".join(CAUSES)]
            + [f"{start:8.0f} | " + " | ".join(str(row[c]) for c in CAUSES)
               for start, row in counts])


def advice(counts):
    """One line per undecided cause that occurs: how many evaluations, what to look at."""
    totals = {c: sum(row[c] for _, row in counts) for c in CAUSES[1:]}
    return [f"{c} ({n}): look at {LOOK_AT[c]}" for c, n in totals.items() if n]


def as_json(counts, bin_width, start):
    """The counts as a JSON document: the settings and one entry per bin."""
    return json.dumps({"bin_s": bin_width, "from_s": start, "causes": list(CAUSES),
                       "bins": [{"from_s": b, "counts": row} for b, row in counts]},
                      indent=2)
