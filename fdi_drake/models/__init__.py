"""Vehicle models: one folder each, registered here by their scenario ``model:`` name."""

from .base import ParameterBlock, VehicleModel, reference_nsaid_rates

#: model name -> "module:attribute" of its VehicleModel instance (imported on first use).
MODELS = {
    "uuv3dof": "fdi_drake.models.uuv3dof:MODEL",
    "bluerov2_heavy": "fdi_drake.models.bluerov2_heavy:MODEL",
}
DEFAULT_MODEL = "uuv3dof"


class UnknownModel(KeyError):
    pass


def get_model(name: str = DEFAULT_MODEL) -> VehicleModel:
    """The registered model `name` (``UnknownModel`` naming the choices otherwise)."""
    import importlib
    try:
        module, attribute = MODELS[name].split(":")
    except KeyError:
        raise UnknownModel(f"unknown model {name!r} (choose from {', '.join(MODELS)})") from None
    return getattr(importlib.import_module(module), attribute)


__all__ = ["MODELS", "DEFAULT_MODEL", "ParameterBlock", "UnknownModel", "VehicleModel",
           "get_model", "reference_nsaid_rates"]
