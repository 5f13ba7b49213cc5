"""An isolability campaign's cases and the checks of its settings: `campaign_cases`
makes one :class:`Case` per parameter and factor (or offset), `case_scenario` the
scenario that simulates it; `check_parameters`, `check_factors`, `check_offsets`,
`check_fault_time`, `check_methods` and `check_workers` raise :class:`CampaignError`,
one line naming the setting. The campaign itself is ``fdi_drake.app.campaign``.
"""

import dataclasses
import difflib
import math
import os
from dataclasses import dataclass

import numpy as np

from ..config.scenario import Fault, Scenario, parameter_hint
from ..fdi import isolation
from ..fdi.isolation_report import GATED

DEFAULT_FACTORS: tuple[float, ...] = (0.7, 1.3)
DEFAULT_FAULT_TIME = 1200.0  # s

_ROUND = 6  # decimals kept for times (s): 100.10000000000001 - 100 -> 0.1


class CampaignError(ValueError):
    """A bad campaign setting. ``str()`` is one line, ``"<setting>: <problem>"``; the
    setting (``parameters``, ``factors``, ``fault_time``, ``methods``, ``workers``) is
    also kept as ``setting``."""

    def __init__(self, setting, problem):
        self.setting, self.problem = setting, problem
        super().__init__(" ".join(f"{setting}: {problem}".split()))


@dataclass(frozen=True)
class Case:
    """One campaign case: `parameter` multiplied by `factor` at `fault_time`, or (factor
    None) `offset` added to it, `offset_units` (D) times its natural scale."""

    parameter: str
    factor: float | None
    fault_time: float
    offset: float | None = None
    offset_units: float | None = None

    @property
    def label(self):
        if self.factor is not None:
            return f"{self.parameter} x{self.factor:g}"
        return f"{self.parameter} {self.offset:+.3g} ({self.offset_units:+g} scale)"


# --------------------------------------------------------------------------- settings


def _suggestion(word, choices):
    close = difflib.get_close_matches(str(word), list(choices), n=3, cutoff=0.6)
    return f" (did you mean {' or '.join(repr(c) for c in close)}?)" if close else ""


def _number(value, setting):
    if isinstance(value, bool):
        raise CampaignError(setting, f"expected a number, got {value!r}")
    try:
        return float(value)
    except (TypeError, ValueError):
        raise CampaignError(setting, f"expected a number, got {value!r}") from None


def _unique(values):
    return tuple(dict.fromkeys(values))


def default_parameters(scenario: Scenario) -> tuple[str, ...]:
    """The parameters whose nominal value is non-zero (21 of 34 for the paper)."""
    nominal = scenario.theta_nominal()
    names = scenario.vehicle().parameter_names
    return tuple(name for name, value in zip(names, nominal) if value != 0.0)


def check_parameters(scenario: Scenario, names, allow_zero=False) -> tuple[str, ...]:
    """Known parameter names, deduplicated in order. A parameter whose true value is 0 is
    refused unless `allow_zero` (the campaign has offsets): scaling it changes nothing, so
    there would be no fault to isolate."""
    names = [names] if isinstance(names, str) else list(names)
    if not names:
        raise CampaignError("parameters", "no parameters given")
    theta, model = scenario.theta_true(), scenario.vehicle()
    for name in names:
        if name not in model.index:
            raise CampaignError("parameters", f"unknown parameter {name!r}"
                                + (_suggestion(name, model.parameter_names)
                                   or f" ({parameter_hint(model)})"))
        if theta[model.index[name]] == 0.0 and not allow_zero:
            raise CampaignError("parameters", f"{name} is 0 in the plant, so scaling it is "
                                              "no fault (offsets can move it)")
    return _unique(names)


def check_factors(factors) -> tuple[float, ...]:
    """Finite factors > 0 and != 1 (1 is no fault), deduplicated in order."""
    factors = [_number(f, "factors") for f in ([factors] if np.isscalar(factors) else factors)]
    if not factors:
        raise CampaignError("factors", "no factors given")
    for f in factors:
        if not math.isfinite(f) or f <= 0.0:
            raise CampaignError("factors", f"{f:g} is not a valid factor (must be finite "
                                           "and > 0)")
        if f == 1.0:
            raise CampaignError("factors", "1 is not a fault (the parameter is unchanged)")
    return _unique(factors)


