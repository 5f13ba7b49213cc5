"""Ocean current: a constant world-frame velocity plus a first-order Gauss-Markov part.

Each world-frame component (x, z) is c(t) = velocity + x(t), x a first-order Gauss-Markov
process of stationary std `std` and correlation time T (autocorrelation exp(-|tau| / T)).
Sampled every dt and held in between, its exact discretisation is

    x_{k+1} = a x_k + std sqrt(1 - a^2) w_k,   a = exp(-dt / T),  w_k ~ N(0, 1),

which keeps the stationary std and the autocorrelation a^n at lags n dt exactly; x_0 is
drawn from the stationary distribution N(0, std^2), so there is no start-up transient.
The vehicle feels the current only through the drag of its velocity relative to the
water (the model's ``relative_velocity``).
"""

import math

#: Longest sample period of the Gauss-Markov part (s).
MAX_SAMPLE_PERIOD = 1.0
#: Samples per correlation time, at least.
SAMPLES_PER_TIME_CONSTANT = 20.0


def sample_period(time_constant):
    """dt = min(1 s, T / 20).

    T / 20 makes the held signal follow the process well past its corner frequency
    1 / (2 pi T) (a sample moves by 0.31 std rms). 1 s is plenty for the default T = 100 s,
    costs one discrete event per simulated second, and, being a multiple of the usual
    0.1 s log period, adds no integration step ends of its own.
    """
    return min(MAX_SAMPLE_PERIOD, time_constant / SAMPLES_PER_TIME_CONSTANT)


def gauss_markov_coefficients(std, time_constant, period):
    """(a, b) of the exact discretisation x_{k+1} = a x_k + b w_k, w_k ~ N(0, 1)."""
    a = math.exp(-period / time_constant)
    return a, std * math.sqrt(1.0 - a * a)
