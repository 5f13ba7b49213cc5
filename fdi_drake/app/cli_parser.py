"""The command line's argument parser: every subcommand, its options and its handler
(docs/cli.md is made from it)."""

import argparse

from .cli_calibrate_isolation import cmd_calibrate_isolation
from .cli_calibration import (DEFAULT_CALIBRATION_HOURS, cmd_calibrate, cmd_explore_gains,
                              cmd_identify_lag, cmd_tune_baseline)
from .cli_campaigns import cmd_isolability, cmd_montecarlo, cmd_sweep
from .cli_commands import (cmd_analyze, cmd_convergence, cmd_diagram, cmd_explain,
                           cmd_export, cmd_merge, cmd_models, cmd_run)
from .cli_common import _add_engine_arguments
from .convergence_report import REFERENCES


def _version():
    """The installed package's version (its metadata: pyproject.toml's `version`)."""
    from importlib.metadata import PackageNotFoundError, version
    try:
        return version("fdi-drake")
    except PackageNotFoundError:  # run from a source tree that was never installed
        return "(not installed: version unknown)"


def make_parser():
    from .mismatch_sweep import DEFAULT_VALUES as sweep_defaults
    from ..fdi.other_fault_calibration import DEFAULT_SETTLE_TIMES as settle_time_defaults
    from . import gain_exploration as explore_defaults

    parser = argparse.ArgumentParser(
        prog="fdi-drake",
        description="Model-based fault detection and isolation (NS-AID, MB-FD, QS-FI) "
                    "on Drake diagrams.")
    parser.add_argument("--version", action="version", version=f"%(prog)s {_version()}")
    sub = parser.add_subparsers(dest="command", required=True)
    run = sub.add_parser("run", help="simulate a scenario and write its results")
    run.add_argument("scenario", help="scenario YAML file")
    run.add_argument("--out", required=True, help="output folder")
    run.add_argument("--quiet", action="store_true", help="no progress on stderr")
    run.add_argument("--seed", metavar="N",
                     help="seed of the sensor noise and the current (sensors.seed and "
                          "current.seed; default: the scenario's): a trial run")
    run.add_argument("--without-faults", action="store_true",
                     help="remove the scenario's faults: a healthy trial log for "
                          "calibrate --logs")
    run.set_defaults(func=cmd_run)
    analyze = sub.add_parser("analyze", help="FDI on a recorded log of q, v and commands "
                                             "(CSV or a run's logs.npz)")
    analyze.add_argument("log", help="CSV with a header t, q_*, v_*, xi_* (the model's "
                                     "labels), or a run's logs.npz")
    analyze.add_argument("--scenario", required=True,
                         help="scenario YAML: the model, estimator, detection and isolation "
                              "settings and nominal parameters")
    analyze.add_argument("--out", required=True, help="output folder")
    analyze.add_argument("--quiet", action="store_true", help="no progress on stderr")
    analyze.set_defaults(func=cmd_analyze)
    export = sub.add_parser("export", help="a run's logs.npz as a CSV log for analyze")
    export.add_argument("log", help="a run's logs.npz")
    export.add_argument("--scenario", required=True, help="the scenario of the run (its model)")
    export.add_argument("--out", required=True, help="CSV file to write")
    export.set_defaults(func=cmd_export)
    merge = sub.add_parser("merge", help="a scenario with calibration fragments pasted in "
                                         "(calibrate's, identify-lag's), as a scenario file")
    merge.add_argument("scenario", help="scenario YAML file")
    merge.add_argument("fragments", nargs="+", metavar="FRAGMENT",
                       help="fragment YAML files (calibration.yaml, lag.yaml), in order: "
                            "a later one wins")
    merge.add_argument("--out", required=True, help="the merged scenario file to write")
    merge.set_defaults(func=cmd_merge)
    diagram = sub.add_parser("diagram", help="render the FDI diagram (Graphviz source and SVG)")
    diagram.add_argument("scenario", nargs="?", help="scenario YAML (default: the paper's)")
    diagram.add_argument("--out", required=True, help="output folder")
    diagram.add_argument("--name", help="file stem (default: the scenario's name, else its "
                                        "file's stem)")
    diagram.set_defaults(func=cmd_diagram)
    explain = sub.add_parser("explain", help="why a run's isolator reports are undecided: "
                                             "its evaluations per time bin by cause")
    explain.add_argument("run", metavar="RUN_DIR",
                         help="a run's --out folder (logs.npz, scenario.yaml)")
    explain.add_argument("--bin", default="1000", metavar="S",
                         help="bin width, s (default 1000)")
    explain.add_argument("--from", dest="start", default="0", metavar="S",
                         help="first time counted, s (default 0)")
    explain.add_argument("--json", action="store_true",
                         help="print the counts as JSON instead of the table")
    explain.set_defaults(func=cmd_explain)
    conv = sub.add_parser("convergence", help="how a run's estimate converged: its error "
                                              "up to scale over time and per block, after "
                                              "each fault, and the motion's range")
    conv.add_argument("run", metavar="RUN_DIR",
                      help="a run's --out folder (logs.npz, scenario.yaml)")
    conv.add_argument("--against", choices=REFERENCES, default="truth",
                      help="the reference: the plant's parameters (a simulated run, the "
                           "default) or the FDI's nominal (a recorded log's run)")
    conv.add_argument("--latch", metavar="T",
                      help="also the largest deviations before the first fault from the "
                           "estimate at T s (what isolation.nominal: latched compares with)")
    conv.add_argument("--json", action="store_true", help="print the report as JSON")
    conv.set_defaults(func=cmd_convergence)
    lag = sub.add_parser("identify-lag", help="the thrusters' lag from healthy logs: the "
                                              "candidate under which NS-AID's velocity "
                                              "error is least")
    lag.add_argument("scenario", help="the vehicle's scenario (its model and actuator:)")
    lag.add_argument("--logs", nargs="+", required=True, metavar="LOG",
                     help="healthy logs (CSV or a run's logs.npz), each reaching "
                          "detection.arm_time")
    lag.add_argument("--lags", nargs="+", required=True, metavar="S",
                     help="candidate lags, s, increasing (at least 3; the least error must "
                          "not be at an end)")
    lag.add_argument("--fragment", metavar="FILE",
                     help="also write the scenario fragment `actuator: {time_constant: "
                          "[LAG]}` to FILE (its folder must exist)")
    lag.add_argument("--quiet", action="store_true", help="no progress on stderr")
    lag.set_defaults(func=cmd_identify_lag)
    models = sub.add_parser("models", help="the models a scenario can name: built-in, "
                                           "from installed packages, or package.module:NAME")
    models.add_argument("names", nargs="*", metavar="MODEL",
                        help="models to check and describe (default: every installed one)")
    models.set_defaults(func=cmd_models)
    iso = sub.add_parser("isolability",
                         help="campaign: which single-parameter faults each method isolates")
    iso.add_argument("scenario", help="scenario YAML file (its faults are replaced)")
    iso.add_argument("--out", required=True, help="output folder")
    iso.add_argument("--factors", nargs="+", default=["0.7", "1.3"], metavar="F",
                     help="fault factors: the parameter is multiplied by each (default: 0.7 1.3)")
    iso.add_argument("--fault-time", default="1200", metavar="T",
                     help="time of the fault, s (default: 1200)")
    iso.add_argument("--offsets", nargs="+", metavar="D",
                     help="offsets for the parameters that are 0 in the plant (which a factor "
                          "cannot move): each gets D x its natural scale (the size of its "
                          "block's non-zero entries, see VehicleModel.natural_scales) added, per D; "
                          "with offsets the default parameters are all of them")
    iso.add_argument("--parameters", nargs="+", metavar="NAME",
                     help="parameters to fault (default: every one with a non-zero nominal, "
                          "or every one with --offsets)")
    iso.add_argument("--methods", nargs="+", default=["exhaustive", "relative+gate"],
                     metavar="METHOD", help="isolation methods to compare: exhaustive, fast, "
                                            "relative, each optionally with +gate (the "
                                            "settling gate on); default: exhaustive "
                                            "relative+gate")
    _add_engine_arguments(iso)
    iso.set_defaults(func=cmd_isolability)
    mc = sub.add_parser("montecarlo", help="Monte Carlo evaluation: detection and isolation "
                                           "metrics over seeds, estimators, noise, currents")
    mc.add_argument("scenario", help="scenario YAML file")
    mc.add_argument("--out", required=True, help="output folder")
    mc.add_argument("--seeds", default="20", metavar="N",
                    help="evaluation seeds 1..N for the sensor noise and current (default 20)")
    mc.add_argument("--estimators", nargs="+", metavar="NAME",
                    help="estimators: nsaid, rls, ekf (default: all three)")
    mc.add_argument("--methods", nargs="+", default=list(("relative+gate", "exhaustive")),
                    metavar="METHOD", help="isolation methods, as for isolability (default: "
                                           "relative+gate exhaustive)")
    mc.add_argument("--noise-levels", nargs="+", metavar="F",
                    help="factors on the scenario's sensors.noise_std (0: exact; default: "
                         "the scenario's noise)")
    mc.add_argument("--current-speeds", nargs="+", metavar="U",
                    help="current velocities [U, 0] in m/s (default: the scenario's current)")
    mc.add_argument("--fault-cases", metavar="FILE",
                    help="YAML list of {name, faults, duration} cases replacing the "
                         "scenario's faults (duration optional, s)")
    mc.add_argument("--fault-free", action="store_true",
                    help="also run every configuration without faults (false alarms)")
    mc.add_argument("--fault-free-duration", metavar="S",
                    help="with --fault-free: those runs last S s (default: the scenario's "
                         "duration), for more armed fault-free hours")
    mc.add_argument("--detection-window", default="60", metavar="S",
                    help="a fault not detected within S s counts as missed (default 60)")
    _add_engine_arguments(mc)
    mc.set_defaults(func=cmd_montecarlo)
    cal = sub.add_parser("calibrate", help="detection thresholds for a false-alarm rate "
                                           "and isolation tolerances, from fault-free runs "
                                           "at the scenario's noise or recorded healthy logs")
    cal.add_argument("scenario", help="scenario YAML file (its faults are removed)")
    cal.add_argument("--out", required=True, help="output folder (calibration.yaml, .json)")
    cal.add_argument("--hours", metavar="H",
                     help=f"armed fault-free hours to simulate (default: "
                          f"{DEFAULT_CALIBRATION_HOURS}; not with --logs)")
    cal.add_argument("--logs", nargs="*", metavar="LOG",
                     help="calibrate on these recorded healthy logs instead of simulating "
                          "(CSV or logs.npz, as analyze reads them)")
    cal.add_argument("--nominal", metavar="SOURCE",
                     help="with --logs: identified (default: the logs' healthy model, "
                          "written as nominal:) or given (the scenario's)")
    cal.add_argument("--arm-time", metavar="SOURCE",
                     help="with --logs: given (default: the scenario's detection.arm_time) "
                          "or auto (the earliest from which every log's statistics stay "
                          "within their settled values; written into the fragment)")
    cal.add_argument("--restarts", metavar="N",
                     help="with --logs: restart NS-AID on the first N logs, one component "
                          "displaced at a time, to calibrate isolation.settle_time and the "
                          "tolerances (default 0: the healthy replays only)")
    cal.add_argument("--false-alarms-per-hour", default="0.01", metavar="RATE",
                     help="target false-alarm rate (default: 0.01)")
    _add_engine_arguments(cal)
    cal.set_defaults(func=cmd_calibrate)
    ci = sub.add_parser("calibrate-isolation",
                        help="isolation tolerances and settle time from runs with other "
                             "faults than the scenario's (held-out choice of settle time)")
    ci.add_argument("scenario", help="scenario YAML file (relative method with the gate; "
                                     "its faults are never run)")
    ci.add_argument("--out", required=True,
                    help="output folder (calibration.yaml, isolation_tolerances.json)")
    ci.add_argument("--cases", metavar="FILE",
                    help="YAML list of {name, faults, duration} runs with other faults "
                         "(default: each thruster the scenario's faults leave unchanged at "
                         "half thrust; the fault-free run is always made); with --logs, "
                         "{name, faults}: a log's file name and its faults")
    ci.add_argument("--fault-time", metavar="T",
                    help="without --cases: the default cases' fault time, s (default: the "
                         "scenario's first fault's)")
    ci.add_argument("--settle-times", nargs="+", metavar="S",
                    help="settle-time candidates, s (default "
                         f"{settle_time_defaults[0]:g} {settle_time_defaults[1]:g} ... "
                         f"{settle_time_defaults[-1]:g})")
    ci.add_argument("--settle-time", metavar="S",
                    help="this settle time, s, instead of the held-out choice (the held-out "
                         "reports still made and written, for the record)")
    ci.add_argument("--judge", metavar="WHAT",
                    help="what makes a held-out report wrong: parameters (default: naming a "
                         "parameter that did not change) or components (a component, as "
                         "the scenario's naming rules read the reports)")
    ci.add_argument("--no-pooling", action="store_true",
                    help="a tolerance per parameter (default: symmetric thrusters' entries "
                         "share theirs)")
    ci.add_argument("--logs", nargs="+", metavar="LOG",
                    help="recorded logs instead of runs (CSV or logs.npz, as analyze reads "
                         "them): --cases names each faulted log by file name and gives its "
                         "faults, every other log is fault-free")
    ci.add_argument("--twin", action="store_true",
                    help="run the scenario's identified twin (its nominal as the plant, "
                         "the FDI's lag and reverse thrust; a calibration seed) instead of "
                         "its plant: for a real vehicle calibrated from its logs")
    _add_engine_arguments(ci)
    ci.set_defaults(func=cmd_calibrate_isolation)
    tb = sub.add_parser("tune-baseline",
                        help="a baseline estimator's setting (RLS forgetting factor, EKF "
                             "random walk q) scored on calibration runs with a fault the "
                             "scenario does not have")
    tb.add_argument("scenario", help="scenario YAML file (its faults are never run)")
    tb.add_argument("--estimator", required=True, metavar="NAME",
                    help="rls (tunes forgetting_factor) or ekf (process_noise_theta_relative "
                         "when the scenario sets it, else process_noise_theta)")
    tb.add_argument("--values", nargs="+", required=True, metavar="V",
                    help="the setting's candidate values")
    tb.add_argument("--seeds", nargs="+", required=True, metavar="S",
                    help="calibration seeds (1001 and up) for the sensor noise and current")
    tb.add_argument("--fault", metavar="COMPONENT",
                    help="the model's component at half (default: the first thruster the "
                         "scenario's faults leave unchanged)")
    tb.add_argument("--fault-time", metavar="T",
                    help="the fault's time, s (default: the scenario's first fault's)")
    tb.add_argument("--out", required=True, help="output folder (tuning.json, tuning.md)")
    _add_engine_arguments(tb)
    tb.set_defaults(func=cmd_tune_baseline)
    eg = sub.add_parser("explore-gains",
                        help="NS-AID's gains by a greedy search (log steps) on runs of the "
                             "scenario: the worst per-block error before each fault")
    eg.add_argument("scenario", help="scenario YAML file (run as written, with NS-AID)")
    eg.add_argument("--out", required=True, help="output folder (gains.json, search.md)")
    eg.add_argument("--gains", nargs="+", metavar="NAME",
                    help="the gains searched (default: all of the model's, alpha first)")
    eg.add_argument("--factors", nargs="+", metavar="F",
                    default=[f"{f:g}" for f in explore_defaults.DEFAULT_FACTORS],
                    help="the steps tried on each gain (default: 0.3 3)")
    eg.add_argument("--rounds", default=str(explore_defaults.DEFAULT_ROUNDS), metavar="N",
                    help="at most this many rounds over the gains (default 3; fewer when "
                         "a round improves nothing)")
    _add_engine_arguments(eg)
    eg.set_defaults(func=cmd_explore_gains)
    sw = sub.add_parser("sweep", help="model mismatch one at a time (plant lag, reverse "
                                      "thrust, current, noise), each row calibrated from "
                                      "its own healthy trial logs, then Monte Carlo")
    sw.add_argument("scenario", help="scenario YAML file (the base row)")
    sw.add_argument("--out", required=True, help="output folder (rows.json, sweep.md, "
                                                 "sweep.png; until they are written, "
                                                 "OUT/.sweep-tasks keeps each finished "
                                                 "run, and the same command run again "
                                                 "resumes from them)")
    for option, axis, what in (("--lags", "lag", "plant thruster lags, s"),
                               ("--reverse-ratios", "reverse_ratio",
                                "plant reverse thrust ratios"),
                               ("--current-speeds", "current_speed",
                                "current velocities [U, 0], m/s"),
                               ("--noise-levels", "noise_level",
                                "factors on the scenario's sensors.noise_std")):
        default = sweep_defaults[axis]
        sw.add_argument(option, nargs="*", default=[f"{x:g}" for x in default], metavar="X",
                        help=f"{what} (default: {' '.join(f'{x:g}' for x in default)}; "
                             "no values: leave the axis out)")
    sw.add_argument("--told-lag", default="both", metavar="WHICH",
                    help="rows with a plant lag: the FDI told it (yes), not (no) or both "
                         "variants (default both)")
    sw.add_argument("--calibration-seeds", default="4", metavar="K",
                    help="healthy trial runs per row, seeds 1001..1000+K (default 4)")
    sw.add_argument("--seeds", default="3", metavar="N",
                    help="evaluation seeds 1..N per row, with and without the faults "
                         "(default 3)")
    sw.add_argument("--false-alarms-per-hour", default="0.01", metavar="RATE",
                    help="calibration target (default: 0.01)")
    _add_engine_arguments(sw)
    sw.set_defaults(func=cmd_sweep)
    return parser
