"""Cheap accessors for the derivative hot path (each derivative evaluation of the study
calls these a dozen times; `port.Eval` copies into a new array, these do not: they are
views, to be read before the context changes)."""


def input_array(port, context):
    """A vector input port's value as a numpy view (what a model's methods take)."""
    return port.EvalBasicVector(context).value()


def continuous_state_array(context):
    return context.get_continuous_state_vector().value()
