# The 6-DOF BlueROV2 Heavy study (fdi_drake/models/bluerov2_heavy, MODELS-6DOF.md).
# Inputs and gains chosen on a numba RK4 simulation of plant + NS-AID (no Drake; its
# simulator is tools/experiments/bluerov2_numba.py). For any model, on Drake runs:
# `fdi-drake convergence RUN_DIR` re-measures a run's convergence, `fdi-drake
# explore-gains` searches the gains from these (docs/commissioning.md, "4. Gains").
# Detection and isolation settings: calibrated on a fault-free run (see their sections).

name: bluerov2_heavy
model: bluerov2_heavy
duration: 6000.0        # s: convergence until 2000 s, then two faults 2000 s apart
log_period: 0.1
seed: 0

# Parameter overrides by name (the model's 85 parameter names).
true_parameters: {}     # on the published values (von Benzon et al. 2022)
initial_estimate: {}    # on the model's generic guess (rigid-body mass only, generic drag,
                        # neutral buoyancy, a rounded thruster layout at 80 % thrust)
nominal: {}

# NS-AID gains. Each gamma is times the model's fixed per-parameter weight L^(2n)
# (L = 0.15 m, n the entry's rotational order: 1 for a moment row of A, 2 for an
# inertia, ...), which makes eq. (33)'s Lyapunov function a relative error.
gains:
  alpha: 0.27
  gamma_M: 486.0        # mass matrix, upper triangle (21)
  gamma_Dl: 5400.0      # linear drag (6)
  gamma_Dq: 405000.0    # quadratic drag (6): its regressor |v| v is ~0.01-0.1
  gamma_G: 13.5         # net weight and restoring moment (4)
  gamma_a: 0.4          # actuator matrix (48): its regressor f(xi) is ~1-10 N
  dead_zone: 0.0
  leakage: 0.0
  projection: false

