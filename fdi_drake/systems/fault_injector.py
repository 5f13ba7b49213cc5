"""The fault injector: the plant's true parameters over time."""

import numpy as np
from pydrake.systems.framework import BasicVector, LeafSystem

from ..fdi.faults import FaultSchedule
from ._events import declare_one_shot_update


class FaultInjector(LeafSystem):
    """Outputs ``theta_pa`` (the schedule's p parameters): the healthy parameters with the
    scheduled faults applied.

    Each fault start (and ramp end) is a discrete event at exactly its time, so the
    integrator steps onto it rather than over it; the discrete state counts the faults
    started. No inputs.
    """

    def __init__(self, schedule: FaultSchedule):
        super().__init__()
        self.schedule = schedule
        self._count = self.DeclareDiscreteState(np.array([schedule.num_started(0.0)], float))
        for t in schedule.event_times():
            declare_one_shot_update(self, t, self._start_faults)
        # Without ramps theta only changes at the events: cache it on the discrete state
        # alone, so it is not recomputed at every derivative evaluation.
        ramps = any(f.ramp > 0.0 for f in schedule.faults)
        tickets = {self.xd_ticket()} | ({self.time_ticket()} if ramps else set())
        self.DeclareVectorOutputPort("theta_pa", len(schedule.theta_healthy), self._calc_theta,
                                     prerequisites_of_calc=tickets)

    def _start_faults(self, context, discrete_state):
        discrete_state.get_mutable_vector(self._count).SetAtIndex(
            0, self.schedule.num_started(context.get_time()))

    def _calc_theta(self, context, output: BasicVector):
        count = int(context.get_discrete_state(self._count).GetAtIndex(0))
        output.SetFromVector(self.schedule.theta(context.get_time(), count))
