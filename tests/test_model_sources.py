"""Models from outside fdi_drake: a package installed in a temporary folder that declares
its model as an entry point (run through the CLI), ``model: package.module:NAME``, the
entry points' rules (a built-in name wins, two packages for one name are an error), the
campaign workers that rebuild the model from the scenario's YAML, and the one-line errors
for a model that does not load."""

import json
import os
import re
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

from fdi_drake.app.cli import main
from fdi_drake.config.scenario import ScenarioError, load_scenario_text, scenario_to_yaml
from fdi_drake.models import ModelError, UnknownModel, VehicleModel, get_model, model_names
from fdi_drake.models.registry import forget_entry_points, installed_models
from fdi_drake.models.uuv3dof import MODEL as UUV3DOF

ROOT = Path(__file__).resolve().parents[1]
#: The 1-DOF mass-damper of the tests, as the source of a model module of its own.
DAMPER_SOURCE = (Path(__file__).parent / "_fake_models.py").read_text()
#: 80 s of it from the truth, its thruster gain halved at 40 s.
DAMPER_RUN = textwrap.dedent("""\
    duration: 80
    initial_estimate: {m: 2.0, d1: 0.5, d2: 0.3, a: 4.0}
    faults: [{time: 40.0, scale: {a: 0.5}}]
    detection: {arm_time: 10.0}
    isolation: {k_max: 1, period: 10.0}
    """)


def damper_module(folder, package, name):
    """`folder`/`package`/damper.py: the mass-damper model, its ``name`` set to `name`."""
    (folder / package).mkdir(parents=True)
    (folder / package / "__init__.py").write_text("")
    (folder / package / "damper.py").write_text(
        DAMPER_SOURCE.replace('name = "mass_damper"', f'name = "{name}"'))
    return folder / package / "damper.py"


@pytest.fixture
def on_sys_path(tmp_path):
    """A folder on sys.path for the test (its modules forgotten afterwards), and the
    entry points scanned again on either side of it."""
    folder = tmp_path / "site"
    folder.mkdir()
    before = set(sys.modules)
    sys.path.insert(0, str(folder))
    forget_entry_points()
    yield folder
    sys.path.remove(str(folder))
    for name in set(sys.modules) - before:
        if getattr(sys.modules[name], "__file__", "") and \
                str(sys.modules[name].__file__).startswith(str(folder)):
            del sys.modules[name]
    forget_entry_points()


def installed(folder, dist, entry_points):
    """The .dist-info of distribution `dist` 0.1 in `folder`, as pip writes it: what
    importlib.metadata reads (`entry_points`: {name: "module:attribute"})."""
    info = folder / f"{dist.replace('-', '_')}-0.1.dist-info"
    info.mkdir()
    (info / "METADATA").write_text(f"Metadata-Version: 2.1\nName: {dist}\nVersion: 0.1\n")
    (info / "entry_points.txt").write_text("[fdi_drake.models]\n" + "".join(
        f"{name} = {target}\n" for name, target in entry_points.items()))
    forget_entry_points()


# ----------------------------------------------------------------------- an installed package


def test_an_installed_package_model_runs_through_the_cli(tmp_path):
    package = tmp_path / "tiny-vehicles"
    damper_module(package, "tiny_vehicles", "tiny_damper")
    (package / "pyproject.toml").write_text(textwrap.dedent("""\
        [build-system]
        requires = ["setuptools>=61"]
        build-backend = "setuptools.build_meta"

        [project]
        name = "tiny-vehicles"
        version = "0.1"
        dependencies = ["fdi-drake"]

        [project.entry-points."fdi_drake.models"]
        tiny_damper = "tiny_vehicles.damper:MASS_DAMPER"
        """))
    site = tmp_path / "site"
    # Into a folder of its own (the shared environment is untouched); pip builds the
    # wheel with setuptools fetched into an isolated build environment, as `make venv`.
    pip = subprocess.run([sys.executable, "-m", "pip", "install", "--quiet", "--no-deps",
                          "--target", site, package], capture_output=True, text=True)
    assert pip.returncode == 0, pip.stderr
    env = {**os.environ, "PYTHONPATH": os.pathsep.join(
        [str(site), str(ROOT), *filter(None, [os.environ.get("PYTHONPATH")])])}

    def cli(*args):
        return subprocess.run([sys.executable, "-m", "fdi_drake.app.cli", *map(str, args)],
                              capture_output=True, text=True, cwd=tmp_path, env=env)

    listing = cli("models")
    assert listing.returncode == 0, listing.stderr
    lines = {line.split()[0]: line for line in listing.stdout.splitlines()}
    assert list(lines) == ["uuv3dof", "bluerov2_heavy", "remus100", "tiny_damper"]
    assert "entry point of tiny-vehicles 0.1 (tiny_vehicles.damper:MASS_DAMPER)" in \
        lines["tiny_damper"]
    assert lines["tiny_damper"].endswith("nq 1  nv 1  nu 1  4 parameters")
    assert lines["uuv3dof"].endswith("nq 3  nv 3  nu 3  34 parameters")
    assert "built-in (fdi_drake.models.uuv3dof:MODEL)" in lines["uuv3dof"]

    scenario = tmp_path / "damper.yaml"
    scenario.write_text("model: tiny_damper\n" + DAMPER_RUN)
    run = cli("run", scenario, "--out", tmp_path / "out", "--quiet")
    assert run.returncode == 0, run.stderr
    summary = json.loads((tmp_path / "out" / "summary.json").read_text())
    assert summary["model"] == "tiny_damper"
    assert summary["parameter_names"] == ["m", "d1", "d2", "a"]
    # The halved thruster gain at 40 s shows in the nominal residual at the first detector
    # samples after it, and QS-FI names it alone once NS-AID has followed it.
    onsets = [d["time"] for d in summary["detections"] if d["signal"] == "nominal_error"]
    assert onsets and 40.0 < onsets[0] <= 40.5, summary["detections"]
    assert summary["isolations"][-1]["faulty"] == ["a"], summary["isolations"]
    assert "model: tiny_damper" in (tmp_path / "out" / "scenario.yaml").read_text()