# Thruster commands: a SUM of sinusoids per thruster (one Drake Sine of all 32 terms and a
# MatrixGain summing the rows):
#   xi_j(t) = sum_k amplitude[k][j] sin(frequency[k][j] t + phase[k][j]),  j = t1..t8.
# The weak restoring moment (1.3 N m/rad; roll/pitch natural frequencies ~1.7-1.9 rad/s)
# tips the vehicle over under one independent sinusoid per thruster at any useful
# amplitude. So: row 1 drives the pure-yaw pattern of T1-T4 (-1, 1, 1, -1) and all four
# vertical thrusters together (pure heave): neither makes a roll or pitch moment, so they
# can be large and slow; rows 2-3 add surge (1, 1, -1, -1) and sway (-1, 1, -1, 1), small
# (their thrust line is 0.085 m above the centre of gravity); row 4 is a small fast
# sinusoid per thruster, distinct incommensurate frequencies above the roll/pitch
# resonance, so that the 8 thrust signals (and A's 48 entries) are told apart.
# Measured (numpy): roll within [-24.5, 19.2] deg, pitch [-23.0, 20.4] deg before the
# first fault; up to 37 / 32 deg after T5 loses half its thrust (the heave pattern then
# pitches and rolls the vehicle).
inputs:
  amplitude:
    - [-0.1, 0.1, 0.1, -0.1, 0.22, 0.22, 0.22, 0.22]
    - [0.05, 0.05, -0.05, -0.05, 0.0, 0.0, 0.0, 0.0]
    - [-0.05, 0.05, -0.05, 0.05, 0.0, 0.0, 0.0, 0.0]
    - [0.05, 0.05, 0.05, 0.05, 0.05, 0.05, 0.05, 0.05]
  frequency:            # rad/s
    - [0.23, 0.23, 0.23, 0.23, 0.37, 0.37, 0.37, 0.37]
    - [0.61, 0.61, 0.61, 0.61, 0.61, 0.61, 0.61, 0.61]
    - [0.83, 0.83, 0.83, 0.83, 0.83, 0.83, 0.83, 0.83]
    - [2.9, 3.3, 3.7, 4.1, 4.3, 4.7, 5.3, 5.9]
  phase:                # rad
    - [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
    - [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
    - [0.5, 0.5, 0.5, 0.5, 0.5, 0.5, 0.5, 0.5]
    - [0.0, 1.1, 2.3, 0.6, 1.9, 0.3, 2.8, 1.5]

faults:
  # T5 loses half its thrust: column 5 of A (non-zero: Z, K, M).
  - time: 2000.0
    scale: {a15: 0.5, a25: 0.5, a35: 0.5, a45: 0.5, a55: 0.5, a65: 0.5}
    offset: {}
    ramp: 0.0
  # A payload trimmed neutral (W - B and c unchanged): mass and inertia +20 %, drag +30 %
  # (a larger frontal area).
  - time: 4000.0
    scale: {m11: 1.2, m22: 1.2, m33: 1.2, m44: 1.2, m55: 1.2, m66: 1.2,
            dl1: 1.3, dl2: 1.3, dl3: 1.3, dl4: 1.3, dl5: 1.3, dl6: 1.3,
            dq1: 1.3, dq2: 1.3, dq3: 1.3, dq4: 1.3, dq5: 1.3, dq6: 1.3}
    offset: {}
    ramp: 0.0

# MB-FD. Thresholds from `fdi-drake calibrate scenarios/bluerov2_heavy.yaml --hours 1.25
# --out docs/bluerov2/calibration` (in `make calibrate-bluerov2`)
# (one fault-free run of 6000 s, armed from 1500 s; noise-free, so one run is all runs):
# the velocity-error statistic peaks at 0.1011 after arming (the estimate is still
# converging: 0.146 after 1000 s, 0.068 after 1900 s) and its threshold is the calibration's
# 0.1603 (1.59 x that peak). The nominal-model residual is exactly 0 without a fault (plant
# and nominal model are the same equations, integrated alike), so 1.5 x its peak is 0: its
# threshold is a floor of 1 mm/s instead (any positive value detects noise-free; this
# one is far below the vehicle's speeds, ~0.1-0.3 m/s, and above rounding).
# arm_time 1500 s: the normalised parameter error is 0.041 there (0.118 at 500 s, 0.055 at
# 1000 s, 0.013 at 2000 s).
detection:
  velocity_error_threshold: 0.1603
  nominal_error_threshold: 0.001
  arm_time: 1500.0
  hold_time: 30.0
  statistic: instantaneous
  window: 5.0
  velocity_error_scale: [1.0, 1.0, 1.0, 1.0, 1.0, 1.0]
  nominal_error_scale: [1.0, 1.0, 1.0, 1.0, 1.0, 1.0]
  cusum_drift: 18.0
  cusum_cap: 2.0

# QS-FI: the relative method (the exhaustive search over k <= 5 of 85 parameters is 3.5e7
# subsets per evaluation; the payload fault changes 15 parameters, so k_max 20), with the
# settling gate. gate_rate_tol: the largest direction rate of the fault-free run after
# arming (`fdi-drake calibrate`, as above). settle_time and the per-parameter tolerances
# are from `fdi-drake calibrate-isolation` (docs/bluerov2/isolation_calibration/), on
# calibration runs with OTHER faults than the study's (scenarios/cases/
# bluerov2_heavy_isolation.yaml): none; T6, T7, T8 each at half thrust (2000 s); T6's run
# then a payload of mass +10 %, drag +50 % (4000 s). A tolerance
# is 1.5 x the parameter's largest deviation from the scaled nominal while it had not
# changed, where the gate is open after arming; the entries of A in one row and one
# thruster group (horizontal, vertical) share theirs (the runs fault 3 of the 8 symmetric
# thrusters). settle_time: the gate also waits this long after the detector was last
# unsettled (after a fault, parameters that did not change drift with the re-converging
# ones); the smallest of 0, 100, ..., 1000 s for which each faulted calibration run, held
# out of the tolerances, gets no report naming a parameter that had not changed (400 s:
# 14 of 327 reports of the T6 run wrong; 800 s: 1 of the T8 run's; 900 s: none).
# (Tolerances from the fault-free run alone are 2-5x tighter and reports name T7's column,
# driven alike, after the T5 fault.)
# The smallest isolable relative change of a parameter is its tolerance: 0.10-0.36 for the
# T5 column (a35, a45, a55: the fault is -0.5); for the payload's +20 % mass / +30 % drag,
# dq4 / dq5 (roll and pitch quadratic drag, barely excited at moderate roll and pitch
# rates: 0.60 / 1.07) are above, m55, m66, dl1, dq6 (0.22, 0.20, 0.26, 0.23) near.
isolation:
  method: relative
  eps: 0.05
  k_max: 20
  period: 10.0
  nominal: given
  latch_time: 1900.0
  rel_tol: 0.2
  zero_floor: 0.1
  gate: true
  gate_window: 50.0
  gate_rate_tol: 0.0012
  settle_time: 900.0
  rel_tols: {m11: 0.115, m22: 0.0863, m33: 0.062, m44: 0.16, m55: 0.22, m66: 0.195,
    dl1: 0.261, dl3: 0.0927, dl5: 0.179, dq1: 0.156, dq2: 0.107, dq3: 0.159, dq4: 0.603,
    dq5: 1.07, dq6: 0.23, net_weight: 0.144, moment_z: 0.176, a11: 0.135, a12: 0.135,
    a13: 0.135, a14: 0.135, a21: 0.0915, a22: 0.0915, a23: 0.0915, a24: 0.0915, a35: 0.0953,
    a36: 0.0953, a37: 0.0953, a38: 0.0953, a41: 0.332, a42: 0.332, a43: 0.332, a44: 0.332,
    a45: 0.172, a46: 0.172, a47: 0.172, a48: 0.172, a51: 0.234, a52: 0.234, a53: 0.234,
    a54: 0.234, a55: 0.364, a56: 0.364, a57: 0.364, a58: 0.364, a61: 0.219, a62: 0.219,
    a63: 0.219, a64: 0.219}
  zero_floors: {m12: 1.02, m13: 1.52, m14: 0.232, m15: 0.28, m16: 0.192, m23: 1.99,
    m24: 0.453, m25: 0.249, m26: 0.222, m34: 0.274, m35: 0.229, m36: 0.212, m45: 0.0445,
    m46: 0.0299, m56: 0.0312, dl2: 4.13, dl4: 0.416, dl6: 0.0745, moment_x: 0.042,
    moment_y: 0.045, a15: 0.155, a16: 0.155, a17: 0.155, a18: 0.155, a25: 0.144, a26: 0.144,
    a27: 0.144, a28: 0.144, a31: 0.0537, a32: 0.0537, a33: 0.0537, a34: 0.0537, a65: 0.0186,
    a66: 0.0186, a67: 0.0186, a68: 0.0186}
  average_window: 0.0
  persistence: 1

# Fixed-step RK3 at 0.1 s (the log period; ~10 steps per period of the fastest input,
# 5.9 rad/s, and ~35 of the roll/pitch oscillation): checked against error-controlled
# RK3 at accuracy 1e-3 on the first 2000 s: normalised parameter error at 500/1000/2000 s
# 0.1181/0.0552/0.0121 here, 0.1176/0.0549/0.0120 there, estimates within 0.2 %; 3x
# fewer derivative evaluations than error control at 1e-2 (same errors). The whole study
# at accuracy 1e-3 (3.5x slower): the same detection onsets, 440 of the 450 armed
# reports the same; the other 10 flip parameters at their tolerance (a17, a47, m22).
integrator:
  scheme: runge_kutta3
  accuracy: 0.01
  max_step_size: 0.1
  use_error_control: false
  min_step_size: 1.0e-6

estimator:
  method: nsaid

# Noise-free here; DVL grade: v: [0.01, 0.01, 0.01, 0.002, 0.002, 0.002] (m/s, rad/s).
sensors:
  seed: 1
  period: 0.1
  noise_std: {q: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0], v: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0]}
  bias: {q: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0], v: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0]}

current:
  velocity: [0.0, 0.0, 0.0]   # m/s, world x, y, z (NED)
  std: 0.0
  time_constant: 100.0
  seed: 1
