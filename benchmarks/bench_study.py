"""Speed of the paper's study: simulated seconds per wall second.

    python benchmarks/bench_study.py [--repeats 3] [--scenario FILE] [--compare]

Prints the median of `repeats` runs (machines here are shared: compare numbers from one
run of this script, not across runs). --compare adds the same study with the fast
isolation method and with Drake's default integrator accuracy (1e-4), one run each.
"""

import argparse
import statistics
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from fdi_drake.app.run import simulate  # noqa: E402
from fdi_drake.config.scenario import load_scenario  # noqa: E402


def measure(scenario, repeats):
    walls, stats = [], None
    for _ in range(repeats):
        result = simulate(scenario)
        if result.error:
            raise SystemExit(f"bench_study: {result.error}")
        walls.append(result.summary["wall_time_s"])
        stats = result.integrator_stats
    wall = statistics.median(walls)
    evals = stats["derivative_evaluations"]
    return {
        "wall_s": wall,
        "rate": scenario.duration / wall,
        "evals_per_sim_s": evals / scenario.duration,
        "us_per_eval": 1e6 * wall / evals,
        "steps": stats["steps"],
        "walls": walls,
    }


def line(label, m):
    return (f"{label:44s} {m['rate']:7.0f} sim s/wall s   median wall {m['wall_s']:6.2f} s "
            f"({', '.join(f'{w:.2f}' for w in m['walls'])})   "
            f"{m['evals_per_sim_s']:5.1f} evals/sim s   {m['us_per_eval']:5.1f} us/eval "
            f"(whole diagram, isolation included)")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scenario", default=str(ROOT / "scenarios" / "paper_3dof.yaml"))
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--compare", action="store_true")
    args = parser.parse_args()
    scenario = load_scenario(args.scenario)
    i = scenario.integrator
    print(f"study: {args.scenario}, {scenario.duration:g} s simulated, "
          f"{i.scheme} accuracy {i.accuracy:g}, isolation {scenario.isolation.method}")
    print(line("as configured", measure(scenario, args.repeats)))
    if args.compare:
        scenario.isolation.method = "fast"
        print(line("isolation.method = fast", measure(scenario, 1)))
        scenario.integrator.accuracy = 1e-4
        print(line("fast, integrator.accuracy = 1e-4 (Drake's default)", measure(scenario, 1)))


if __name__ == "__main__":
    main()
