"""Fault sets read as the vehicle's components (fdi_drake.fdi.components): plain numpy."""

import numpy as np
import pytest

from fdi_drake.fdi import isolation
from fdi_drake.fdi.components import (
    changed_components,
    component_names,
    component_result,
    membership,
)
from fdi_drake.fdi.isolation import IsolationResult
from fdi_drake.fdi.isolation_report import persistent
from fdi_drake.config.scenario import Isolation
from fdi_drake.models import MODELS, get_model

from _helpers import NOMINAL, scaled

MODEL = get_model("uuv3dof")


def fault(model, names):
    """A parameter-level fault result naming `names` (k = how many)."""
    flags = np.zeros(model.num_parameters, dtype=int)
    flags[[model.index[n] for n in names]] = len(names)
    return IsolationResult(flags, len(names))


@pytest.mark.parametrize("name", sorted(MODELS))
def test_every_parameter_of_each_model_is_in_exactly_one_component(name):
    model = get_model(name)
    member = membership(model.component_list, model.index)
    assert (member >= 0).all()
    sizes = np.bincount(member, minlength=len(model.component_list))
    assert sizes.sum() == model.num_parameters and (sizes > 0).all()
    # a thruster's component is its column of A (the models with thrusters)
    if "t1" in model.component_names:
        assert dict(model.component_list)["t1"] == tuple(
            f"a{r}1" for r in range(1, model.nv + 1))


def test_bluerov2_components_are_its_parts():
    model = get_model("bluerov2_heavy")
    assert model.component_names == ("mass", "drag", "restoring", *(f"t{j}" for j in
                                                                     range(1, 9)))
    parts = dict(model.component_list)
    assert len(parts["mass"]) == 21 and len(parts["drag"]) == 12
    assert parts["restoring"] == ("net_weight", "moment_x", "moment_y", "moment_z")


def test_membership_rejects_unknown_and_repeated_parameters():
    with pytest.raises(ValueError, match="'m99', which is not a parameter"):
        membership([("mass", ("m11", "m99"))], MODEL.index)
    with pytest.raises(ValueError, match="'m11' is in two components"):
        membership([("mass", ("m11",)), ("other", ("m11",))], MODEL.index)
    with pytest.raises(ValueError, match="'mass' is listed twice"):
        membership([("mass", ("m11",)), ("mass", ("m22",))], MODEL.index)
    with pytest.raises(ValueError, match="'mass' has no parameters"):
        membership([("mass", ())], MODEL.index)


def test_default_components_are_the_blocks():
    class Blocks(type(MODEL)):
        components = None
    model = Blocks()
    assert model.component_names == tuple(b.name for b in MODEL.blocks)


def test_a_fault_names_the_components_of_its_parameters():
    member = membership(MODEL.component_list, MODEL.index)
    count = len(MODEL.component_list)
    result = component_result(fault(MODEL, ["d2_11", "d2_22", "a11", "a31"]), member, count)
    assert result.k == 2 and result.status == "fault"
    assert component_names(result, MODEL.component_names) == ["drag", "t1"]
    assert list(result.flags) == [0, 2, 0, 2, 0, 0]
    # what the parameter search found, mapped: the same as isolating the paper's fault
    found = isolation.isolate(NOMINAL, scaled(a11=0.5, a31=0.5), method="relative")
    assert component_names(component_result(found, member, count),
                           MODEL.component_names) == ["t1"]


def test_other_results_keep_their_status():
    member = membership(MODEL.component_list, MODEL.index)
    n, count = MODEL.num_parameters, len(MODEL.component_list)
    assert component_result(isolation.undecided(n), member, count).status == "undecided"
    assert component_result(isolation.unexplained(n), member, count).status == "unexplained"
    healthy = component_result(isolation.no_fault(n), member, count)
    assert healthy.status == "healthy" and healthy.flags.size == count
    # a fault whose passing k-sets share no parameter (QS-FI) names no part: undecided
    ambiguous = IsolationResult(np.zeros(n, dtype=int), 2)
    assert ambiguous.status == "fault" and ambiguous.faulty.size == 0
    assert component_result(ambiguous, member, count).status == "undecided"
    # a flagged parameter that no component holds: no component explains it
    partial = membership([("mass", ("m11", "m12", "m22", "m33"))], MODEL.index)
    assert component_result(fault(MODEL, ["a11"]), partial, 1).status == "unexplained"


def test_changed_components_of_a_fault():
    parts = MODEL.component_list
    assert changed_components({"d2_11", "a11"}, parts) == {"drag", "t1"}
    assert changed_components(set(), parts) == frozenset()


