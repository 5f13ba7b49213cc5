"""``detection.arm_time: auto``: the arm time from the estimator's convergence, measured
on a fault-free pilot run; the default of a model that gives no ``default_arm_time``.

Until NS-AID has converged its velocity error is larger than it will be for the rest of
the run, and an alarm then is the convergence's, not a fault's: the 4-DOF example
(``examples/rov4dof``), armed at the 3-DOF's 600 s, raised one at 604 s. The pilot is
the scenario without its faults, as long as the run, on the first calibration seed
(``calibration.calibration_seeds``: not the run's own noise and current, so the choice is
checked on a run it was not made on). The run arms at the earliest 100 s step from which
the pilot's detection statistics, restarted there as the detector restarts them, stay
within the scenario's thresholds over ``calibration.MARGIN`` (1.2) to the pilot's end
(``fdi.arming.quiet_from``): the convergence no longer shows against the thresholds the
run uses. When no step does, the thresholds themselves are below the settled noise and
arming later cannot help: the choice is then ``calibrate --logs --arm-time auto``'s rule
on the pilot (``fdi.arming.arm_time_from_logs``: the convergence no longer shows against
the settled part's own level), and the note says to calibrate the thresholds. With
``detection.nominal: latched`` the velocity error alone decides (the nominal is then the
estimate of the arm time itself, which the choice cannot yet know). The cost is one more
run of the scenario's length, paid once per command (a campaign resolves it before its
runs start).
"""

import dataclasses
import math
import time

from ..config.scenario import ARM_TIME_AUTO, Scenario
from ..fdi.arming import quiet_from
from ..fdi.detection import Statistic, replay_statistic
from .calibration import (MARGIN, CalibrationError, calibration_logs, calibration_scenario,
                          calibration_seeds)
from .log_calibration import (ARM_TIME_STEP, choose_arm_time, for_arm_time_choice,
                              settled_from)

__all__ = ["ArmTimeError", "arm_time_note", "choose_on_healthy_runs", "early_faults",
           "is_auto", "note_warns", "pilot_seed", "resolve_arm_time", "with_arm_time"]


class ArmTimeError(ValueError):
    """Why no arm time could be chosen from the pilot run (one line)."""


def is_auto(arm_time) -> bool:
    """Whether `arm_time` asks for the pilot (``"auto"``)."""
    return isinstance(arm_time, str) and arm_time == ARM_TIME_AUTO


def with_arm_time(scenario: Scenario, arm_time) -> Scenario:
    """`scenario` with ``detection.arm_time`` set to `arm_time`."""
    return dataclasses.replace(scenario, detection=dataclasses.replace(
        scenario.detection, arm_time=arm_time))


def pilot_seed() -> int:
    """The pilot run's seed for its noise and current: the first calibration run's."""
    return calibration_seeds(1)[0]


def choose_on_healthy_runs(scenario: Scenario, runs, latest):
    """(the arm time, what it rests on) for `scenario` (its thresholds, statistic and
    ``detection.nominal``) from healthy runs or log replays (``calibration_logs`` dicts:
    the pilot, or ``calibrate --logs``' first replays): the module docstring's rule,
    candidates every 100 s from 0 to before `latest` (s). With a latched detector the
    nominal error does not decide (``log_calibration.for_arm_time_choice``).
    CalibrationError when the settled-level rule finds nothing settled."""
    d = scenario.detection
    usable = for_arm_time_choice(scenario, [r for r in runs if not r.get("error")])
    statistic = dataclasses.replace(Statistic.from_settings(d, scenario.log_period),
                                    thresholds=(math.inf, math.inf))

    def statistic_of(run, arm_time):
        times = run["times"]
        return times, replay_statistic(statistic, times, run["dv"], run["dv_nominal"],
                                       arm_time)

    thresholds = (d.velocity_error_threshold, d.nominal_error_threshold)
    arm_time, tried = quiet_from(statistic_of, usable, thresholds, 0.0, latest,
                                 ARM_TIME_STEP, MARGIN)
    basis = {"rule": "below the thresholds", "margin": MARGIN,
             "thresholds": [float(x) for x in thresholds], "candidates": tried}
    if arm_time is None:
        settled = settled_from(usable)
        choice = choose_arm_time(with_arm_time(scenario, 0.0), usable, settled)
        arm_time = choice.arm_time
        basis.update(rule="settled level (the thresholds are below it)",
                     settled_from=float(settled),
                     settled_largest=[float(x) for x in choice.settled_largest])
    basis["arm_time"] = float(arm_time)
    return float(arm_time), basis


def resolve_arm_time(scenario: Scenario, progress=None):
    """(`scenario` with a number for its arm time, what the choice rests on or None).

    A number is kept (None). ``"auto"`` runs the pilot (`progress(t)` as ``run.simulate``
    takes it) and chooses on it (module docstring); the dict has the arm time, when the
    pilot's seed and wall time, the rule that chose (and for the settled-level one, where
    the settled part starts), and per 100 s candidate the largest statistic from it.
    ArmTimeError when the pilot stops early, its estimate does not settle, or the choice
    is not before the scenario's end."""
    if not is_auto(scenario.detection.arm_time):
        return scenario, None
    from .run import simulate  # Drake's systems: built here

    seed = pilot_seed()
    unarmed = with_arm_time(scenario, 0.0)  # the candidates start at 0 s
    start = time.perf_counter()
    result = simulate(calibration_scenario(unarmed, seed), progress=progress)
    try:
        pilot = {"seed": seed, **calibration_logs(result)}
    finally:
        result.logs.close()
    if pilot["error"]:
        raise ArmTimeError(f"the fault-free pilot run (seed {seed}) failed: {pilot['error']}")
    try:
        arm_time, basis = choose_on_healthy_runs(scenario, [pilot], scenario.duration)
    except CalibrationError as e:
        raise ArmTimeError(f"the fault-free pilot run (seed {seed}): {e.problem}") from None
    basis["pilot_seed"] = seed
    if arm_time >= scenario.duration:
        raise ArmTimeError(f"the fault-free pilot run arms at {arm_time:g} s, not before "
                           f"the run's end ({scenario.duration:g} s): give a longer duration "
                           f"or a number of seconds")
    basis["pilot_wall_time_s"] = round(time.perf_counter() - start, 2)
    return with_arm_time(scenario, float(arm_time)), basis


def early_faults(basis, scenario: Scenario) -> list[float]:
    """The times of the scenario's faults before the chosen arm time."""
    return [f.time for f in scenario.faults if f.time < basis["arm_time"]]


def note_warns(basis, scenario: Scenario) -> bool:
    """Whether `arm_time_note` warns: the thresholds below the settled statistics, or a
    fault before the arm time."""
    return "settled_from" in basis or bool(early_faults(basis, scenario))


def arm_time_note(basis, scenario: Scenario) -> str:
    """One line on the choice (for stderr): the arm time, what it rests on, and a
    warning when a fault comes before it or the thresholds are below the settled noise."""
    note = (f"detection.arm_time auto: {basis['arm_time']:g} s, from a fault-free pilot run "
            f"(seed {basis['pilot_seed']})")
    if "settled_from" in basis:
        note += (f": its statistics stay above the thresholds / {basis['margin']:g} to its "
                 f"end, so armed where they reach their settled level; calibrate the "
                 f"thresholds (fdi-drake calibrate), or run longer if they are still "
                 f"falling")
    else:
        note += f": its statistics stay within the thresholds / {basis['margin']:g} from then"
    early = early_faults(basis, scenario)
    if early:
        note += (f"; the fault at {min(early):g} s comes before it and is not detected "
                 f"until then")
    return note
