"""The models' scale blocks (``VehicleModel.scale_blocks``, ``models.scale_blocks.rows_blocks``):
the parameters that share rows of W_pa, each block with a free scale of its own."""

from types import SimpleNamespace

import numpy as np

from fdi_drake.fdi import isolation_report
from fdi_drake.fdi.isolation import isolate
from fdi_drake.models import get_model
from fdi_drake.models.asymmetric import AsymmetricActuators
from fdi_drake.models.scale_blocks import rows_blocks


def _names(model, label):
    return [model.parameter_names[i] for i in np.flatnonzero(model.scale_blocks == label)]


def test_coupled_rows_are_one_block():
    # The BlueROV2's 6 rows are coupled through C(v) v: one block, one free scale.
    model = get_model("bluerov2_heavy")
    np.testing.assert_array_equal(model.scale_blocks, np.zeros(model.num_parameters))
    assert len(model.scale_indices) == 1


def test_the_3dof_pitch_row_is_its_own_block():
    # Structurally the pitch row shares m11, m12, m22 with the others (C(v) v); at the
    # paper's plant their terms in it vanish, which the model states (pitch_only).
    model = get_model("uuv3dof")
    np.testing.assert_array_equal(rows_blocks(model), np.zeros(model.num_parameters))
    assert _names(model, 1) == list(model.pitch_only)
    assert [model.scale_blocks[i] for i in model.scale_indices] == [0, 1]


def test_reverse_copies_are_in_their_forward_parameter_s_block():
    model = AsymmetricActuators(get_model("uuv3dof"))
    assert _names(model, 1) == list(model.pitch_only)
    assert "a31_rev" in _names(model, 1) and "a11_rev" in _names(model, 0)


def _groups(model):
    labels = model.dof_blocks
    assert labels.dtype.kind == "i" and labels.shape == (model.num_parameters,)
    return [[model.parameter_names[i] for i in np.flatnonzero(labels == k)]
            for k in range(labels.max() + 1)]


def test_the_bluerov2_s_weakly_tied_groups_are_its_equations():
    # One block structurally (C(v) v ties every row), five groups the motion pins each
    # scale of: each entry with the equation it mainly enters, roll and pitch together
    # through c_z's moment.
    groups = _groups(get_model("bluerov2_heavy"))
    assert len(groups) == 5
    assert groups[0] == ["m11", "m12", "m13", "m14", "m15", "m16", "dl1", "dq1",
                         *(f"a1{j}" for j in range(1, 9))]
    assert groups[2] == ["m33", "m34", "m35", "m36", "dl3", "dq3", "net_weight",
                         *(f"a3{j}" for j in range(1, 9))]
    assert {"m44", "m55", "dl4", "dl5", "moment_x", "moment_y", "moment_z", "a45",
            "a55"} <= set(groups[3])
    assert groups[4] == ["m66", "dl6", "dq6", *(f"a6{j}" for j in range(1, 9))]


def test_a_model_that_says_nothing_has_its_exact_blocks_as_groups():
    model = get_model("uuv3dof")
    np.testing.assert_array_equal(model.dof_blocks, model.scale_blocks)


def test_reverse_copies_are_in_their_forward_parameter_s_group():
    model = AsymmetricActuators(get_model("bluerov2_heavy"))
    labels = dict(zip(model.parameter_names, model.dof_blocks))
    assert labels["a35_rev"] == labels["a35"] == labels["m33"] != labels["m11"]
    assert labels["a61_rev"] == labels["m66"]


def test_the_isolation_settings_pick_the_blocks():
    model = get_model("bluerov2_heavy")
    pick = lambda scales, method="relative": isolation_report.scale_blocks(  # noqa: E731
        SimpleNamespace(method=method, scales=scales), model)
    assert pick("one") is None and pick("per_dof", "fast") is None
    np.testing.assert_array_equal(pick("per_block"), model.scale_blocks)
    np.testing.assert_array_equal(pick("per_dof"), model.dof_blocks)


def test_per_dof_reads_a_group_s_own_drift_as_no_fault_and_a_payload_as_mass_and_drag():
    # The yaw group's entries 10 % low together (its scale, poorly tied to m11's): one
    # scale names the yaw row's parts; one per group, nothing. A payload with m11 held
    # (mass x 1.2, drag x 1.3: every other entry / 1.2 against m11) on top of that drift:
    # per group, exactly the mass and drag entries.
    model = get_model("bluerov2_heavy")
    nominal = np.asarray(model.theta_true, dtype=float)
    groups = model.dof_blocks
    drifted = nominal * np.where(groups == 4, 0.9, 1.0)
    one = isolate(nominal, drifted, "relative", k_max=20, rel_tol=0.05)
    assert {model.parameter_names[i] for i in one.faulty} == {
        name for name, x in zip(model.parameter_names, nominal)
        if x != 0.0 and groups[model.index[name]] == 4}
    assert isolate(nominal, drifted, "relative", k_max=20, rel_tol=0.05, scale_blocks=groups).k == 0
    names = np.array(model.parameter_names)
    mass = np.isin(names, [f"m{i}{i}" for i in range(1, 7)])
    drag = np.char.startswith(names, "dl") | np.char.startswith(names, "dq")
    payload = drifted * np.where(mass, 1.2, 1.0) * np.where(drag, 1.3, 1.0)
    payload = payload * nominal[0] / payload[0]          # m11 held
    result = isolate(nominal, payload, "relative", k_max=20, rel_tol=0.05,
                     scale_blocks=groups)
    assert set(names[result.faulty]) == set(names[(mass | drag) & (nominal != 0)])
