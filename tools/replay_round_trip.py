"""The round trip of README's "FDI on recorded logs": a study run, its log exported to CSV
and analysed, and the two compared (detections, isolation reports, component reports).

    python tools/replay_round_trip.py [--scenario FILE] [--fixed-step DT]

--fixed-step runs both with a fixed-step integrator of step DT (so the same steps).
With a scenario whose sensors are sampled (``sensors.sampled``, as
scenarios/bluerov2_heavy_sampled.yaml) the replay holds the log's samples as the run did,
and it also says whether the estimates are equal bit for bit.
"""

import argparse
import dataclasses
import sys
import tempfile
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from fdi_drake.app.analyze import analyze  # noqa: E402
from fdi_drake.app.recorded_log import read_log, write_csv  # noqa: E402
from fdi_drake.app.run import simulate, write_outputs  # noqa: E402
from fdi_drake.config.scenario import load_scenario  # noqa: E402


def reports(summary):
    return [(r["time"], r["status"], tuple(r["faulty"])) for r in summary["isolations"]]


def component_reports(summary):
    return [(r["time"], r["component_status"], tuple(r["components"]))
            for r in summary["isolations"]]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scenario", default=str(ROOT / "scenarios" / "paper_3dof.yaml"))
    parser.add_argument("--fixed-step", type=float, metavar="DT")
    args = parser.parse_args()
    scenario = load_scenario(args.scenario)
    if args.fixed_step:
        scenario = dataclasses.replace(scenario, integrator=dataclasses.replace(
            scenario.integrator, use_error_control=False, max_step_size=args.fixed_step))
    run = simulate(scenario)
    with tempfile.TemporaryDirectory(prefix="round_trip.") as tmp:
        write_outputs(run, Path(tmp) / "run")
        model = scenario.vehicle()
        write_csv(Path(tmp) / "log.csv", model, read_log(Path(tmp) / "run" / "logs.npz", model))
        replay = analyze(scenario, read_log(Path(tmp) / "log.csv", model))
    ours, theirs = reports(replay.summary), reports(run.summary)
    print(f"run detections:    {[(round(d['time'], 1), d['signal']) for d in run.summary['detections']]}")
    print(f"replay detections: {[(round(d['time'], 1), d['signal']) for d in replay.summary['detections']]}")
    same = sum(a == b for a, b in zip(ours, theirs))
    print(f"isolation reports: {len(theirs)} in the run, {len(ours)} in the replay, {same} equal")
    for a, b in zip(theirs, ours):
        if a != b:
            print(f"  t = {a[0]:6.0f} s: run {a[1]} {list(a[2])}, replay {b[1]} {list(b[2])}")
    ours_c, theirs_c = component_reports(replay.summary), component_reports(run.summary)
    print(f"component reports: {sum(a == b for a, b in zip(ours_c, theirs_c))} of "
          f"{len(theirs_c)} equal")
    for a, b in zip(theirs_c, ours_c):
        if a != b:
            print(f"  t = {a[0]:6.0f} s: run {a[1]} {list(a[2])}, replay {b[1]} {list(b[2])}")
    equal = np.array_equal(np.asarray(run.logs["theta_hat"][1]),
                           np.asarray(replay.logs["theta_hat"][1]))
    print(f"theta_hat equal bit for bit at all {run.logs.rows('theta_hat')} logged times: "
          f"{equal}")
    print(f"last report equal: {ours[-1] == theirs[-1]} ({theirs[-1][1]} {list(theirs[-1][2])})")
    print(f"replay: {scenario.duration / replay.summary['wall_time_s']:.0f} simulated s per wall s")


if __name__ == "__main__":
    main()
