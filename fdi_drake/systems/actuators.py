"""The thrusters between the commands and what acts on a vehicle: a first-order lag, a
saturation and reverse thrust (the plant's, ``scenario.Plant``), and the lag the FDI is
told of (``scenario.Actuator``).

The lag and the saturation are Drake's C++ primitives (no Python call per evaluation), and
so is reverse thrust on a homogeneous thrust curve (the 3-DOF's signed square, a linear
one: a gain on the negative part); on any other (the BlueROV2's T200) it is a thin
LeafSystem over ``fdi.actuators.ReverseThrust``'s table."""

import numpy as np
from pydrake.systems.framework import BasicVector, LeafSystem
from pydrake.systems.primitives import (
    FirstOrderLowPassFilter,
    LinearSystem,
    MatrixGain,
    Multiplexer,
    Saturation,
)

from ..fdi.actuators import ReverseThrust, command_bounds
from ._fast import input_array


def first_order_lag(time_constants):
    """x_dot = (u - x) / tau per entry, y = x (zero initial state: thrusters at rest);
    an entry with tau = 0 passes u straight through. A FirstOrderLowPassFilter when
    every tau > 0, else the same as a LinearSystem whose state is the lagged entries."""
    tau = np.asarray(time_constants, dtype=float)
    if np.all(tau > 0.0):
        return FirstOrderLowPassFilter(tau)
    lagged = np.flatnonzero(tau > 0.0)
    select = np.eye(tau.size)[lagged]  # rows: the lagged entries of u
    rate = 1.0 / tau[lagged]
    return LinearSystem(A=-np.diag(rate), B=rate[:, None] * select, C=select.T,
                        D=np.diag((tau == 0.0).astype(float)))


class ReverseThrustStage(LeafSystem):
    """``xi`` (nu) -> ``xi_thrust`` (nu): each negative command replaced by the one whose
    thrust on the model's curve is its ratio of the curve's (``fdi.actuators``)."""

    def __init__(self, reverse_thrust: ReverseThrust):
        super().__init__()
        self._map = reverse_thrust
        nu = reverse_thrust.ratios.size
        self._xi = self.DeclareVectorInputPort("xi", nu)
        self.DeclareVectorOutputPort("xi_thrust", nu, self._calc)

    def _calc(self, context, output: BasicVector):
        output.SetFromVector(self._map(input_array(self._xi, context)))


def add_actuator_stage(builder, port, model, plant, amplitudes):
    """The commands at `port` as the plant's thrusters see them (``scenario.Plant``
    `plant`: lag -> saturation -> reverse thrust, each only when set); `amplitudes` (the
    scenario's K x nu input amplitudes) bound them for the reverse-thrust table. Returns
    the output port to connect to the plant's xi (`port` itself when nothing is set)."""
    nu = model.nu
    time_constants = plant.time_constants(nu)
    if time_constants is not None:
        lag = builder.AddNamedSystem("thruster_lag", first_order_lag(time_constants))
        builder.Connect(port, lag.get_input_port(0))
        port = lag.get_output_port(0)
    limits = plant.input_limits(nu)
    if limits is not None:
        saturation = builder.AddNamedSystem("thruster_saturation", Saturation(-limits, limits))
        builder.Connect(port, saturation.get_input_port(0))
        port = saturation.get_output_port(0)
    ratios = plant.reverse_ratios(nu)
    if ratios is not None:
        table = ReverseThrust(model.thrust_curve, ratios, command_bounds(amplitudes, limits))
        if table.negative_gains is not None:
            return add_negative_gain(builder, port, table.negative_gains)
        stage = builder.AddNamedSystem("reverse_thrust", ReverseThrustStage(table))
        builder.Connect(port, stage.GetInputPort("xi"))
        port = stage.GetOutputPort("xi_thrust")
    return port


def add_negative_gain(builder, port, gains):
    """x + (gains - 1) min(x, 0): the negative commands times `gains`, in C++ (the reverse
    thrust of a homogeneous curve, ``fdi.actuators.ReverseThrust.negative_gains``)."""
    nu = len(gains)
    negative = builder.AddNamedSystem("reverse_thrust_negative_part",
                                      Saturation(np.full(nu, -np.inf), np.zeros(nu)))
    join = builder.AddNamedSystem("reverse_thrust_join", Multiplexer([nu, nu]))
    gain = builder.AddNamedSystem("reverse_thrust", MatrixGain(
        np.hstack([np.eye(nu), np.diag(np.asarray(gains, dtype=float) - 1.0)])))
    builder.Connect(port, negative.get_input_port(0))
    builder.Connect(port, join.get_input_port(0))
    builder.Connect(negative.get_output_port(0), join.get_input_port(1))
    builder.Connect(join.get_output_port(0), gain.get_input_port())
    return gain.get_output_port()
