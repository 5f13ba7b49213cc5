"""Run a scenario: simulate the FDI diagram and write what it found."""

import shutil
import subprocess
import sys
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..systems.diagram import FdiDiagram, build_fdi_diagram, make_simulator
from .logstore import LogStore, write_npz
from .output import json_text, staged_folder
from ..config.scenario import Scenario, scenario_to_yaml
from .summary import summarize

#: Failures of a run that are the model's, not the program's: reported, logs kept.
#: ArithmeticError covers EstimatorDiverged and SingularMassMatrix; RuntimeError is how
#: Drake's integrators report a blow-up (step size below the minimum).
SIMULATION_FAILURES = (ArithmeticError, RuntimeError)


@dataclass
class RunResult:
    scenario: Scenario
    fdi: FdiDiagram
    logs: LogStore      # signal -> (times, values), on disk
    summary: dict
    error: str | None   # why the run stopped early, or None
    integrator_stats: dict  # steps taken and derivative evaluations


class Progress:
    """A tqdm progress bar on a stream (default stderr) over the simulated time, with the
    simulated seconds per wall second; call it with the time reached, `close()` at the end."""

    def __init__(self, duration, stream=None):
        from tqdm import tqdm

        self.duration = duration
        self._bar = tqdm(total=duration, file=stream if stream is not None else sys.stderr,
                         unit="sim s", unit_scale=False, dynamic_ncols=True,
                         bar_format="{l_bar}{bar}| {n:.0f}/{total:.0f} s [{elapsed}<{remaining}, "
                                    "{rate_fmt}]")

    def __call__(self, t):
        self._bar.update(t - self._bar.n)
        if t >= self.duration:
            self.close()

    def close(self):
        self._bar.close()


def simulate(scenario: Scenario, progress=None, chunk=None, stream_logs=True,
             log_directory=None, fdi=None) -> RunResult:
    """Simulate the scenario to its duration, or until the model diverges.

    `progress(t)` is called after each chunk of simulated time. A run whose estimate
    diverges (non-finite state, singular mass matrix) stops with `error` set; its logs
    hold what was recorded up to then. The logs are a `LogStore` (temporary files in
    `log_directory`): with `stream_logs` the sinks are emptied into it after every
    chunk, so memory does not grow with the run's length; without, once at the end.
    `fdi` is the diagram to run (default: the scenario's `build_fdi_diagram`;
    ``fdi-drake analyze`` passes a `build_replay_diagram` of a recorded log).
    ``detection.arm_time: auto`` is chosen first on a fault-free pilot run
    (``arm_pilot.resolve_arm_time``; the summary's ``arm_time_auto`` says how).
    """
    arm_basis = None
    if fdi is None:
        from .arm_pilot import resolve_arm_time
        scenario, arm_basis = resolve_arm_time(scenario)
    compile_time = scenario.vehicle().warm_up()  # numba: compiled once, cached on disk
    fdi = build_fdi_diagram(scenario) if fdi is None else fdi
    simulator = make_simulator(fdi, scenario)
    logs = LogStore.for_loggers(fdi.loggers, log_directory)
    chunk = chunk or max(scenario.duration / 100.0, scenario.log_period)
    error = None
    try:
        start = time.perf_counter()
        simulator.Initialize()
        t = 0.0
        while t < scenario.duration and error is None:
            t = min(t + chunk, scenario.duration)
            try:
                simulator.AdvanceTo(t)
            except SIMULATION_FAILURES as e:
                now = simulator.get_context().get_time()
                first_sentence = str(e).strip().split(". ")[0].splitlines()[0].rstrip(".")
                error = f"simulation stopped at t = {now:.6g} s: {first_sentence}"
            if stream_logs:
                logs.drain(fdi.loggers, simulator.get_context())
            if progress is not None and error is None:
                progress(t)
        wall = time.perf_counter() - start
        logs.drain(fdi.loggers, simulator.get_context())
        summary = summarize(scenario, logs, wall, error)
        if arm_basis is not None:
            summary["arm_time_auto"] = arm_basis
    except BaseException:  # KeyboardInterrupt too: the temporary files go now
        logs.close()
        raise
    integrator = simulator.get_integrator()
    stats = {"steps": integrator.get_num_steps_taken(),
             "derivative_evaluations": integrator.get_num_derivative_evaluations()}
    stats["kernel_warm_up_s"] = compile_time
    return RunResult(scenario, fdi, logs, summary, error, stats)


def simulate_estimates(scenario: Scenario):
    """Simulate `scenario` for what its estimator found against the truth (a tuning's or
    a search's run): (times, theta_hat, truth_times, truth as the estimator's model
    writes it, the stop message or None), in memory; the logs' files are removed."""
    result = simulate(scenario)
    try:
        times, theta_hat = (np.array(x) for x in result.logs["theta_hat"])
        truth_times, theta_pa = (np.array(x) for x in result.logs["theta_pa"])
    finally:
        result.logs.close()
    return (times, theta_hat, truth_times, scenario.vehicle().from_plant_parameters(theta_pa),
            result.error)


def graphviz_source(diagram) -> str:
    """The diagram's Graphviz source with its edges in sorted order: Drake lists them in
    an order that changes from one process to the next, which would make every
    re-render of a committed diagram a diff."""
    lines = diagram.GetGraphvizString(max_depth=1).split("\n")
    edges = [i for i, line in enumerate(lines) if " -> " in line]
    for i, line in zip(edges, sorted(lines[i] for i in edges)):
        lines[i] = line
    return "\n".join(lines)


def render_diagram(diagram, out_dir: Path, stem="diagram"):
    """Write the diagram as Graphviz source, and as SVG where Graphviz's dot exists."""
    dot_source = graphviz_source(diagram)
    (out_dir / f"{stem}.dot").write_text(dot_source)
    dot = shutil.which("dot")
    if dot is None:
        return False
    svg = subprocess.run([dot, "-Tsvg"], input=dot_source.encode(), capture_output=True,
                         check=True).stdout
    (out_dir / f"{stem}.svg").write_bytes(svg)
    return True


def write_outputs(result: RunResult, out_dir) -> Path:
    """Write summary.json, logs.npz, the figures, the diagram and the resolved scenario.

    Everything is written into a fresh folder beside `out_dir` and moved into place at
    the end, so an interrupted write leaves no half-written output.
    """
    from .figures import save_figures  # matplotlib only when writing

    with staged_folder(out_dir) as folder:
        (folder / "summary.json").write_text(json_text(result.summary))
        (folder / "scenario.yaml").write_text(scenario_to_yaml(result.scenario))
        write_npz(folder / "logs.npz", result.logs)
        save_figures(result.scenario, result.logs, folder)
        render_diagram(result.fdi.diagram, folder)
    return Path(out_dir)
