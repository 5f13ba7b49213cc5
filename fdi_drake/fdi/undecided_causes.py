"""Why a run's isolator reports are undecided: each evaluation classified by its cause.

The isolator is replayed on a run's logs (`isolation_report.evaluation_inputs`, with the
run's own isolation settings) and each evaluation gets one of `CAUSES`: decided, or the
first thing that held it back: the detector not armed yet (with ``from_arming``), the
settling gate waiting on the detector (its quiet
time and ``settle_time``), the gate's direction-rate test, the nominal not latched yet,
more than ``k_max`` parameters flagged, or persistence (the evaluation's own result
differs from one of the last few). `cause_counts` counts them per time bin; ``fdi-drake
explain RUN_DIR`` prints that table.
"""

import collections

import numpy as np

from . import isolation_report as report
from .detection import is_armed, last_unsettled_time
from .settling import is_settled, quiet_long_enough

CAUSES = ("decided", "not armed", "gate: detector", "gate: rate", "no nominal yet",
          "over k_max", "persistence")

#: What to look at when an undecided cause shows up (docs/commissioning.md, section 10).
LOOK_AT = {
    "not armed": "arm_time (isolation.from_arming waits for it)",
    "gate: detector": "an alarm that keeps re-firing (arm_time, the thresholds, "
                      "settle_time)",
    "gate: rate": "NS-AID still converging (wait, or the calibrated gate_rate_tol)",
    "no nominal yet": "latch_time, which a latched nominal waits for",
    "over k_max": "the tolerances (too tight for the estimate's spread) or k_max",
    "persistence": "a parameter at its tolerance flickering in and out of the set "
                   "(the component report often stays decided)",
}


def cause(settings, t, theta_hat, nominal, history, detection, result, raw):
    """The cause of one evaluation's report (one of CAUSES); `result` its own result
    before persistence, `raw` the earlier ones (oldest first)."""
    if report.persistent(settings, result, raw[-report.persistence_samples(settings):]).k \
            is not None:
        return "decided"
    now, before = report.averaged_estimates(settings, theta_hat, history)
    if getattr(settings, "from_arming", False) and not is_armed(detection):
        return "not armed"
    if settings.gate:
        unsettled = last_unsettled_time(detection)
        settle = getattr(settings, "settle_time", 0.0)
        if not quiet_long_enough(t - unsettled, settings.gate_window, settle):
            return "gate: detector"
        if not is_settled(t, unsettled, now, before, settings.gate_window,
                          settings.gate_rate_tol, settle):
            return "gate: rate"
    if np.isnan(nominal[0]):
        return "no nominal yet"
    return "over k_max" if result.k is None else "persistence"


def cause_counts(settings, index, logs, bin_width, start=0.0, blocks=None):
    """[(bin_start, {cause: count})] in time order: the evaluations at or after `start`
    (s) of the logged isolation report, per bin of `bin_width` s (bins start at multiples
    of it), by `cause`; every cause of CAUSES is a key, bins without evaluations are left
    out. `settings`: the run's isolation section; `index`: its model's parameter index
    (per-parameter tolerances); `logs`: {signal: (times, values)} as a run logs them;
    `blocks`: its scale blocks, with ``scales: per_block`` (``isolation_report.scale_blocks``)."""
    counts = collections.defaultdict(collections.Counter)
    raw = []
    for t, theta_hat, nominal, history, detection in report.evaluation_inputs(settings,
                                                                             logs):
        result = report.evaluate_with_history(settings, t, theta_hat, nominal, history,
                                              detection, index=index, blocks=blocks)
        if t >= start:
            counts[bin_width * (t // bin_width)][cause(settings, t, theta_hat, nominal,
                                                       history, detection, result, raw)] += 1
        raw.append(result)
    return [(float(b), {c: counts[b][c] for c in CAUSES}) for b in sorted(counts)]
