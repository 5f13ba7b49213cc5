"""The whole scenario: the :class:`Scenario` dataclass (its sections are
``fdi_drake.config.sections``) with what it derives (the FDI's model, the parameter
vectors, the NS-AID gains), and its per-model schema: `scenario_schema` and
`new_scenario` size the lists and gains for a model other than the default,
`with_seed` re-seeds a run's noise and current.
"""

import dataclasses
import functools
from dataclasses import dataclass, field

import numpy as np

from ..fdi.ekf import parameter_scales
from ..fdi.nsaid import NsAidGains
from ..models import DEFAULT_MODEL, get_model
from ..models.asymmetric import asymmetric
from .sections import (ARM_TIME_AUTO, NOMINAL_SOURCES, Actuator, Current, Detection,
                       Estimator, Fault, Gains, Inputs, Integrator, Isolation, LogColumns,
                       Plant,
                       SensorChannels, Sensors, _gains_schema, _scale_parameters,
                       _summed_inputs_schema)


@dataclass
class Scenario:
    """One simulation study. All fields default to the paper's study."""

    model: str = DEFAULT_MODEL  # built-in, entry point (fdi-drake models) or package.module:NAME
    duration: float = 3600.0  # s
    true_parameters: dict[str, float] = field(default_factory=dict)  # on the model's theta_true
    initial_estimate: dict[str, float] = field(default_factory=dict)  # on its initial estimate
    nominal: dict[str, float] = field(default_factory=dict)  # on the true parameters
    gains: Gains = field(default_factory=Gains)
    inputs: Inputs = field(default_factory=Inputs)
    faults: list[Fault] = field(default_factory=list)
    detection: Detection = field(default_factory=Detection)
    isolation: Isolation = field(default_factory=Isolation)
    integrator: Integrator = field(default_factory=Integrator)
    sensors: Sensors = field(default_factory=Sensors)
    current: Current = field(default_factory=Current)
    plant: Plant = field(default_factory=Plant)
    actuator: Actuator = field(default_factory=Actuator)
    estimator: Estimator = field(default_factory=Estimator)
    log: LogColumns = field(default_factory=LogColumns)  # a vehicle's own log's columns
    log_period: float = 0.1  # s, sampling period of the logs
    seed: int = 0  # for reproducibility of any random parts
    name: str = ""  # optional label

    def vehicle(self):
        """The model the FDI uses: the VehicleModel named by `model`, with forward and
        reverse actuator coefficients when ``actuator.asymmetric``."""
        return fdi_model(get_model(self.model), self.actuator.asymmetric)

    def plant_model(self):
        """The VehicleModel the simulated plant runs (named by `model`, never wrapped)."""
        return get_model(self.model)

    def plant_theta(self) -> np.ndarray:
        """The plant's parameters before any fault (its model's theta_true +
        true_parameters): what the fault injector starts from."""
        model = self.plant_model()
        return _with_overrides(model, model.theta_true, self.true_parameters)

    def theta_true(self) -> np.ndarray:
        """The plant's parameters before any fault as the FDI's model writes them
        (`plant_theta`; with asymmetric actuators, the reverse coefficients equal to the
        forward ones, as the model's published thrust curve has them)."""
        return self.vehicle().from_plant_parameters(self.plant_theta())

    def theta_initial_estimate(self) -> np.ndarray:
        """The estimator's initial parameters (the model's + initial_estimate)."""
        model = self.vehicle()
        return _with_overrides(model, model.theta_initial_estimate, self.initial_estimate)

    def nsaid_gains(self) -> NsAidGains:
        """The `gains` section as the estimator takes it."""
        g = self.gains
        return NsAidGains(alpha=g.alpha,
                          gammas={n: getattr(g, n) for n in self.vehicle().gain_names[1:]},
                          dead_zone=g.dead_zone, leakage=g.leakage, projection=g.projection,
                          held=(tuple(self.estimator.fixed_indices(self.vehicle()))
                                if g.hold_scale else ()),
                          velocity_noise_std=tuple(g.velocity_noise_std))

    def measurement_noise_std(self) -> np.ndarray:
        """The ekf's v measurement noise std: estimator.measurement_noise_std, else the
        sensors' noise_std.v where > 0, else 1e-3 (a floor: exact v is still a model)."""
        if self.estimator.measurement_noise_std:
            return np.array(self.estimator.measurement_noise_std, dtype=float)
        sensed = np.array(self.sensors.noise_std.v, dtype=float)
        return np.where(sensed > 0.0, sensed, 1e-3)

    def ekf_parameter_noise(self, model=None):
        """(P(0) variances, random-walk stds per update) of the ekf's free parameters:
        the absolute estimator settings, or with estimator.parameter_std_relative > 0
        those relative to each parameter's natural size (fdi.ekf.parameter_scales)."""
        model = self.vehicle() if model is None else model
        est = self.estimator
        if est.parameter_std_relative == 0.0:
            return est.initial_parameter_variance, est.process_noise_theta
        scales = np.delete(parameter_scales(model, self.theta_initial_estimate()),
                           est.fixed_indices(model))
        return (np.square(est.parameter_std_relative * scales),
                est.process_noise_theta_relative * scales)

    def theta_nominal(self) -> np.ndarray:
        """The fault-free reference parameters (theta_true() + nominal)."""
        return _with_overrides(self.vehicle(), self.theta_true(), self.nominal)


