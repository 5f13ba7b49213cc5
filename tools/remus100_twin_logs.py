"""Logs of the shared REMUS 100 logs' format from the model's own plant under a depth and
heading autopilot, with faults and currents the shared logs do not have:

    python tools/remus100_twin_logs.py CASES.yaml --out DIR [--only NAME ...] [--duration S]

The vehicle is the identified twin of `scenarios/remus100.yaml` (its calibrated nominal as
the true parameters, the published actuator lags: fins 0.1 s, propeller 1 s), with the
shared logs' sensor noise (MODELS-REMUS100.md, "The recorded logs"), under the autopilot
and survey mission of ``fdi_drake.models.remus100.autopilot`` (10 Hz). Each case of
CASES.yaml (``scenarios/cases/remus100_twin_logs.yaml``) gives a name, a steady current
(speed m/s, direction deg, NED: towards), a mission seed and optionally a fault (scale
and offset per parameter, at fault_time); DIR/NAME.csv.gz is written with the shared
logs' columns and units, which ``fdi-drake analyze ... --scenario scenarios/remus100.yaml``
reads as it reads theirs (``make twin-logs-remus100``). What these logs leave out is what
the FDI's model lacks on the real vehicle (the published model's speed-faded damping,
its propeller's advance-ratio curve): they test the FDI under an autopilot's excitation
with other faults and currents, not against model mismatch.
"""

import argparse
import gzip
import math
import sys
import time
from pathlib import Path

import numpy as np
import yaml

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from fdi_drake.config.scenario_yaml import load_scenario_text  # noqa: E402

HEADER = "t,x,y,z,phi,theta,psi,u,v,w,p,q,r,ur,vr,wr,rudder,stern,rpm"
#: the shared logs' sensor noise: x, y, z, roll, pitch, yaw; u, v, w (and the water
#: track's: 0.02 m/s), p, q, r
NOISE_Q = [0.3, 0.3, 0.02, 0.002, 0.002, 0.004]
NOISE_V = [0.01, 0.01, 0.01, 0.002, 0.002, 0.002]
WATER_TRACK_STD = 0.02


def vehicle_scenario(calibrated, case, duration, fault_time):
    """The twin's scenario (a run's, its inputs unused) for one case."""
    direction = math.radians(float(case["current"]["direction"]))
    speed = float(case["current"]["speed"])
    fault = case.get("fault")
    spec = {
        "model": "remus100", "duration": duration, "log_period": 0.1,
        "true_parameters": calibrated["nominal"],
        "plant": {"thruster_time_constant": [0.1, 0.1, 1.0]},
        "current": {"velocity": [speed * math.cos(direction), speed * math.sin(direction),
                                 0.0]},
        "sensors": {"water_track": True, "seed": int(case.get("mission_seed", 1)),
                    "noise_std": {"q": NOISE_Q, "v": NOISE_V}},
        "faults": [] if not fault else [{"time": fault_time,
                                         "scale": fault.get("scale", {}),
                                         "offset": fault.get("offset", {})}],
    }
    return load_scenario_text(yaml.safe_dump(spec), f"case {case['name']}")


def write_log(path, logs):
    """The shared logs' columns (psi wrapped to [-pi, pi)), as gzip CSV, written whole or
    not at all."""
    t, q = logs["q"]
    _, v = logs["v"]
    _, v_water = logs["v_water"]
    _, xi = logs["xi"]
    q = q.copy()
    q[:, 5] = (q[:, 5] + math.pi) % (2.0 * math.pi) - math.pi
    rows = np.column_stack([t, q, v, v_water[:, :3], xi])
    partial = path.with_suffix(".partial")
    with gzip.open(partial, "wt") as f:
        f.write(HEADER + "\n")
        np.savetxt(f, rows, delimiter=",", fmt="%.6f")
    partial.replace(path)


def run_case(calibrated, case, duration, fault_time, out_dir):
    from fdi_drake.models.remus100.autopilot import Mission, commands
    from fdi_drake.systems.autopilot import build_autopilot_vehicle

    scenario = vehicle_scenario(calibrated, case, duration, fault_time)
    mission = Mission(duration=duration, seed=int(case.get("mission_seed", 1)))

    def law(t, q, v):
        return commands(q, v, *mission.references(t))

    vehicle = build_autopilot_vehicle(
        scenario, law, xi0=[0.0, 0.0, mission.references(0)[2]], period=0.1,
        command_bounds=[0.27, 0.27, 1525.0],
        water_track_std=[WATER_TRACK_STD] * 3 + NOISE_V[3:])
    logs = vehicle.simulate(duration)
    write_log(out_dir / f"{case['name']}.csv.gz", logs)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("cases", type=Path)
    parser.add_argument("--out", type=Path, required=True)
    parser.add_argument("--only", nargs="*", default=None, help="case names to write")
    parser.add_argument("--duration", type=float, default=None,
                        help="s (default: the cases file's)")
    parser.add_argument("--scenario", type=Path, default=ROOT / "scenarios" / "remus100.yaml")
    args = parser.parse_args()
    try:
        spec = yaml.safe_load(args.cases.read_text())
        calibrated = yaml.safe_load(args.scenario.read_text())
    except (OSError, yaml.YAMLError) as e:
        raise SystemExit(f"remus100_twin_logs: {e}")
    duration = float(args.duration or spec["duration"])
    fault_time = float(spec["fault_time"])
    cases = [c for c in spec["cases"] if args.only is None or c["name"] in args.only]
    if args.only and len(cases) != len(set(args.only)):
        raise SystemExit(f"remus100_twin_logs: no case named "
                         f"{sorted(set(args.only) - {c['name'] for c in cases})}")
    args.out.mkdir(parents=True, exist_ok=True)
    for case in cases:
        start = time.perf_counter()
        run_case(calibrated, case, duration, fault_time, args.out)
        print(f"{case['name']}: {duration:g} s in {time.perf_counter() - start:.0f} s",
              flush=True)


if __name__ == "__main__":
    main()
