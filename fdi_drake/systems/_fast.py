"""Cheap accessors for the derivative hot path (each derivative evaluation of the study
calls these a dozen times; `port.Eval` copies into a new array, these do not)."""


def input_list(port, context):
    """A vector input port's value as a list of floats."""
    return port.EvalBasicVector(context).value().tolist()


def continuous_state_list(context):
    return context.get_continuous_state_vector().value().tolist()
