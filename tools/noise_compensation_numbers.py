"""The README's numbers on NS-AID's noise compensation ("At DVL-grade noise"), re-made.

    python tools/noise_compensation_numbers.py [--quick]

Runs scenarios/bluerov2_heavy_noisy.yaml on evaluation seeds 1 and 2, and on seed 1
without the compensation (gains.velocity_noise_std empty, all else the same), and
scenarios/bluerov2_heavy_sampled.yaml (the same, sampled) on seeds 1 and 2; prints
for each: the normalised parameter error (fdi_drake.fdi.metrics.parameter_error) at 2000 s,
roll and pitch ranges before and after the first fault, and the isolator's decided reports
after each fault (exactly the truth, naming an unchanged parameter), by parameter and by
component. Then the 3-DOF noisy
study (scenarios/paper_3dof_noisy.yaml) on calibration seeds 1001 and 1002, plain and
compensated (its sensors' v std): the error at 1100 and 3500 s. `--quick` skips the 3-DOF
(~3 min of the ~5).
"""

import argparse
import dataclasses
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))  # this checkout's fdi_drake, whichever is installed

from fdi_drake.app.run import simulate  # noqa: E402
from fdi_drake.config.scenario import load_scenario, with_seed  # noqa: E402
from fdi_drake.fdi.components import changed_components  # noqa: E402
from fdi_drake.fdi.metrics import changed_parameters, fault_times, parameter_error  # noqa: E402


def seeded(scenario, seed, compensate=True):
    """`scenario` on `seed` (``scenario.with_seed``), without NS-AID's noise compensation
    unless `compensate`."""
    scenario = with_seed(scenario, seed)
    if compensate:
        return scenario
    return dataclasses.replace(scenario, gains=dataclasses.replace(scenario.gains,
                                                                   velocity_noise_std=[]))


def errors_at(scenario, result, times):
    t, theta_hat = (np.asarray(x) for x in result.logs["theta_hat"])
    truth_t, truth = (np.asarray(x) for x in result.logs["theta_pa"])
    return [parameter_error(theta_hat[np.searchsorted(t, at)],
                            truth[np.searchsorted(truth_t, at, side="right") - 1])
            for at in times]


def roll_pitch_ranges(result, split):
    t, q = (np.asarray(x) for x in result.logs["q"])
    w, x, y, z = q[:, 3:7].T
    roll = np.degrees(np.arctan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y)))
    pitch = np.degrees(np.arcsin(np.clip(2 * (w * y - z * x), -1, 1)))
    before = t < split
    return [(a[m].min(), a[m].max()) for m in (before, ~before) for a in (roll, pitch)]


def report_counts(scenario, result):
    """Per fault: (decided reports, exactly the truth, naming an unchanged parameter,
    time of the first exact one) up to the next fault; then the same three counts and
    first time for the component reports (against the components the truth touches)."""
    model = scenario.vehicle()
    times = fault_times(scenario) + [scenario.duration + 1.0]
    out = []
    for start, end in zip(times[:-1], times[1:]):
        truth = changed_parameters(scenario, start + 1e-6)
        parts = changed_components(truth, model.component_list)
        here = [r for r in result.summary["isolations"] if start < r["time"] < end]
        decided = [r for r in here if r["status"] == "fault"]
        exact = [r for r in decided if set(r["faulty"]) == truth]
        stray = [r for r in decided if not set(r["faulty"]) <= truth]
        by_part = [r for r in here if r["component_status"] == "fault"]
        exact_parts = [r for r in by_part if set(r["components"]) == parts]
        stray_parts = [r for r in by_part if not set(r["components"]) <= parts]
        out.append((len(decided), len(exact), len(stray), exact[0]["time"] if exact else None,
                    len(by_part), len(exact_parts), len(stray_parts),
                    exact_parts[0]["time"] if exact_parts else None))
        assert all(n in model.parameter_names for r in decided for n in r["faulty"])
    return out


def bluerov2(file, cases):
    """The study of scenarios/`file` on each (seed, compensated) case."""
    study = load_scenario(ROOT / "scenarios" / file)
    first = fault_times(study)[0]
    for seed, compensate in cases:
        scenario = seeded(study, seed, compensate)
        result = simulate(scenario)
        (error,) = errors_at(scenario, result, [first])
        ranges = roll_pitch_ranges(result, first)
        print(f"{study.name}, seed {seed}, {'compensated' if compensate else 'plain'}: "
              f"error at {first:g} s {error:.3f}; roll/pitch before "
              f"[{ranges[0][0]:.0f}, {ranges[0][1]:.0f}] / [{ranges[1][0]:.0f}, "
              f"{ranges[1][1]:.0f}] deg, after [{ranges[2][0]:.0f}, {ranges[2][1]:.0f}] / "
              f"[{ranges[3][0]:.0f}, {ranges[3][1]:.0f}] deg")
        for t, counts in zip(fault_times(scenario), report_counts(scenario, result)):
            decided, exact, stray, first_exact, *parts = counts
            print(f"  after the fault at {t:g} s: {decided} decided reports, {exact} exactly "
                  f"the truth (first at {first_exact} s), {stray} naming an unchanged "
                  f"parameter")
            print(f"    by component: {parts[0]} decided, {parts[1]} exactly the changed "
                  f"components (first at {parts[3]} s), {parts[2]} naming another")


def uuv3dof():
    study = load_scenario(ROOT / "scenarios" / "paper_3dof_noisy.yaml")
    at = (1100.0, 3500.0)
    for seed in (1001, 1002):
        for compensate in (False, True):
            scenario = seeded(study, seed)
            if compensate:
                scenario = dataclasses.replace(scenario, gains=dataclasses.replace(
                    scenario.gains, velocity_noise_std=list(scenario.sensors.noise_std.v)))
            errors = errors_at(scenario, simulate(scenario), at)
            print(f"3-DOF noisy, seed {seed}, {'compensated' if compensate else 'plain'}: "
                  + ", ".join(f"error at {t:g} s {e:.4f}" for t, e in zip(at, errors)))


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="skip the 3-DOF runs")
    args = parser.parse_args(argv)
    bluerov2("bluerov2_heavy_noisy.yaml", ((1, True), (2, True), (1, False)))
    bluerov2("bluerov2_heavy_sampled.yaml", ((1, True), (2, True)))
    if not args.quick:
        uuv3dof()


if __name__ == "__main__":
    main()