def fdi_model(model, asymmetric_actuators=False):
    """`model`, or it with forward and reverse actuator coefficients."""
    return asymmetric(model) if asymmetric_actuators else model


def _with_overrides(model, base, overrides):
    """A copy of `base` with the named entries replaced."""
    theta = np.array(base, dtype=float)
    for name, value in overrides.items():
        theta[model.index[name]] = value
    return theta


def scenario_schema(model_name=DEFAULT_MODEL, summed_inputs=False):
    """The Scenario dataclass for the model `model_name`: `Scenario` itself for the default
    model; for another, subclasses whose list defaults are sized for it and whose
    ``gains`` are its gains. `summed_inputs`: a subclass of that whose `inputs` are rows of
    sinusoids (`Inputs`). One class per (model, summed_inputs), however it is called."""
    return _scenario_schema(model_name, bool(summed_inputs))


@functools.cache
def _scenario_schema(model_name, summed_inputs):
    if summed_inputs:
        base = _scenario_schema(model_name, False)
        inputs = _summed_inputs_schema(base.__dataclass_fields__["inputs"].default_factory)
        return dataclasses.make_dataclass(base.__name__, [
            ("inputs", inputs, field(default_factory=inputs))], bases=(base,))
    if model_name == DEFAULT_MODEL:
        return Scenario
    model = get_model(model_name)

    def with_defaults(base, **factories):
        """A subclass of `base` with new default factories; a dataclass factory is also
        the field's new type (the schema walked and loaded)."""
        types = {f.name: f.type for f in dataclasses.fields(base)}
        return dataclasses.make_dataclass(base.__name__, [
            (name, factory if dataclasses.is_dataclass(factory) else types[name],
             field(default_factory=factory))
            for name, factory in factories.items()], bases=(base,))

    inputs = {k: functools.partial(list, model.default_inputs[k])
              for k in ("amplitude", "frequency", "phase")}
    ones, zeros = [1.0] * model.nv, {"q": [0.0] * model.nq, "v": [0.0] * model.nv}
    channels = with_defaults(SensorChannels, **{k: functools.partial(list, v)
                                                for k, v in zeros.items()})
    fixed, pitch_fixed = _scale_parameters(model)
    # values that are guesses: the vehicle's own converged estimate is the nominal
    own_nominal = NOMINAL_SOURCES[0] if model.trusted_values else NOMINAL_SOURCES[1]
    # no arm time of its own: the isolator's reports wait for the detector to arm
    auto_arm = model.default_arm_time == ARM_TIME_AUTO
    return with_defaults(
        Scenario,
        model=lambda: model_name,
        gains=_gains_schema(model),
        inputs=with_defaults(Inputs, **inputs),
        detection=with_defaults(Detection, velocity_error_scale=functools.partial(list, ones),
                                nominal_error_scale=functools.partial(list, ones),
                                arm_time=lambda: model.default_arm_time,
                                nominal=lambda: own_nominal),
        sensors=with_defaults(Sensors, noise_std=channels, bias=channels),
        current=with_defaults(Current, velocity=functools.partial(
            list, [0.0] * len(model.current_labels))),
        estimator=with_defaults(Estimator, fixed_parameter=lambda: fixed,
                                pitch_fixed_parameter=lambda: pitch_fixed),
        # a small model may have fewer than k_max + 1 parameters
        isolation=with_defaults(Isolation, k_max=lambda: min(Isolation.k_max,
                                                             model.num_parameters - 1),
                                nominal=lambda: own_nominal, from_arming=lambda: auto_arm),
    )


def new_scenario(model_name=DEFAULT_MODEL, summed_inputs=False, **fields) -> Scenario:
    """A Scenario for the model `model_name` with its defaults, `fields` set
    (`summed_inputs`: its inputs are rows of sinusoids)."""
    return scenario_schema(model_name, summed_inputs)(**fields)


def with_seed(scenario, seed) -> Scenario:
    """The scenario with `seed` for its sensor noise and its current (one run of a
    calibration, a Monte Carlo or a tuning)."""
    return dataclasses.replace(
        scenario, sensors=dataclasses.replace(scenario.sensors, seed=int(seed)),
        current=dataclasses.replace(scenario.current, seed=int(seed)))