# ----------------------------------------------------------------------- module paths


def test_a_module_path_names_a_model_and_survives_the_yaml_round_trip(on_sys_path):
    damper_module(on_sys_path, "path_vehicles", "path_damper")
    scenario = load_scenario_text("model: path_vehicles.damper:MASS_DAMPER\n" + DAMPER_RUN)
    from path_vehicles.damper import MASS_DAMPER

    assert scenario.vehicle() is MASS_DAMPER and scenario.inputs.amplitude == [1.0]
    text = scenario_to_yaml(scenario)
    again = load_scenario_text(text)
    assert again.model == "path_vehicles.damper:MASS_DAMPER" and again == scenario
    # A module path is used, not installed: the listing of names does not grow.
    assert model_names() == ("uuv3dof", "bluerov2_heavy", "remus100")


def test_local_campaign_workers_import_a_module_path_model(on_sys_path):
    """Workers rebuild each diagram from the scenario's YAML text: a worker spawned by the
    local cluster imports the model from the folder this process put on sys.path."""
    from fdi_drake.app.montecarlo import run_montecarlo

    damper_module(on_sys_path, "worker_vehicles", "worker_damper")
    scenario = load_scenario_text("model: worker_vehicles.damper:MASS_DAMPER\n" + DAMPER_RUN)
    serial = run_montecarlo(scenario, seeds=2, methods=("exhaustive",), workers=1,
                            progress=False)
    cluster = run_montecarlo(scenario, seeds=2, methods=("exhaustive",), workers=2,
                             progress=False)
    strip = [[{k: v for k, v in r.items() if k != "wall_time_s"} for r in runs]
             for runs in (serial, cluster)]
    assert strip[0] == strip[1]
    for run in serial:
        assert run["error"] is None
        (fault,) = run["detection"]
        assert fault["detected"] and 0 < fault["delay_s"] <= 0.5
        assert run["isolation"]["exhaustive"]["correct_at_end"]


# ----------------------------------------------------------------------- entry points