def test_components_persist_while_a_parameter_at_its_tolerance_flickers():
    """The noisy BlueROV2 payload's case: a parameter in and out of the set from one
    evaluation to the next holds back every parameter report, but not the component
    report, while another parameter of its part stays named."""
    model = get_model("bluerov2_heavy")
    member = membership(model.component_list, model.index)
    count = len(model.component_list)
    settings = Isolation(persistence=4)
    steady = ["m33", "m44", "dq4", "a35", "a45", "a55"]
    raw = [fault(model, steady + (["dq3"] if i % 2 else [])) for i in range(8)]
    parts = [component_result(r, member, count) for r in raw]
    reported = [persistent(settings, r, raw[:i]) for i, r in enumerate(raw)]
    reported_parts = [persistent(settings, p, parts[:i]) for i, p in enumerate(parts)]
    assert all(r.status == "undecided" for r in reported)
    assert [p.status for p in reported_parts] == ["undecided"] * 3 + ["fault"] * 5
    assert component_names(reported_parts[-1], model.component_names) == [
        "mass", "drag", "t5"]


def test_a_thruster_needs_its_least_parameters_to_be_named():
    """isolation.thruster_min_parameters: one coefficient of a thruster out of tolerance
    alone does not name it (a thruster's fault moves its column); the other parts are."""
    from fdi_drake.fdi.components import least_parameters
    member = membership(MODEL.component_list, MODEL.index)
    count = len(MODEL.component_list)
    least = least_parameters(MODEL.component_names, MODEL.xi_labels, 2)
    assert list(least) == [1, 1, 1, 2, 2, 2]  # mass, drag, restoring; t1-t3
    lone = component_result(fault(MODEL, ["d2_11", "a12"]), member, count, least)
    assert component_names(lone, MODEL.component_names) == ["drag"] and lone.k == 1
    # two of t1's coefficients name it, and a single drag parameter names the drag
    both = component_result(fault(MODEL, ["d2_11", "a11", "a31"]), member, count, least)
    assert component_names(both, MODEL.component_names) == ["drag", "t1"] and both.k == 2
    # nothing left to name: undecided, not "no fault"
    assert component_result(fault(MODEL, ["a12"]), member, count, least).status == "undecided"
    # the default reading (one parameter names any part) is unchanged
    assert component_names(component_result(fault(MODEL, ["d2_11", "a12"]), member, count),
                           MODEL.component_names) == ["drag", "t2"]


def test_any_component_can_be_given_its_own_least_parameters():
    """isolation.component_min_parameters: a count by name overrides both defaults (1 for
    a non-thruster, thruster_min_parameters for a thruster)."""
    from fdi_drake.fdi.components import least_parameters
    member = membership(MODEL.component_list, MODEL.index)
    count = len(MODEL.component_list)
    least = least_parameters(MODEL.component_names, MODEL.xi_labels, 2,
                             {"drag": 2, "t3": 1})
    assert list(least) == [1, 2, 1, 2, 2, 1]  # mass, drag, restoring; t1-t3
    # one drag coefficient alone no longer names the drag; two do
    assert component_names(component_result(fault(MODEL, ["d2_11", "m11"]), member, count,
                                            least), MODEL.component_names) == ["mass"]
    assert component_names(component_result(fault(MODEL, ["d2_11", "d1_22"]), member,
                                            count, least),
                           MODEL.component_names) == ["drag"]
    # t3 named on one coefficient, t2 still needs two
    assert component_names(component_result(fault(MODEL, ["a13", "a12"]), member, count,
                                            least), MODEL.component_names) == ["t3"]



def test_a_parameter_with_too_wide_a_tolerance_names_no_component():
    """isolation.naming_max_tolerance: a flagged parameter whose rel_tols entry exceeds it
    names nothing (the others still do; a report left naming none is undecided); off at 0;
    parameters without an entry always name."""
    from fdi_drake.fdi.components import naming_parameters
    from fdi_drake.fdi.isolation_report import component_naming
    member = membership(MODEL.component_list, MODEL.index)
    count = len(MODEL.component_list)
    tols = {"d2_11": 0.4, "m11": 0.05, "a13": 0.15}
    naming = naming_parameters(MODEL.parameter_names, tols, 0.15)
    assert [n for n, ok in zip(MODEL.parameter_names, naming) if not ok] == ["d2_11"]
    assert naming_parameters(MODEL.parameter_names, tols, 0.0) is None
    both = fault(MODEL, ["d2_11", "m11"])
    assert component_names(component_result(both, member, count), MODEL.component_names) == [
        "mass", "drag"]
    named = component_result(both, member, count, None, naming)
    assert component_names(named, MODEL.component_names) == ["mass"] and named.k == 1
    assert component_result(fault(MODEL, ["d2_11"]), member, count, None,
                            naming).status == "undecided"
    # at the limit it still names (a13's 0.15)
    assert component_names(component_result(fault(MODEL, ["a13"]), member, count, None,
                                            naming), MODEL.component_names) == ["t3"]
    settings = Isolation(rel_tols=tols, naming_max_tolerance=0.15)
    assert list(component_naming(settings, MODEL)) == list(naming)
    assert component_naming(Isolation(rel_tols=tols), MODEL) is None
