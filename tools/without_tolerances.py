"""A scenario with its per-parameter isolation tolerances emptied, as YAML on stdout:

    python tools/without_tolerances.py SCENARIO.yaml > OUT.yaml

what `fdi-drake calibrate` is run on (make calibrate-bluerov2): the relative method's
scale fit reads rel_tols and zero_floors, so a calibration run on the scenario itself
would depend on its own last result.
"""

import dataclasses
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from fdi_drake.config.scenario import load_scenario, scenario_to_yaml  # noqa: E402


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__.strip().splitlines()[2].strip())
    scenario = load_scenario(sys.argv[1])
    scenario.isolation = dataclasses.replace(scenario.isolation, rel_tols={}, zero_floors={})
    sys.stdout.write(scenario_to_yaml(scenario))


if __name__ == "__main__":
    main()
