"""A scenario with its per-parameter isolation tolerances emptied, as YAML on stdout:

    python tools/without_tolerances.py SCENARIO.yaml [FRAGMENT.yaml ...] > OUT.yaml

(each FRAGMENT, e.g. `fdi-drake identify-lag --fragment`'s, merged first, in order, by
fdi_drake.app.calibration.merge_fragment). It is what `fdi-drake calibrate` is run on
(make calibrate-bluerov2): the relative method's scale fit reads rel_tols and
zero_floors, so a calibration run on the scenario itself would depend on its own last
result.
"""

import dataclasses
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

import yaml  # noqa: E402

from fdi_drake.app.calibration import merge_fragment  # noqa: E402
from fdi_drake.config.scenario import (  # noqa: E402
    ScenarioError, load_scenario, scenario_to_yaml)


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__.strip().splitlines()[2].strip())
    try:
        scenario = load_scenario(sys.argv[1])
        for fragment in sys.argv[2:]:
            scenario = merge_fragment(scenario, yaml.safe_load(Path(fragment).read_text()),
                                      source=fragment)
    except (OSError, yaml.YAMLError, ScenarioError) as e:
        sys.exit(f"without_tolerances: {e}")
    scenario.isolation = dataclasses.replace(scenario.isolation, rel_tols={}, zero_floors={})
    sys.stdout.write(scenario_to_yaml(scenario))


if __name__ == "__main__":
    main()
