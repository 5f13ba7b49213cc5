"""The identified twin: a simulated vehicle made of what the FDI knows of the real one.

A user of a real vehicle has its logs, not a simulator of it; but once ``calibrate --logs``
has identified its healthy model (the scenario's ``nominal:``) and the actuators' lag is
known (``actuator.time_constant``, e.g. from ``identify-lag``), the scenario can simulate
that identified model. Runs of the twin with faults the vehicle never had (a thruster at
half thrust) show how NS-AID's estimate of the parameters that did not change moves while
it re-converges after a fault, which healthy logs cannot show; ``calibrate-isolation
--twin`` takes its tolerances and settle time from them.

The twin is the scenario with

- the plant's parameters (``true_parameters``) the nominal's, on the plant model's names
  (with asymmetric actuators, the forward coefficients);
- ``plant:`` what the FDI knows: the lag ``actuator.time_constant``, and with asymmetric
  actuators a reverse-thrust ratio per input, the least-squares ratio of that input's
  reverse to forward nominal coefficients (the plant has one ratio per thruster, the
  FDI's model one reverse coefficient per entry); no saturation, no unmodelled drag;
- ``nominal:`` the twin's own parameters as the FDI's model writes them, so that the
  isolator compares with the twin's healthy model exactly;
- the sensors, current, inputs, gains, detection and isolation as they are (the user's
  sensors and the water track's current are known).

What the twin leaves out is what the FDI cannot know (any other unmodelled dynamics); its
runs measure the estimator's behaviour after a fault, not the mismatch. So the twin's
tolerances never replace wider ones the vehicle's own healthy logs gave
(:func:`no_tighter_than`): each parameter's tolerance is the larger of the two.
"""

import dataclasses

import numpy as np

from ..models.asymmetric import AsymmetricActuators


class TwinError(ValueError):
    """The scenario cannot make a twin: ``str()`` says why, in one line."""


def input_of_actuator_parameters(model) -> dict[str, int]:
    """{actuator parameter name: the input it multiplies} of a (base) model, found from
    the regressor: the actuator block's columns of ``regressor`` that are non-zero with
    only that input commanded."""
    block = model.block("a").slice
    names = model.parameter_names[block]
    q = model.normalize_q(np.asarray(model.q0, dtype=float))
    owner = {}
    for j in range(model.nu):
        xi = np.zeros(model.nu)
        xi[j] = 1.0
        columns = np.asarray(model.regressor(np.zeros(model.nv), np.zeros(model.nv), q,
                                             xi))[:, block]
        for name, column in zip(names, columns.T):
            if np.any(column != 0.0):
                owner.setdefault(name, j)
    return owner


def reverse_ratios(fdi_model: AsymmetricActuators, nominal, owner=None) -> np.ndarray:
    """Per input, the least-squares ratio r_j of the reverse to the forward nominal
    coefficients of that input's actuator parameters (rev ~ r_j fwd). `owner`: the base
    model's `input_of_actuator_parameters` (None: found here)."""
    base = fdi_model.base
    owner = input_of_actuator_parameters(base) if owner is None else owner
    index = fdi_model.index
    num, den = np.zeros(base.nu), np.zeros(base.nu)
    for name, j in owner.items():
        fwd, rev = nominal[index[name]], nominal[index[fdi_model.reverse_names[name]]]
        num[j] += fwd * rev
        den[j] += fwd * fwd
    if np.any(den == 0.0):
        missing = [base.xi_labels[j] for j in np.flatnonzero(den == 0.0)]
        raise TwinError(f"the nominal has no forward coefficient of input(s) "
                        f"{', '.join(missing)}: no reverse-thrust ratio for them")
    return num / den


def identified_twin(scenario):
    """The scenario's identified twin (module docstring); TwinError when the scenario
    has no identified nominal to make it of."""
    if not scenario.nominal or scenario.isolation.nominal != "given":
        raise TwinError("the twin is the identified healthy model: the scenario needs "
                        "its nominal: (calibrate --logs writes it) and isolation.nominal: "
                        "given")
    fdi_model = scenario.vehicle()
    plant_model = scenario.plant_model()
    nominal = scenario.theta_nominal()
    lag = list(scenario.actuator.time_constant)
    if isinstance(fdi_model, AsymmetricActuators):
        forward = nominal[:plant_model.num_parameters]
        owner = input_of_actuator_parameters(plant_model)
        ratios = [float(r) for r in reverse_ratios(fdi_model, nominal, owner)]
        twin_nominal = fdi_model.with_reverse(forward)
        for name, j in owner.items():
            twin_nominal[fdi_model.index[fdi_model.reverse_names[name]]] *= ratios[j]
    else:
        forward, ratios, twin_nominal = nominal, [], nominal
    plant = dataclasses.replace(scenario.plant, thruster_time_constant=lag,
                                reverse_thrust_ratio=ratios, input_limit=[],
                                unmodelled_drag=[])
    return dataclasses.replace(
        scenario,
        name=f"{scenario.name or 'scenario'} (identified twin)",
        true_parameters=dict(zip(plant_model.parameter_names, map(float, forward))),
        nominal=dict(zip(fdi_model.parameter_names, map(float, twin_nominal))),
        plant=plant)


def no_tighter_than(fragment, isolation):
    """The isolation `fragment` ({settle_time, rel_tols, zero_floors}, e.g. from the
    twin's runs) with each tolerance raised to the `isolation` section's (the healthy
    logs') where that is larger; and the names whose tolerance came from `isolation`."""
    merged, kept = dict(fragment), []
    for key in ("rel_tols", "zero_floors"):
        ours, theirs = fragment.get(key, {}), getattr(isolation, key)
        table = {}
        for name in list(ours) + [n for n in theirs if n not in ours]:
            value = max(ours.get(name, 0.0), theirs.get(name, 0.0))
            if value > ours.get(name, 0.0):
                kept.append(name)
            table[name] = value
        merged[key] = table
    return merged, kept


__all__ = ["TwinError", "identified_twin", "input_of_actuator_parameters",
           "no_tighter_than", "reverse_ratios"]
