"""What sensor noise and an ocean current cost: the paper's study in still water with exact
measurements, with the DVL-grade noise of scenarios/paper_3dof_noisy.yaml, and with that
noise plus a current.

    python benchmarks/bench_noise.py [--duration 3600] [--repeats 3]

Runs are interleaved (one of each configuration per round), so a change of the shared
machine's load hits all of them alike; prints the median simulated s per wall s of each,
derivative evaluations per simulated s, and the ratios to the noise-free run of the wall
time, of the process's CPU time (less sensitive to the other processes on a shared
machine), and of the derivative evaluations (the integrator's extra work under noise).
"""

import argparse
import copy
import statistics
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from fdi_drake.app.run import simulate  # noqa: E402
from fdi_drake.config.scenario import load_scenario  # noqa: E402


def configurations(duration):
    noise_free = load_scenario(ROOT / "scenarios" / "paper_3dof.yaml")
    noisy = load_scenario(ROOT / "scenarios" / "paper_3dof_noisy.yaml")
    current = copy.deepcopy(noisy)
    current.current.velocity = [0.1, 0.0]
    current.current.std = 0.02
    configs = {"noise-free": noise_free, "DVL-grade noise": noisy,
               "noise + current 0.1 m/s, std 0.02": current}
    for scenario in configs.values():
        scenario.duration = duration
    return configs


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--duration", type=float, default=3600.0, help="simulated s per run")
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args()
    configs = configurations(args.duration)
    walls = {name: [] for name in configs}
    cpus = {name: [] for name in configs}
    evals = {}
    for _ in range(args.repeats):
        for name, scenario in configs.items():
            cpu_start = time.process_time()
            result = simulate(scenario)
            cpus[name].append(time.process_time() - cpu_start)
            if result.error:
                raise SystemExit(f"bench_noise: {name}: {result.error}")
            walls[name].append(result.summary["wall_time_s"])
            evals[name] = result.integrator_stats["derivative_evaluations"]
    print(f"paper study, {args.duration:g} s simulated, median of {args.repeats} "
          f"interleaved runs")
    reference = {"wall": statistics.median(walls["noise-free"]),
                 "cpu": statistics.median(cpus["noise-free"]), "evals": evals["noise-free"]}
    for name, times in walls.items():
        wall, cpu = statistics.median(times), statistics.median(cpus[name])
        print(f"{name:36s} {args.duration / wall:6.0f} sim s/wall s   "
              f"wall {wall:6.2f} s ({', '.join(f'{w:.2f}' for w in times)})   "
              f"{evals[name] / args.duration:5.1f} evals/sim s   "
              f"ratio: wall {wall / reference['wall']:4.2f}, cpu {cpu / reference['cpu']:4.2f}, "
              f"evals {evals[name] / reference['evals']:4.2f}")


if __name__ == "__main__":
    main()