def test_entry_points_add_names_and_a_built_in_name_wins(on_sys_path, capsys):
    damper_module(on_sys_path, "ep_vehicles", "ep_damper")
    installed(on_sys_path, "ep-vehicles", {"ep_damper": "ep_vehicles.damper:MASS_DAMPER",
                                           "uuv3dof": "ep_vehicles.damper:MASS_DAMPER"})
    from ep_vehicles.damper import MASS_DAMPER

    assert model_names() == ("uuv3dof", "bluerov2_heavy", "remus100", "ep_damper")
    assert get_model("ep_damper") is MASS_DAMPER
    # A committed `model: uuv3dof` means the built-in whatever is installed.
    assert get_model("uuv3dof") is UUV3DOF
    assert load_scenario_text("model: ep_damper").inputs.amplitude == [1.0]
    rows = {(s.name, s.origin): problem for s, _, problem in installed_models()}
    assert rows[("uuv3dof", "built-in")] is None
    assert rows[("uuv3dof", "entry point of ep-vehicles 0.1")] == \
        "ignored: the built-in model of this name wins"
    assert rows[("ep_damper", "entry point of ep-vehicles 0.1")] is None
    assert main(["models"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert [line.split()[0] for line in lines] == [
        "uuv3dof", "bluerov2_heavy", "remus100", "ep_damper", "uuv3dof"]
    assert lines[4].endswith("ignored: the built-in model of this name wins")


def test_one_name_from_two_packages_is_an_error(on_sys_path):
    damper_module(on_sys_path, "twin_a", "twin")
    damper_module(on_sys_path, "twin_b", "twin")
    installed(on_sys_path, "twin-a", {"twin": "twin_a.damper:MASS_DAMPER"})
    installed(on_sys_path, "twin-b", {"twin": "twin_b.damper:MASS_DAMPER"})
    with pytest.raises(ModelError, match=r"^model 'twin' is declared by 2 installed packages "
                                         r"\(entry point of twin-a 0\.1 \(twin_a\.damper:"
                                         r"MASS_DAMPER\); entry point of twin-b 0\.1 .*\): "
                                         r"name it by its module path"):
        get_model("twin")
    # Either is still reachable by its module path.
    assert get_model("twin_b.damper:MASS_DAMPER").name == "twin"


# ----------------------------------------------------------------------- one-line errors


def broken_modules(folder):
    (folder / "broken_vehicles").mkdir()
    (folder / "broken_vehicles" / "__init__.py").write_text("")
    (folder / "broken_vehicles" / "needs_dep.py").write_text("import not_installed_dep\n")
    (folder / "broken_vehicles" / "bad_syntax.py").write_text("MODEL = (\n")
    (folder / "broken_vehicles" / "fails.py").write_text("raise RuntimeError('no tank')\n")
    (folder / "broken_vehicles" / "things.py").write_text(
        "from _fake_models import MASS_DAMPER, MassDamper\nTWO = 2\n")


@pytest.mark.parametrize("name, problem", [
    ("uuv3dfo", r"unknown model 'uuv3dfo' \(did you mean 'uuv3dof'\?\) \(choose from "
                r"uuv3dof, bluerov2_heavy, remus100; or name one as package\.module:NAME\)"),
    ("nowhere_vehicles.rov:MODEL",
     r"^'nowhere_vehicles.rov:MODEL': cannot import nowhere_vehicles.rov: No module "
     r"named 'nowhere_vehicles' \(install its package, or put its folder on PYTHONPATH\)"),
    # A dependency of the module is missing: its name, and no hint about the model's path.
    ("broken_vehicles.needs_dep:MODEL",
     r"cannot import broken_vehicles.needs_dep: No module named 'not_installed_dep'$"),
    ("broken_vehicles.bad_syntax:MODEL",
     r"cannot import broken_vehicles.bad_syntax: SyntaxError: .*bad_syntax\.py, line 1\)$"),
    ("broken_vehicles.fails:MODEL",
     r"cannot import broken_vehicles.fails: RuntimeError: no tank$"),
    ("broken_vehicles.things:MODEL",
     r"broken_vehicles.things has no attribute 'MODEL' \(its VehicleModel instances: "
     r"MASS_DAMPER\)$"),
    ("broken_vehicles.things:TWO",
     r"TWO is not a VehicleModel instance \(it is of type int\)$"),
    ("broken_vehicles.things:MassDamper",
     r"MassDamper is a VehicleModel class, not an instance \(name an instance, e\.g\. "
     r"MODEL = MassDamper\(\)\)$"),
    ("broken_vehicles.things:", r"expected package\.module:NAME"),
    ("broken vehicles:MODEL", r"expected package\.module:NAME"),
])
def test_a_model_that_does_not_load_is_a_one_line_scenario_error(on_sys_path, name, problem):
    broken_modules(on_sys_path)
    with pytest.raises(ScenarioError) as info:
        load_scenario_text(f"duration: 10\nmodel: '{name}'\n")
    message = str(info.value)
    assert message.startswith("<string>: model: ") and message.endswith(" (line 2)")
    assert "\n" not in message
    assert re.search(problem, message.removesuffix(" (line 2)")
                     .removeprefix("<string>: model: ")), message


def test_get_model_errors_name_the_choices_and_the_cli_exits_2(on_sys_path, tmp_path, capsys):
    broken_modules(on_sys_path)
    with pytest.raises(UnknownModel) as info:
        get_model("rov9")
    assert info.value.choices == ("uuv3dof", "bluerov2_heavy", "remus100")
    assert isinstance(get_model("broken_vehicles.things:MASS_DAMPER"), VehicleModel)
    scenario = tmp_path / "s.yaml"
    scenario.write_text("model: broken_vehicles.things:TWO\n")
    assert main(["run", str(scenario), "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err
    assert err == (f"fdi-drake: error: {scenario}: model: 'broken_vehicles.things:TWO': "
                   "TWO is not a VehicleModel instance (it is of type int) (line 1)\n")
    assert not (tmp_path / "out").exists()
    assert main(["models", "broken_vehicles.fails:MODEL"]) == 2
    assert capsys.readouterr().err == ("fdi-drake: error: model 'broken_vehicles.fails:"
                                       "MODEL': cannot import broken_vehicles.fails: "
                                       "RuntimeError: no tank\n")
    assert main(["models", "broken_vehicles.things:MASS_DAMPER"]) == 0
    assert capsys.readouterr().out == ("broken_vehicles.things:MASS_DAMPER  module path  "
                                       "nq 1  nv 1  nu 1  4 parameters\n")
