"""Event helpers shared by the systems."""

_NEVER_AGAIN = 1e12  # s: the period that makes a periodic event fire once in any study


def declare_one_shot_update(system, time, update):
    """A discrete update at exactly `time` (s), once: the integrator steps onto it."""
    system.DeclarePeriodicDiscreteUpdateEvent(
        period_sec=_NEVER_AGAIN, offset_sec=time, update=update)
