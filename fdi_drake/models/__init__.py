"""Vehicle models: one folder each for the built-in ones, and models from other packages
(entry points in the group ``fdi_drake.models``, or ``package.module:NAME``): `registry`."""

from .base import ParameterBlock, VehicleModel, reference_nsaid_rates
from .natural_gains import natural_gain_weights, natural_gains
from .registry import (DEFAULT_MODEL, ENTRY_POINT_GROUP, MODELS, ModelError, ModelSource,
                       UnknownModel, find_model, get_model, model_names)

__all__ = ["DEFAULT_MODEL", "ENTRY_POINT_GROUP", "MODELS", "ModelError", "ModelSource",
           "ParameterBlock", "UnknownModel", "VehicleModel", "find_model", "get_model",
           "model_names", "natural_gain_weights", "natural_gains", "reference_nsaid_rates"]
