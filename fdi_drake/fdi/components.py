"""What changed, by component: an isolator's fault set read as the vehicle's parts.

QS-FI names parameters. A user asks which part of the vehicle changed: a thruster, the
mass, the drag. A model lists its components (``VehicleModel.components``: a name and
the parameters it moves, e.g. "t5" = column 5 of A, "drag" = the linear and quadratic
drag coefficients), and a parameter-level result maps onto them: a component is named
when at least one of its parameters is.

The same quotient-space reading holds at this coarser level. A set of components
explains the estimate when the parameters outside it are within tolerance, and the
smallest such set is the union of the named parameters' components, since the
per-parameter test flags exactly the parameters outside tolerance. So the component
report answers "what changed" even when the parameter report misses some of a part's
parameters that lie within their resolution (a payload's +20 % on a poorly excited
inertia), and it is steadier: a parameter at its tolerance that flickers in and out of
the set does not change the component set while another parameter of the same part is
named.

Persistence (``isolation_report.persistent``) is applied to the component results on
their own: a component set is reported once ``persistence`` evaluations in a row give it.

A thruster can be asked for more evidence than one parameter
(``isolation.thruster_min_parameters``, `least_parameters`). A thruster that loses a
blade, fouls or is knocked askew changes its whole column of the actuator matrix (every
force it makes, forward and reverse), so one of its coefficients out of tolerance while
the others are not is no thruster fault: it is that coefficient's estimation error (on
the BlueROV2 after a payload, one entry such as a12 crossing its tolerance for a few
hundred seconds while NS-AID re-converges: docs/plant-mismatch.md). Such a thruster is
not named; the other named components are, and a report left with none is undecided.
Any component can be given its own count (``isolation.component_min_parameters``): a
hull's drag changes with its shape or what it carries, in more than one coefficient at
once, while one drag coefficient alone out of tolerance is more often another part's
fault taken up by it during re-convergence (on the BlueROV2 after a thruster fault, dq4
for several hundred seconds while a45 re-converges: docs/plant-mismatch.md).

A parameter that healthy data cannot pin can be kept from naming its part at all
(``isolation.naming_max_tolerance``): one whose calibrated tolerance is wider than that
wanders by so much on healthy data that its crossing the tolerance after a fault is more
often the re-convergence of an unpinned direction, taking up another part's change, than
its own part's fault (on the REMUS 100, the heave equation's lift coefficients taking up
a flooding's weight: docs/studies/remus100.md). It is still in the parameter report.
"""

from __future__ import annotations

import numpy as np

from .isolation import UNEXPLAINED, IsolationResult, no_fault, undecided, unexplained


def membership(components, index) -> np.ndarray:
    """The component of each parameter (int array over the model's parameters; -1 for a
    parameter in no component). `components`: (name, parameter names) pairs;
    `index`: the model's name -> position. A parameter may be in one component only."""
    member = np.full(len(index), -1, dtype=np.int64)
    names = [name for name, _ in components]
    for c, (name, parameters) in enumerate(components):
        if names.count(name) > 1:
            raise ValueError(f"component {name!r} is listed twice")
        if not parameters:
            raise ValueError(f"component {name!r} has no parameters")
        for parameter in parameters:
            if parameter not in index:
                raise ValueError(f"component {name!r} names {parameter!r}, which is not "
                                 "a parameter of the model")
            if member[index[parameter]] >= 0:
                raise ValueError(f"parameter {parameter!r} is in two components")
            member[index[parameter]] = c
    return member


def least_parameters(component_names, input_labels, thruster_min_parameters,
                     by_name=None) -> np.ndarray:
    """How many flagged parameters name each component (int array over the components):
    `thruster_min_parameters` for a thruster (a component named as one of the model's
    `input_labels`), 1 for any other, unless `by_name` (component name -> count) says
    otherwise (module docstring)."""
    n, by_name = int(thruster_min_parameters), dict(by_name or {})
    return np.array([int(by_name.get(name, n if name in input_labels else 1))
                     for name in component_names], dtype=np.int64)


def naming_parameters(parameter_names, rel_tols, max_tolerance) -> np.ndarray | None:
    """Which parameters may name their component (bool array over `parameter_names`), or
    None when all may: with `max_tolerance` > 0, not those whose calibrated tolerance
    (`rel_tols`: name -> tolerance) exceeds it (module docstring, ``isolation.
    naming_max_tolerance``)."""
    if not max_tolerance > 0.0:
        return None
    return np.array([not rel_tols.get(name, 0.0) > max_tolerance for name in parameter_names])


def component_result(result: IsolationResult, member: np.ndarray,
                     count: int, least: np.ndarray | None = None,
                     naming: np.ndarray | None = None) -> IsolationResult:
    """`result` (over parameters) as a result over `count` components: undecided,
    unexplained and "no fault" as they are; a fault names the components of its
    flagged parameters (k = how many). A fault that flags no parameter (QS-FI: several
    k-sets pass and no parameter is in all of them) names no part either: undecided. A
    flagged parameter in no component makes the result unexplained: no component
    accounts for it. With `least` (`least_parameters`), a component is named only when
    at least that many of its parameters are flagged; a fault left naming none is
    undecided. With `naming` (`naming_parameters`), only the flagged parameters it allows
    name their components; a fault left naming none is undecided."""
    if result.k is None:
        return undecided(count)
    if result.k == UNEXPLAINED:
        return unexplained(count)
    if result.k == 0:
        return no_fault(count)
    faulty = result.faulty
    if naming is not None:
        faulty = faulty[naming[faulty]]
    if faulty.size == 0:
        return undecided(count)
    parts = member[faulty]
    if (parts < 0).any():
        return unexplained(count)
    named = np.bincount(parts, minlength=count) >= (1 if least is None else least)
    if not named.any():  # only with `least`: every flagged parameter has its part
        return undecided(count)
    k = int(named.sum())
    return IsolationResult(np.where(named, k, 0), k)


def component_names(result: IsolationResult, names) -> list[str]:
    """The names of the components `result` (over components) names."""
    return [names[c] for c in result.faulty]


def changed_components(changed_parameters, components) -> frozenset:
    """The components that a set of changed parameter names touches."""
    changed = set(changed_parameters)
    return frozenset(name for name, parameters in components if changed & set(parameters))
