"""A study's component reports over evaluation seeds, classified per stretch.

    python tools/component_reports.py SCENARIO.yaml [--seeds 10] [--workers 2]

Runs SCENARIO on seeds 1..N (scenario.with_seed: sensors and current) with its faults and
counts, per seed and stretch (armed and fault-free, then from each fault to the next),
the decided component reports (fdi_drake.fdi.components) that are exactly the changed
components, a subset of them (a changed part not named yet), or that name a part that
did not change; and per fault the component isolation delay of the Monte Carlo metrics
(``metrics.isolation_metrics``: to the start of the unbroken run of exactly right
component reports up to the next fault), with the median over the seeds. The README's
10-seed numbers for the noisy and sampled BlueROV2 studies come from this (about 3 min
each on 2 workers).
"""

import argparse
import collections
import statistics
import sys
from multiprocessing import Pool
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from fdi_drake.app.run import simulate  # noqa: E402
from fdi_drake.config.scenario import load_scenario, with_seed  # noqa: E402
from fdi_drake.fdi.components import changed_components  # noqa: E402
from fdi_drake.fdi.isolation_report import GATED  # noqa: E402
from fdi_drake.fdi.metrics import (changed_parameters, fault_times,  # noqa: E402
                                   isolation_metrics)


def classify(scenario, summary):
    """{(stretch, kind): count}: stretch "fault-free" or "after <t> s"; kind "exact",
    "missing <parts>" or "extra <parts>" (and what it misses, if any)."""
    model = scenario.vehicle()
    faults = fault_times(scenario)
    counts = collections.Counter()
    for r in summary["isolations"]:
        t = r["time"]
        if t < scenario.detection.arm_time or r["component_status"] != "fault":
            continue
        truth = changed_components(changed_parameters(scenario, t), model.component_list)
        named = set(r["components"])
        before = [f for f in faults if f < t]
        stretch = f"after {before[-1]:g} s" if before else "fault-free"
        if named == truth:
            kind = "exact"
        elif named < truth:
            kind = "missing " + ", ".join(sorted(truth - named))
        else:
            kind = "extra " + ", ".join(sorted(named - truth))
            if truth - named:
                kind += "; missing " + ", ".join(sorted(truth - named))
        counts[(stretch, kind)] += 1
    return counts


def _one(task):
    path, seed = task
    scenario = with_seed(load_scenario(path), seed)
    result = simulate(scenario)
    if result.error:
        return seed, result.error, None, None
    method = scenario.isolation.method + (GATED if scenario.isolation.gate else "")
    delays = [f["isolation_delay_s"] for f in
              isolation_metrics(scenario, result.logs, method)["components"]["faults"]]
    return seed, None, classify(scenario, result.summary), delays


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("scenario", type=Path)
    parser.add_argument("--seeds", type=int, default=10)
    parser.add_argument("--workers", type=int, default=2)
    args = parser.parse_args(argv)
    if not args.scenario.is_file():
        raise SystemExit(f"component_reports: {args.scenario} not found")
    total, delays = collections.Counter(), []
    with Pool(args.workers) as pool:
        for seed, error, counts, delay in pool.imap(_one, [(args.scenario, s) for s in
                                                           range(1, args.seeds + 1)]):
            if error:
                print(f"seed {seed}: {error}")
                continue
            total.update(counts)
            delays.append(delay)
            print(f"seed {seed}: " + "; ".join(f"{s}: {n} {k}" for (s, k), n in
                                                sorted(counts.items()))
                  + f"; component isolation delays {delay} s", flush=True)
    print("all seeds:")
    for stretch in sorted({s for s, _ in total}):
        here = {k: n for (s, k), n in total.items() if s == stretch}
        print(f"  {stretch}: {sum(here.values())} decided; " + "; ".join(
            f"{n} {k}" for k, n in sorted(here.items(), key=lambda x: -x[1])))
    scenario = load_scenario(args.scenario)
    for j, t in enumerate(fault_times(scenario)):
        isolated = [d[j] for d in delays if d[j] is not None]
        print(f"  fault at {t:g} s: isolated by component on {len(isolated)} of "
              f"{len(delays)} seeds, delay median "
              + (f"{statistics.median(isolated):g} s ({min(isolated):g}-{max(isolated):g} s)"
                 if isolated else "-"))


if __name__ == "__main__":
    main()
