"""Experiment: the noisy 6-DOF study's isolation with a longer averaging window.

    python tools/experiments/noisy_average_window.py [--windows 30 100 300 600]

For each isolation.average_window W the isolation tolerances and gate_rate_tol are
re-calibrated exactly as `fdi-drake calibrate` does (fdi_drake.fdi.isolation_calibration.
calibrate_isolation, 1.5 x the largest deviation on fault-free runs of seeds 1001-1004,
the scenario's rel_tols/zero_floors emptied first), then the isolator is REPLAYED
(fdi_drake.fdi.isolation_report.replay) with those settings on runs simulated once:

* calibration-type faulted runs, seeds 1001 and 1002: the study's faults replaced by the
  noise-free study's calibration case with other faults (scenarios/cases/
  bluerov2_heavy_isolation.yaml, `fdi-drake calibrate-isolation`): T6 at half thrust
  at 2000 s, a payload mass x1.1 / drag x1.5 at 4000 s;
* the fault-free runs 1001-1004 (in-sample: the tolerances come from them) and 1005-1006
  (fault-free, held out of the calibration; not evaluation seeds).

The evaluation seeds (1-10) are never run. Estimates, nominal and detection do not depend
on the isolation settings, so one simulation per run serves every W. Writes
results/exp/noisy_average_window.json and prints the tables.
"""

import argparse
import collections
import dataclasses
import json
import pickle
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "tools"))

from fdi_drake.app.calibrate_isolation import load_cases  # noqa: E402
from fdi_drake.app.calibration import calibration_scenario  # noqa: E402
from fdi_drake.app.run import simulate  # noqa: E402
from fdi_drake.config.scenario import load_scenario, with_seed  # noqa: E402
from fdi_drake.fdi.isolation import UNEXPLAINED  # noqa: E402
from fdi_drake.fdi.isolation_calibration import calibrate_isolation  # noqa: E402
from fdi_drake.fdi.isolation_report import replay, thin_for_replay  # noqa: E402
from fdi_drake.fdi.metrics import changed_parameters  # noqa: E402

STUDY = ROOT / "scenarios" / "bluerov2_heavy_noisy.yaml"
CASES = ROOT / "scenarios" / "cases" / "bluerov2_heavy_isolation.yaml"
T6_PAYLOAD = "T6 half, payload +10 % / +50 %"
CACHE = ROOT / "results" / "exp"
CAL_SEEDS = (1001, 1002, 1003, 1004)
HELD_OUT_FREE = (1005, 1006)
FAULTED_SEEDS = (1001, 1002)


def faulted_case(study, seed):
    faults = load_cases(CASES, study)[T6_PAYLOAD].faults
    return with_seed(dataclasses.replace(study, faults=faults), seed)


def run_once(label, scenario):
    """Thinned logs of one simulation, cached in results/exp/."""
    path = CACHE / f"{label}.pkl"
    if path.exists():
        return pickle.loads(path.read_bytes())
    result = simulate(scenario)
    if result.error:
        raise SystemExit(f"{label}: {result.error}")
    logs = thin_for_replay(result.logs)
    print(f"simulated {label}: wall {result.summary['wall_time_s']:.0f} s", file=sys.stderr)
    CACHE.mkdir(parents=True, exist_ok=True)
    path.write_bytes(pickle.dumps(logs))
    return logs


def logged_reports(logs):
    times, report = logs["isolation"]
    return [(float(t), int(r[1]), tuple(np.flatnonzero(r[2:] > 0))) for t, r in zip(times, report)]


def replayed(settings, logs, index):
    out = []
    for t, res in replay(settings, logs, index):
        k = -1 if res.k is None else int(res.k)
        out.append((float(t), k, tuple(int(i) for i in res.faulty)))
    return out


