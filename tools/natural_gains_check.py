"""The table of docs/models.md, "Gains from the model's own scales": the built-in models
with their gains left out (``default_gains``, ``gain_weights`` and, for the 3-DOF, its
compiled laws, which bake in no weights), so that they get ``models.natural_gains``; one
noise-free run each of the studies' scenarios without their ``gains:``.

    python tools/natural_gains_check.py        (about 1 min)

Prints per run its detections, its last isolation report and the per-block errors
(``gain_search.block_errors``, after the best scale) just before the first fault; then
how much faster than nominal the BlueROV2 study's inputs make its most excited parameter
adapt (the natural weights measured under its default inputs over those measured under
the study's).
"""

import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(Path(__file__).resolve().parent))  # this module, as a model source

from fdi_drake.fdi.gain_search import block_errors, sample_before  # noqa: E402
from fdi_drake.models import get_model, natural_gain_weights  # noqa: E402
from fdi_drake.models.base import VehicleModel  # noqa: E402

_NATURAL = {name: VehicleModel.__dict__[name] for name in ("default_gains", "gain_weights")}
_REFERENCE_LAWS = {name: VehicleModel.__dict__[name] for name in (
    "nsaid_rates", "nsaid_state_rates", "nsaid_rates_water", "nsaid_state_rates_water",
    "observer_acceleration", "observer_acceleration_water", "compiled_kernels")}
UUV3DOF = type("Uuv3DofNatural", (type(get_model("uuv3dof")),),
               {**_NATURAL, **_REFERENCE_LAWS})()
BLUEROV2 = type("BlueROV2Natural", (type(get_model("bluerov2_heavy")),), dict(_NATURAL))()

#: (label, scenario file, model path, keep the scenario's inputs)
RUNS = (("paper 3-DOF", "paper_3dof.yaml", "natural_gains_check:UUV3DOF", True),
        ("BlueROV2, the model's default inputs", "bluerov2_heavy.yaml",
         "natural_gains_check:BLUEROV2", False),
        ("BlueROV2, the study's inputs", "bluerov2_heavy.yaml",
         "natural_gains_check:BLUEROV2", True))


def natural_scenario(path, model, keep_inputs):
    """The scenario of `path` for `model`, with the model's default gains (natural) and,
    unless `keep_inputs`, the model's default inputs."""
    from fdi_drake.config.scenario import load_scenario_text
    import yaml

    document = yaml.safe_load((ROOT / "scenarios" / path).read_text())
    document.pop("gains", None)
    if not keep_inputs:
        document.pop("inputs", None)
    document["model"] = model
    return load_scenario_text(yaml.safe_dump(document, sort_keys=False), path)


def main():
    from fdi_drake.app.run import simulate

    for label, path, model, keep_inputs in RUNS:
        scenario = natural_scenario(path, model, keep_inputs)
        result = simulate(scenario)
        with result.logs as logs:
            onsets = ", ".join(f"{d['signal']} {d['time']:.1f} s"
                               for d in result.summary["detections"]) or "none"
            last = result.summary["isolations"][-1] if result.summary["isolations"] else None
            first_fault = min([f.time for f in scenario.faults] or [scenario.duration])
            t_hat, theta_hat = logs["theta_hat"]
            t_true, theta_pa = logs["theta_pa"]
            vehicle = scenario.vehicle()
            before = block_errors(sample_before(t_hat, theta_hat, first_fault),
                                  vehicle.from_plant_parameters(
                                      sample_before(t_true, theta_pa, first_fault)),
                                  vehicle.blocks)
            scale = sample_before(t_hat, theta_hat, 100.0)[0] / vehicle.theta_true[0]
        print(f"{label} ({path}): detections {onsets}; last report "
              f"{last['status'] if last else '-'} {last['faulty'] if last else ''}; "
              f"{'; '.join(f'{k} {v:.3g}' for k, v in before.items())} before the first "
              f"fault; m11 at 100 s {scale:.3g} x its truth"
              + (f"; stopped: {result.error}" if result.error else ""))

    study = natural_scenario("bluerov2_heavy.yaml", "natural_gains_check:BLUEROV2", True)
    rows = {k: [list(row) for row in v] for k, v in zip(
        ("amplitude", "frequency", "phase"), study.inputs.rows())}
    under_study = natural_gain_weights(type("Study", (type(BLUEROV2),), {
        "default_inputs": rows})())
    ratio = BLUEROV2.gain_weights / under_study
    i = int(ratio.argmax())
    print(f"BlueROV2 under the study's inputs: {BLUEROV2.parameter_names[i]} adapts "
          f"{ratio[i]:.0f} x faster than nominal (the natural weights' ratio)")


if __name__ == "__main__":
    main()
