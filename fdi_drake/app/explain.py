"""``fdi-drake explain RUN_DIR``: why a run's isolator reports are undecided.

Reads a run's ``logs.npz`` and ``scenario.yaml`` (an ``fdi-drake run`` or ``analyze``
``--out`` folder), counts its evaluations per time bin by cause
(``fdi_drake.fdi.undecided_causes``) and formats them as a table, a few lines of what to
look at, or JSON. Writes nothing.
"""

import json

from ..fdi.isolation_report import REPLAY_SIGNALS
from ..fdi.isolation_report import scale_blocks
from ..fdi.undecided_causes import CAUSES, LOOK_AT, cause_counts
from .run_folder import RunFolderError, read_run  # noqa: F401  (explain.RunFolderError)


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
