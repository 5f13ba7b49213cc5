"""Estimators side by side, each with its own calibration (`make baselines-bluerov2`).

    estimator_comparison.py scenario BASE.yaml --method ekf [--calibration DIR] --out FILE
        BASE with estimator.method set and, with --calibration, the detection and isolation
        settings of DIR/calibration.yaml (a `fdi-drake calibrate` fragment) applied.
    estimator_comparison.py table DIR... --out FILE.md
        One table of the `fdi-drake montecarlo` folders DIR... (metrics.json each).

`fdi-drake montecarlo --estimators nsaid rls ekf` runs every estimator on one scenario, so
with one detector; here each estimator's thresholds and tolerances are fitted to its own
fault-free residuals (calibration seeds 1001..), then evaluated on seeds 1..N.
"""

import argparse
import dataclasses
import json
import sys
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))  # this checkout's fdi_drake, whichever is installed

from fdi_drake.config.scenario import (ScenarioError, load_scenario,  # noqa: E402
                                    scenario_to_yaml, validate)


def calibrated_scenario(base, method, calibration=None):
    """The scenario of file `base` with estimator.method `method` and the fragment of
    folder `calibration` (its calibration.yaml) applied."""
    s = load_scenario(base)
    s.estimator = dataclasses.replace(s.estimator, method=method)
    if calibration is not None:
        fragment = yaml.safe_load((Path(calibration) / "calibration.yaml").read_text())
        for section in ("detection", "isolation"):
            for key, value in (fragment.get(section) or {}).items():
                setattr(getattr(s, section), key, value)
    validate(s)
    return s


def _delay(a):
    d = a["detection_delay_s"]
    return "-" if d["median"] is None else f"{d['median']:.3g} s / {d['max']:.3g} s"


def _rate(x):
    return "-" if x is None else f"{100 * x:.0f} %"


def table(folders):
    """Markdown: one row per (estimator, method) of each folder's aggregate results."""
    lines = ["| estimator | method | false alarms / h (armed fault-free h) | detection delay "
             "median / max | missed | correct at end | wrong reports | isolation delay "
             "(median) | parameter error at end (median) | wall s per simulated h |",
             "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|"]
    for folder in folders:
        doc = json.loads((Path(folder) / "metrics.json").read_text())
        for estimator, by_method in doc["results"].items():
            hours = doc["counts"][estimator]["armed_fault_free_hours"]
            for method, a in by_method.items():
                fa = a["false_alarms_per_hour"]
                iso = a["isolation_delay_s"]
                err = a["parameter_error_at_end"]["median"]
                lines.append(
                    f"| {estimator} | {method} | "
                    + ("-" if fa is None else f"{fa:.3g}")
                    + ("" if hours is None else f" ({hours:.3g} h)")
                    + f" | {_delay(a)} | {_rate(a['missed_detection_rate'])} | "
                    f"{_rate(a['isolation_correct_at_end_rate'])} | "
                    f"{_rate(a['wrong_report_rate'])} | "
                    + ("-" if iso is None else f"{iso:.4g} s")
                    + " | " + ("-" if err is None else f"{err:.3g}")
                    + f" | {a['wall_time_per_simulated_hour_s']:.3g} |")
    return "\n".join(lines) + "\n"


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="command", required=True)
    sc = sub.add_parser("scenario")
    sc.add_argument("base")
    sc.add_argument("--method", required=True)
    sc.add_argument("--calibration")
    sc.add_argument("--out", required=True)
    tb = sub.add_parser("table")
    tb.add_argument("folders", nargs="+")
    tb.add_argument("--out", required=True)
    args = parser.parse_args(argv)
    try:
        if args.command == "scenario":
            text = scenario_to_yaml(calibrated_scenario(args.base, args.method,
                                                        args.calibration))
        else:
            text = table(args.folders)
    except (ScenarioError, OSError, KeyError) as e:
        print(f"estimator_comparison: {e}", file=sys.stderr)
        return 1
    Path(args.out).parent.mkdir(parents=True, exist_ok=True)
    Path(args.out).write_text(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
