"""Why a run's isolator reports are undecided: each evaluation classified by its cause.

    python tools/undecided_reasons.py RUN_DIR [--bin 1000] [--from 0]

Replays the isolator (fdi_drake.fdi.isolation_report, with the run's own scenario.yaml)
on RUN_DIR/logs.npz and counts, per time bin, the evaluations that were decided and the
undecided ones by cause: the settling gate waiting on the detector (its quiet time and
settle_time), the gate's direction-rate test, the nominal not latched yet, more than
k_max parameters flagged, or persistence (the evaluation's own result differs from one
of the last few). E.g. the noisy BlueROV2 study run to 12 000 s (duration: 12000.0 in a
copy of scenarios/bluerov2_heavy_noisy.yaml): after the payload almost every undecided
report is held back by persistence, a parameter at its tolerance flickering in and out of
the set.
"""

import argparse
import collections
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from fdi_drake.app.logstore import read_npz  # noqa: E402
from fdi_drake.config.scenario import load_scenario  # noqa: E402
from fdi_drake.fdi import isolation_report as report  # noqa: E402
from fdi_drake.fdi.detection import last_unsettled_time  # noqa: E402
from fdi_drake.fdi.settling import is_settled, quiet_long_enough  # noqa: E402

CAUSES = ("decided", "gate: detector", "gate: rate", "no nominal yet", "over k_max",
          "persistence")


def cause(settings, t, theta_hat, nominal, history, detection, result, raw):
    """The cause of one evaluation's report (one of CAUSES); `result` its own result
    before persistence, `raw` the earlier ones."""
    if report.persistent(settings, result, raw[-report.persistence_samples(settings):]).k \
            is not None:
        return "decided"
    now, before = report.averaged_estimates(settings, theta_hat, history)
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


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("run", type=Path, help="a run's --out folder (logs.npz, scenario.yaml)")
    parser.add_argument("--bin", type=float, default=1000.0, help="bin width, s")
    parser.add_argument("--from", dest="start", type=float, default=0.0,
                        help="first time counted, s")
    args = parser.parse_args(argv)
    for name in ("logs.npz", "scenario.yaml"):
        if not (args.run / name).is_file():
            raise SystemExit(f"undecided_reasons: {args.run / name} not found")
    scenario = load_scenario(args.run / "scenario.yaml")
    settings, index = scenario.isolation, scenario.vehicle().index
    counts = collections.defaultdict(collections.Counter)
    raw = []
    for t, theta_hat, nominal, history, detection in report.evaluation_inputs(
            settings, read_npz(args.run / "logs.npz")):
        result = report.evaluate_with_history(settings, t, theta_hat, nominal, history,
                                              detection, index=index)
        if t >= args.start:
            counts[args.bin * (t // args.bin)][cause(settings, t, theta_hat, nominal,
                                                     history, detection, result, raw)] += 1
        raw.append(result)
    print("from (s) | " + " | ".join(CAUSES))
    for start in sorted(counts):
        print(f"{start:8.0f} | " + " | ".join(str(counts[start][c]) for c in CAUSES))


if __name__ == "__main__":
    main()
