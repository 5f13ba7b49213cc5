"""Isolation tolerances of the BlueROV2 study from calibration runs with OTHER faults than
the study's (scenarios/bluerov2_heavy.yaml: T5 at half thrust, then a payload).

    python tools/calibrate_bluerov2_isolation.py [--out docs/bluerov2/isolation_calibration]

Why: tolerances from a fault-free run only (`fdi-drake calibrate`) follow the converged
estimate, but after a thruster fault the estimate re-converges for ~2000 s and, while it
does, the columns of the thrusters driven alike (the vertical ones share their large slow
sinusoid) move too: a parameter that did not change then leaves a tolerance fitted to the
fault-free spread. So the tolerances here are 1.5 x (fdi_drake.fdi.isolation_calibration's
margin) the largest deviation of each parameter *that did not change* from the scaled
nominal, over the evaluations after arming where the settling gate is open (the only ones
that report), in: the study without faults, and the study's inputs and gains with
T6, T7, T8 each at half thrust (2000 s), the T6 run adding a payload unlike the study's
(mass +10 %, drag +50 %, at 4000 s). The study's own faults are never run here.
Prints the YAML fragment (isolation: rel_tols, zero_floors) and writes it with the
numbers to --out.
"""

import argparse
import dataclasses
import json
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from fdi_drake.app.run import simulate  # noqa: E402
from fdi_drake.app.scenario import Fault, load_scenario  # noqa: E402
from fdi_drake.fdi.isolation import relative_scale  # noqa: E402
from fdi_drake.fdi.isolation_calibration import DEFAULT_MARGIN, _round_up  # noqa: E402
from fdi_drake.fdi.isolation_report import (averaged_estimates, evaluation_inputs,  # noqa: E402
                                            gate_samples, tolerances)
from fdi_drake.fdi.metrics import changed_parameters  # noqa: E402
from fdi_drake.fdi.settling import direction_rate  # noqa: E402


def half_thrust(j, time):
    return Fault(time=time, scale={f"a{i}{j}": 0.5 for i in range(1, 7)})


def payload(time, mass, drag):
    scale = {f"m{i}{i}": mass for i in range(1, 7)}
    scale.update({f"{d}{i}": drag for d in ("dl", "dq") for i in range(1, 7)})
    return Fault(time=time, scale=scale)


def calibration_cases(study):
    return {
        "fault-free": dataclasses.replace(study, faults=[]),
        "T6 half, payload +10 % / +50 %": dataclasses.replace(
            study, faults=[half_thrust(6, 2000.0), payload(4000.0, 1.1, 1.5)]),
        "T7 half": dataclasses.replace(study, faults=[half_thrust(7, 2000.0)],
                                       duration=4000.0),
        "T8 half": dataclasses.replace(study, faults=[half_thrust(8, 2000.0)],
                                       duration=4000.0),
    }


def unchanged_deviations(scenario, logs):
    """(evaluations, n) deviations of the gate-open evaluations after arming, NaN where
    the parameter had changed by then (the relative method's measure, as in
    fdi_drake.fdi.isolation_calibration.estimate_spread)."""
    settings = scenario.isolation
    index = scenario.vehicle().index
    names = scenario.vehicle().parameter_names
    rel_tol, zero_floor = tolerances(settings, index)
    inputs = evaluation_inputs(settings, logs)
    times = [t for t, *_ in inputs]
    rows = []
    for j, (t, theta_hat, nominal, history, _) in enumerate(inputs):
        if t < scenario.detection.arm_time or np.isnan(nominal[0]):
            continue
        estimate, before = averaged_estimates(settings, theta_hat, history)
        back = j - gate_samples(settings)
        if before is None or back < 0 or direction_rate(
                estimate, before, settings.gate_window) > settings.gate_rate_tol:
            continue  # the gate is shut: no report to get wrong
        s = relative_scale(nominal, estimate, rel_tol, zero_floor)
        a = np.abs(nominal)
        nonzero = a > 1e-12 * a.max()
        scale = np.where(nonzero, abs(s) * a, abs(s) * np.median(a[nonzero]))
        row = np.abs(estimate - np.where(nonzero, s * nominal, 0.0)) / scale
        for name in changed_parameters(scenario, t):
            row[names.index(name)] = np.nan
        rows.append(row)
    return np.array(rows)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scenario", default=str(ROOT / "scenarios" / "bluerov2_heavy.yaml"))
    parser.add_argument("--out", default=str(ROOT / "docs" / "bluerov2" / "isolation_calibration"))
    args = parser.parse_args()
    study = load_scenario(args.scenario)
    names = study.vehicle().parameter_names
    per_case = {}
    for label, scenario in calibration_cases(study).items():
        result = simulate(scenario)
        if result.error:
            raise SystemExit(f"{label}: {result.error}")
        dev = unchanged_deviations(scenario, result.logs)
        per_case[label] = np.nanmax(dev, axis=0)
        print(f"{label}: {len(dev)} gate-open evaluations, wall {result.summary['wall_time_s']:.1f} s",
              file=sys.stderr)
    spread = np.nanmax(np.array(list(per_case.values())), axis=0)
    zero = study.theta_nominal() == 0.0
    tol = {name: max(0.01, _round_up(DEFAULT_MARGIN * spread[i])) for i, name in enumerate(names)}
    fragment = {"rel_tols": {n: tol[n] for i, n in enumerate(names) if not zero[i]},
                "zero_floors": {n: tol[n] for i, n in enumerate(names) if zero[i]}}
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    (out / "isolation_tolerances.json").write_text(json.dumps({
        "margin": DEFAULT_MARGIN, "tolerances": fragment,
        "largest_deviation_per_case": {k: dict(zip(names, np.round(v, 4).tolist()))
                                       for k, v in per_case.items()}}, indent=1))
    print(json.dumps(fragment))


if __name__ == "__main__":
    main()
