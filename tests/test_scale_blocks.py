"""The models' scale blocks (``VehicleModel.scale_blocks``, ``models.scale_blocks.rows_blocks``):
the parameters that share rows of W_pa, each block with a free scale of its own."""

import numpy as np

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
