"""Drake LeafSystems: thin layers over the numpy modules of fdi_drake."""

from .detector import NominalModelDetector
from .estimator import NsAidEstimator
from .fault_injector import FaultInjector
from .isolator import QsFiIsolator
from .plant import Uuv3DofPlant

__all__ = ["FaultInjector", "NominalModelDetector", "NsAidEstimator", "QsFiIsolator",
           "Uuv3DofPlant"]
