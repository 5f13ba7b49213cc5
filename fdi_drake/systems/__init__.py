"""Drake LeafSystems: thin layers over the numpy modules of fdi_drake."""

from .current import CurrentSource, add_current
from .detector import NominalModelDetector
from .ekf_estimator import EkfEstimator
from .estimator import NsAidEstimator
from .fault_injector import FaultInjector
from .isolator import QsFiIsolator
from .plant import Uuv3DofPlant
from .rls_estimator import RlsEstimator
from .sensors import Sensors, add_sensors, seed_random_source

__all__ = ["CurrentSource", "EkfEstimator", "FaultInjector", "NominalModelDetector",
           "NsAidEstimator", "QsFiIsolator", "RlsEstimator", "Sensors", "Uuv3DofPlant",
           "add_current", "add_sensors",
           "seed_random_source"]
