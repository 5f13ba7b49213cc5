"""A run's ``--out`` folder as the commands that read one back (``explain``,
``convergence``) open it: its scenario.yaml and logs.npz, or a one-line RunFolderError."""

import zipfile
from pathlib import Path

from ..config.scenario import load_scenario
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
