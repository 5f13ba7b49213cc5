"""Shared fixtures. pytest puts this folder on sys.path, so the test modules import the
helpers here as ``_helpers`` and ``_fake_models``."""

import pytest

from fdi_drake import models


@pytest.fixture
def mass_damper(monkeypatch):
    """The 1-DOF fake model (``_fake_models``), registered as ``model: mass_damper``."""
    from _fake_models import MASS_DAMPER

    monkeypatch.setitem(models.MODELS, "mass_damper", "_fake_models:MASS_DAMPER")
    return MASS_DAMPER
