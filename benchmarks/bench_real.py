"""What "a real vehicle" costs (issue 16: at most 1.5 x the noise-free study): each
vehicle's `_real` scenario (plant lag, reverse thrust, gusty current; the FDI told a lag,
asymmetric thrust, the water track, the scale held) against its noise-free study over
the same simulated time, and the steps in between (the noisy study; the real plant with
the plain FDI).

    python benchmarks/bench_real.py [--vehicle paper_3dof|bluerov2] [--duration 600]
                                    [--repeats 3]

Runs are interleaved (one of each configuration per round), so a change of the shared
machine's load hits all alike; prints the median wall and process CPU time of each and
their ratios to the noise-free run, and the derivative evaluations per simulated s.
"""

import argparse
import dataclasses
import statistics
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from fdi_drake.app.run import simulate  # noqa: E402
from fdi_drake.config.scenario import load_scenario  # noqa: E402

STUDIES = {"paper_3dof": ("paper_3dof", "paper_3dof_noisy", "paper_3dof_real"),
           "bluerov2": ("bluerov2_heavy", "bluerov2_heavy_noisy", "bluerov2_heavy_real")}


def configurations(vehicle, duration):
    noise_free, noisy, real = (load_scenario(ROOT / "scenarios" / f"{name}.yaml")
                               for name in STUDIES[vehicle])
    plain_fdi = dataclasses.replace(noisy, plant=real.plant, current=real.current)
    configs = {"noise-free study": noise_free, "noisy study": noisy,
               "real plant, the noisy study's FDI": plain_fdi, "real (the _real scenario)": real}
    return {name: dataclasses.replace(s, duration=duration) for name, s in configs.items()}


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--vehicle", choices=sorted(STUDIES), default="paper_3dof")
    parser.add_argument("--duration", type=float, default=600.0, help="simulated s per run")
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args()
    configs = configurations(args.vehicle, args.duration)
    next(iter(configs.values())).vehicle().warm_up()
    walls = {name: [] for name in configs}
    cpus = {name: [] for name in configs}
    evals, errors = {}, {}
    for _ in range(args.repeats):
        for name, scenario in configs.items():
            cpu_start = time.process_time()
            result = simulate(scenario)
            cpus[name].append(time.process_time() - cpu_start)
            walls[name].append(result.summary["wall_time_s"])
            evals[name] = result.integrator_stats["derivative_evaluations"]
            errors[name] = result.error
    print(f"{args.vehicle}, {args.duration:g} s simulated, median of {args.repeats} "
          "interleaved runs")
    wall0 = statistics.median(walls["noise-free study"])
    cpu0 = statistics.median(cpus["noise-free study"])
    for name, times in walls.items():
        wall, cpu = statistics.median(times), statistics.median(cpus[name])
        print(f"{name:36s} wall {wall:7.2f} s  cpu {cpu:7.2f} s  "
              f"{evals[name] / args.duration:6.1f} evals/sim s  "
              f"ratio to noise-free: wall {wall / wall0:4.2f}, cpu {cpu / cpu0:4.2f}"
              + (f"  (stopped: {errors[name]})" if errors[name] else ""))


if __name__ == "__main__":
    main()
