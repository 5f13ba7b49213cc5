"""Drake LeafSystems: thin layers over the numpy modules of fdi_drake."""

from .current import CurrentSource, add_current
from .detector import NominalModelDetector
from .ekf_estimator import EkfEstimator
from .estimator import NsAidEstimator, estimator_state_view
from .fault_injector import FaultInjector
from .isolator import QsFiIsolator
from .plant import VehiclePlant, plant_state_view
from .rls_estimator import RlsEstimator
from .sampled_signal import SampledSignal, add_sampled_signal
from .sensors import (
    Sensors,
    WaterTrackSensor,
    add_sensors,
    add_water_track,
    seed_random_source,
)

__all__ = ["CurrentSource", "EkfEstimator", "FaultInjector", "NominalModelDetector",
           "NsAidEstimator", "QsFiIsolator", "RlsEstimator", "SampledSignal", "Sensors",
           "VehiclePlant", "WaterTrackSensor", "add_current", "add_sampled_signal",
           "add_sensors", "add_water_track", "estimator_state_view", "plant_state_view",
           "seed_random_source"]