def summarise(case, reports, names, arm_time):
    """Per fault segment: decided reports, faulted ones, the most common set, wrong ones."""
    t6 = {"a36", "a46", "a56"}
    load = set(changed_parameters(case, 1e9)) - t6
    segments = {"T6 (2000-4000 s)": (2000.0, 4000.0), "payload (4000-6000 s)": (4000.0, 1e9)}
    out = {}
    for seg, (start, end) in segments.items():
        rows = [(t, k, {names[i] for i in f}) for t, k, f in reports
                if start < t <= end and t >= arm_time and k != -1]
        changed = set(changed_parameters(case, start + 1.0))
        faulted = [(t, s) for t, k, s in rows if k > 0]
        wrong = [(t, sorted(s - changed)) for t, s in faulted if s - changed]
        counts = collections.Counter(frozenset(s) for _, s in faulted)
        common = max(counts, key=counts.get) if counts else frozenset()
        d = {"decided": len(rows), "faulted": len(faulted),
             "unexplained": sum(k == UNEXPLAINED for _, k, _ in rows),
             "no_fault": sum(k == 0 for _, k, _ in rows),
             "first_faulted_t": faulted[0][0] if faulted else None,
             "most_common_set": sorted(common), "most_common_count": counts.get(common, 0),
             "first_most_common_t": next((t for t, s in faulted if frozenset(s) == common),
                                         None),
             "wrong": len(wrong), "first_wrong": wrong[:3],
             "stray_names": sorted(set().union(*[set(w) for _, w in wrong])) if wrong else []}
        if seg.startswith("T6"):
            exact = [t for t, s in faulted if s == t6]
            d["exact_T6_count"] = len(exact)
            d["first_exact_T6_t"] = exact[0] if exact else None
        else:
            d["payload_named_in_common"] = len(common & load)
            d["max_payload_named"] = max((len(s & load) for _, s in faulted), default=0)
            d["payload_union"] = len(set().union(*[s for _, s in faulted]) & load) if faulted else 0
            d["T6_kept_in_common"] = len(common & t6)
            d["last_set"] = sorted(faulted[-1][1]) if faulted else []
            d["last_payload_named"] = len(faulted[-1][1] & load) if faulted else 0
            d["missing_from_common"] = sorted(load - common)
        out[seg] = d
    return out


def free_summary(reports, names, arm_time):
    rows = [(t, k, f) for t, k, f in reports if t >= arm_time and k != -1]
    faulted = [(t, sorted(names[i] for i in f)) for t, k, f in rows if k > 0]
    return {"decided": len(rows), "faulted": len(faulted), "first": faulted[:3]}


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--windows", type=float, nargs="+", default=[30.0, 100.0, 300.0, 600.0])
    args = parser.parse_args()
    committed = load_scenario(STUDY)
    model = committed.vehicle()
    names, index = model.parameter_names, model.index
    arm = committed.detection.arm_time
    empty = dataclasses.replace(committed, isolation=dataclasses.replace(
        committed.isolation, rel_tols={}, zero_floors={}))

    free = {s: run_once(f"free_{s}", calibration_scenario(committed, s))
            for s in CAL_SEEDS + HELD_OUT_FREE}
    cases = {s: faulted_case(committed, s) for s in FAULTED_SEEDS}
    faulted = {s: run_once(f"t6payload_{s}", cases[s]) for s in FAULTED_SEEDS}

    # Checks: the replay with the committed settings reproduces the runs' own reports,
    # and the W = 30 s calibration on these runs reproduces the committed fragment.
    checks = {}
    for label, logs in [*((f"t6payload_{s}", l) for s, l in faulted.items()),
                        *((f"free_{s}", l) for s, l in free.items())]:
        ours, theirs = replayed(committed.isolation, logs, index), logged_reports(logs)
        checks[label] = sum(a == b for a, b in zip(ours, theirs)) == len(theirs) == len(ours)
    print("replay == run's own reports:", checks)

    results = {"checks": checks, "windows": {}}
    for w in args.windows:
        scen = dataclasses.replace(empty, isolation=dataclasses.replace(
            empty.isolation, average_window=w))
        fragment = calibrate_isolation(scen, [free[s] for s in CAL_SEEDS])
        settings = dataclasses.replace(scen.isolation, **fragment)
        if w == committed.isolation.average_window:
            same = (fragment["rel_tols"] == committed.isolation.rel_tols
                    and fragment["zero_floors"] == committed.isolation.zero_floors
                    and fragment["gate_rate_tol"] == committed.isolation.gate_rate_tol)
            print(f"W={w:.0f}: calibration reproduces the committed tolerances: {same}")
            results["committed_reproduced"] = same
        entry = {"fragment": fragment, "faulted": {}, "free": {}, "free_no_after_detection": {}}
        for s in FAULTED_SEEDS:
            entry["faulted"][s] = summarise(cases[s], replayed(settings, faulted[s], index),
                                            names, arm)
        loose = dataclasses.replace(settings, after_detection=False)
        for s in CAL_SEEDS + HELD_OUT_FREE:
            entry["free"][s] = free_summary(replayed(settings, free[s], index), names, arm)
            entry["free_no_after_detection"][s] = free_summary(
                replayed(loose, free[s], index), names, arm)
        results["windows"][f"{w:.0f}"] = entry
        print(json.dumps({"W": w, "gate_rate_tol": fragment["gate_rate_tol"],
                          "faulted": entry["faulted"], "free": entry["free"],
                          "free_no_after_detection": entry["free_no_after_detection"]},
                         default=str), flush=True)
    (CACHE / "noisy_average_window.json").write_text(json.dumps(results, indent=1, default=str))


if __name__ == "__main__":
    main()
