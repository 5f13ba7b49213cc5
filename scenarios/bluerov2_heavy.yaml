# DRAFT: the 6-DOF BlueROV2 Heavy study (fdi_drake/models/bluerov2_heavy, MODELS-6DOF.md).
# Inputs and gains chosen with tools/explore_bluerov2_study.py (a numba RK4 simulation of
# plant + NS-AID, no Drake): `python tools/explore_bluerov2_study.py` re-measures them,
# `--search` re-tunes the gains, `--noise 0.01 --noise-angular 0.002` adds DVL/gyro noise.
# The detection and isolation thresholds below are the 3-DOF study's, NOT yet calibrated
# for this vehicle.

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

# Thruster commands: a SUM of sinusoids per thruster (one Drake Sine per row, added):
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

# MB-FD (thresholds to calibrate for this vehicle).
detection:
  velocity_error_threshold: 0.02
  nominal_error_threshold: 0.05
  arm_time: 1500.0
  hold_time: 30.0
  statistic: instantaneous
  window: 5.0
  velocity_error_scale: [1.0, 1.0, 1.0, 1.0, 1.0, 1.0]
  nominal_error_scale: [1.0, 1.0, 1.0, 1.0, 1.0, 1.0]
  cusum_drift: 18.0
  cusum_cap: 2.0

# QS-FI (thresholds to calibrate for this vehicle).
isolation:
  method: relative
  eps: 0.05
  k_max: 5
  period: 10.0
  nominal: given
  latch_time: 1900.0
  rel_tol: 0.2
  zero_floor: 0.1
  gate: false
  gate_window: 50.0
  gate_rate_tol: 0.0005
  rel_tols: {}
  zero_floors: {}
  average_window: 0.0
  persistence: 1

integrator:
  scheme: runge_kutta3
  accuracy: 0.01
  max_step_size: 0.1
  use_error_control: true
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
