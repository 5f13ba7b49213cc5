"""The published REMUS 100 model against a recorded log, equation by equation, as a
markdown table on stdout (docs/models.md, "The REMUS 100 against its logs"):

    python tools/remus100_equation_fit.py LOG.csv.gz [--scenario scenarios/remus100.yaml]

The log is read through the scenario's `log:` section, its water track through the fitted
current when the scenario sets `sensors.current_fit_time` (as the FDI reads it); the
commands are lagged as its `actuator:` section says (first order, 0.1 s fins, 1 s
propeller), every signal averaged
over 5 s, v_dot their central differences, one sample a second from 600 to 7000 s. Per
equation: the RMS of W_pa theta at the published values, then with that equation's own
parameters fitted by least squares (the others held). Last, the surge equation's
residual with the propeller's advance on the speed through the water instead of over
ground: what chose the model's advance speed.
"""

import argparse
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from fdi_drake.app.recorded_log import read_log  # noqa: E402
from fdi_drake.config.scenario_yaml import load_scenario  # noqa: E402
from fdi_drake.fdi import current_fit  # noqa: E402
from fdi_drake.models.remus100 import structure  # noqa: E402

#: equation (row of W) -> the parameters fitted in it
FITTED = {
    "surge": (0, "prop_x1 prop_x2 hull_drag rudder_y stern_z"),
    "sway": (1, "cross_flow rudder_y"),
    "heave": (2, "dl3 hull_lift net_weight stern_z"),
    "roll": (3, "dl4 moment_z prop_k1 prop_k2 moment_y"),
    "pitch": (4, "dl5 moment_z stern_m moment_x"),
    "yaw": (5, "dl6 cross_flow rudder_n"),
}
AVERAGE = 5.0          # s
SPAN = (600.0, 7000.0)  # s


def lagged(t, xi, time_constants):
    """Each command through its first-order lag (explicit steps at the log's times)."""
    out = np.array(xi, dtype=float)
    for k in range(1, len(t)):
        rate = (xi[k - 1] - out[k - 1]) / np.maximum(time_constants, 1e-12)
        out[k] = out[k - 1] + (t[k] - t[k - 1]) * rate
    return out


def averaged(t, x):
    n = max(1, int(round(AVERAGE / np.median(np.diff(t)))))
    kernel = np.ones(n) / n
    return np.column_stack([np.convolve(x[:, j], kernel, "same") for j in range(x.shape[1])])


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("log")
    parser.add_argument("--scenario", default="scenarios/remus100.yaml")
    args = parser.parse_args()
    scenario = load_scenario(args.scenario)
    model = scenario.vehicle()
    log = read_log(args.log, model, scenario.log)
    t = log.t
    xi = lagged(t, log.xi, scenario.actuator.time_constants(model.nu))
    v_water = log.v_water
    if scenario.sensors.current_fit_time > 0.0:  # through the fitted current, as the FDI
        v_water = current_fit.water_velocity(model, t, log.q, log.v, log.v_water,
                                             scenario.sensors.current_fit_time)
    v, v_r, q, xi = (averaged(t, x) for x in (log.v, v_water, log.q, xi))
    vdot = np.gradient(v, t, axis=0)
    rows = np.flatnonzero((t > SPAN[0]) & (t < SPAN[1]))[::int(round(1.0 / np.median(np.diff(t))))]
    theta, names = model.theta_true, model.parameter_names
    w = np.array([model.regressor_water(vdot[k], v[k], v_r[k], q[k], xi[k]) for k in rows])
    print("| equation | residual, published | fitted | fitted / published |")
    print("|---|---:|---:|---|")
    for equation, (row, free) in FITTED.items():
        free = [names.index(n) for n in free.split()]
        held = [j for j in range(len(names)) if j not in free]
        target = -w[:, row, held] @ theta[held]
        solution = np.linalg.lstsq(w[:, row, free], target, rcond=None)[0]
        published = np.sqrt(np.mean((w[:, row] @ theta) ** 2))
        fitted = np.sqrt(np.mean((w[:, row, free] @ solution - target) ** 2))
        ratios = ", ".join(f"{names[j]} {x / theta[j]:.2f}" if theta[j] else f"{names[j]} {x:.3g}"
                           for j, x in zip(free, solution))
        print(f"| {equation} | {published:.4g} | {fitted:.4g} | {ratios} |")
    # the advance on the speed through the water: w_other(v_r) with its own |v_r|
    m = model.blocks[0].slice
    water = np.array([
        (model.w_mass(vdot[k]) + model.coriolis_columns_water(v[k], v_r[k]))[0] @ theta[m]
        + structure.w_other(v_r[k], q[k], xi[k])[0] @ theta[m.stop:] for k in rows])
    print(f"\nsurge residual, the advance on the speed through the water: "
          f"{np.sqrt(np.mean(water ** 2)):.4g} N RMS (mean {water.mean():+.3g} N); over "
          f"ground: {np.sqrt(np.mean((w[:, 0] @ theta) ** 2)):.4g} N RMS")


if __name__ == "__main__":
    main()