def check_offsets(offsets) -> tuple[float, ...]:
    """Finite non-zero offsets D (in natural-scale units, either sign), deduplicated in
    order; None or empty: no offsets."""
    if offsets is None:
        return ()
    offsets = [_number(d, "offsets") for d in ([offsets] if np.isscalar(offsets) else offsets)]
    for d in offsets:
        if not math.isfinite(d):
            raise CampaignError("offsets", f"{d:g} is not a valid offset (must be finite)")
        if d == 0.0:
            raise CampaignError("offsets", "0 is not a fault (the parameter is unchanged)")
    return _unique(offsets)


def check_fault_time(scenario: Scenario, fault_time) -> float:
    """A fault time in [0, duration)."""
    t = _number(fault_time, "fault_time")
    if not math.isfinite(t) or t < 0.0:
        raise CampaignError("fault_time", f"must be finite and >= 0, got {t:g}")
    if t >= scenario.duration:
        raise CampaignError("fault_time", f"{t:g} s is not before the end of the scenario "
                                          f"(duration {scenario.duration:g} s)")
    return t


def check_methods(methods) -> tuple[str, ...]:
    """Method labels (``isolation.METHODS``, each optionally with ``+gate``), deduplicated
    in order."""
    methods = [methods] if isinstance(methods, str) else list(methods)
    if not methods:
        raise CampaignError("methods", "no methods given")
    for m in methods:
        method, gated, rest = m.partition(GATED)
        if method not in isolation.METHODS or rest:
            hint = _suggestion(method, isolation.METHODS)
            raise CampaignError("methods", f"unknown method {m!r}{hint} (one of "
                                           f"{', '.join(isolation.METHODS)}, each optionally "
                                           f"with {GATED})")
    return _unique(methods)


def check_workers(workers) -> int:
    """An integer >= 1; None means os.cpu_count()."""
    if workers is None:
        return os.cpu_count() or 1
    if isinstance(workers, bool) or not isinstance(workers, (int, np.integer)):
        try:
            as_int = int(str(workers))
        except ValueError:
            raise CampaignError("workers", f"expected an integer, got {workers!r}") from None
        workers = as_int
    if workers < 1:
        raise CampaignError("workers", f"must be >= 1, got {workers}")
    return int(workers)


def campaign_cases(scenario: Scenario, parameters=None, factors=DEFAULT_FACTORS,
                   fault_time=DEFAULT_FAULT_TIME, offsets=None) -> list[Case]:
    """The cases, parameter-major: for each parameter (default: `default_parameters`, or
    every parameter when there are `offsets`), each factor if its plant value is non-zero,
    else each offset D (the parameter + D x its `VehicleModel.natural_scales` entry). Raises
    CampaignError on a bad setting."""
    if scenario.actuator.asymmetric:  # its cases would fault the FDI's reverse copies alone
        raise CampaignError("scenario", "isolability campaigns of a scenario with "
                                        "actuator.asymmetric are not supported yet")
    offsets = check_offsets(offsets)
    model = scenario.vehicle()
    if parameters is not None:
        names = check_parameters(scenario, parameters, allow_zero=bool(offsets))
    else:
        names = model.parameter_names if offsets else default_parameters(scenario)
    factors = check_factors(factors)
    t = check_fault_time(scenario, fault_time)
    theta = scenario.theta_true()
    scales = model.natural_scales(theta)
    cases = []
    for name in names:
        i = model.index[name]
        if theta[i] != 0.0:
            cases += [Case(name, f, t) for f in factors]
            continue
        if not math.isfinite(scales[i]):
            raise CampaignError("offsets", f"{name}: no non-zero parameter in its block to "
                                           "size an offset from")
        cases += [Case(name, None, t, offset=round(d * float(scales[i]), _ROUND),
                       offset_units=d) for d in offsets]
    return cases


def case_scenario(scenario: Scenario, case: Case) -> Scenario:
    """The scenario with its faults replaced by the case's single abrupt fault."""
    if case.factor is None:
        fault = Fault(time=float(case.fault_time), offset={case.parameter: float(case.offset)})
    else:
        fault = Fault(time=float(case.fault_time), scale={case.parameter: float(case.factor)})
    name = f"{scenario.name or 'scenario'}: {case.label} at {case.fault_time:g} s"
    return dataclasses.replace(scenario, faults=[fault], name=name)
