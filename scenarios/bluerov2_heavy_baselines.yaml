# NS-AID, RLS and EKF side by side on the BlueROV2 Heavy at DVL-grade noise
# (`make baselines-bluerov2`, README "The 6-DOF study"): scenarios/bluerov2_heavy_noisy.yaml
# shortened to 1800 s with only its first fault (T5 at half thrust, at 1200 s), armed from
# 900 s. The detection and isolation settings below are placeholders (the noisy study's,
# fitted to NS-AID on 6000 s runs): the target re-calibrates them for each estimator on
# fault-free calibration seeds 1001.. (`fdi-drake calibrate`, into
# docs/bluerov2/baselines/<estimator>/calibration) and evaluates on seeds 1..N.
name: bluerov2_heavy_baselines
model: bluerov2_heavy
duration: 1800.0        # s: fault at 1200 s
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
  - time: 1200.0
    scale: {a15: 0.5, a25: 0.5, a35: 0.5, a45: 0.5, a55: 0.5, a65: 0.5}
    offset: {}
    ramp: 0.0

# MB-FD on CUSUMs of the normalised residuals z = sum_i (r_i / s_i)^2 (mean 6 on noise
# alone over the 6 channels). Drift 18 = 3 x that, not the noisy study's 36: on these
# 1800 s runs NS-AID's z never exceeded 36 on calibration seeds 1001-1002, so its
# velocity statistic stayed 0 and left the calibration nothing to fit (threshold 0).
# Thresholds, per-channel scales, the isolation tolerances and the gate's rate from
#   fdi-drake calibrate scenarios/bluerov2_heavy_noisy.yaml --hours 2.5 --out \
#       docs/bluerov2/noisy/calibration            (in make calibrate-bluerov2)
# on fault-free runs with the calibration seeds 1001.. (never the evaluation seed 1).
detection:
  velocity_error_threshold: 7.524
  nominal_error_threshold: 654.4
  arm_time: 900.0
  hold_time: 30.0
  statistic: cusum
  window: 5.0
  velocity_error_scale: [0.01808, 0.01836, 0.02186, 0.07661, 0.0765, 0.04317]
  nominal_error_scale: [0.01141, 0.01122, 0.01436, 0.01702, 0.02222, 0.00315]
  cusum_drift: 18.0
  cusum_cap: 2.0

# QS-FI: relative method behind the settling gate, as the noise-free study; the estimate
# averaged over 30 s and a result reported once 4 evaluations agree (the 3-DOF noisy
# study's choices, taken as they are). Tolerances and gate rate: the same calibration
# (1.5 x the largest fault-free deviation). At this noise they are 0.3-2.5 for most
# non-zero parameters (a35: 1.07, a55: 0.57, m11: 0.77, dq1: 2.5): NS-AID's estimate is
# biased by the noise in the measured v its regressor is built from (products such as
# |v| v and the Coriolis terms; the normalised parameter error is 0.65 at 2000 s on the
# evaluation seed, 0.013 noise-free), so neither fault is isolable here; detection works
# (docs/bluerov2/README-section.md). A dead zone (gains.dead_zone 0.02 or 0.04 m/s, tried
# on calibration seed 1001, fault-free) leaves the error at 0.38 / 0.31 at 2000 s: not used.
isolation:
  method: relative
  eps: 0.05
  k_max: 20
  period: 10.0
  nominal: given
  latch_time: 800.0
  rel_tol: 0.2
  zero_floor: 0.1
  gate: true
  gate_window: 50.0
  gate_rate_tol: 0.0337
  rel_tols: {m11: 0.771, m22: 0.772, m33: 0.686, m44: 0.45, m55: 0.667, m66: 0.283, dl1: 1.27,
    dl3: 1.32, dl5: 0.648, dq1: 2.52, dq2: 1.85, dq3: 2.17, dq4: 0.645, dq5: 1.52,
    dq6: 0.272, net_weight: 1.59, moment_z: 0.518, a11: 0.833, a12: 0.94, a13: 0.969,
    a14: 0.963, a21: 1.03, a22: 0.915, a23: 0.926, a24: 0.994, a35: 1.07, a36: 0.94,
    a37: 0.903, a38: 0.905, a41: 0.563, a42: 0.844, a43: 0.526, a44: 0.618, a45: 0.152,
    a46: 0.192, a47: 0.26, a48: 0.294, a51: 0.612, a52: 0.633, a53: 0.469, a54: 0.609,
    a55: 0.571, a56: 0.537, a57: 0.505, a58: 0.605, a61: 0.144, a62: 0.157, a63: 0.225,
    a64: 0.183}
  zero_floors: {m12: 5.82, m13: 5.89, m14: 0.993, m15: 1.25, m16: 1.39, m23: 7.64, m24: 1.46,
    m25: 1.17, m26: 1.06, m34: 1.33, m35: 1.22, m36: 1.25, m45: 0.164, m46: 0.164,
    m56: 0.157, dl2: 27.1, dl4: 0.612, dl6: 0.289, moment_x: 0.138, moment_y: 0.136,
    a15: 0.371, a16: 0.238, a17: 0.348, a18: 0.307, a25: 0.245, a26: 0.234, a27: 0.2,
    a28: 0.18, a31: 0.358, a32: 0.291, a33: 0.541, a34: 0.565, a65: 0.0457,
    a66: 0.0439, a67: 0.0491, a68: 0.0569}
  average_window: 30.0
  persistence: 4

# Fixed-step RK3 at 0.1 s (the log period; ~10 steps per period of the fastest input,
# 5.9 rad/s, and ~35 of the roll/pitch oscillation): checked against error-controlled
# RK3 at accuracy 1e-3 on the first 2000 s: normalised parameter error at 500/1000/2000 s
# 0.1181/0.0552/0.0121 here, 0.1176/0.0549/0.0120 there, estimates within 0.2 %; 3x
# fewer derivative evaluations than error control at 1e-2 (same errors).
integrator:
  scheme: runge_kutta3
  accuracy: 0.01
  max_step_size: 0.1
  use_error_control: false
  min_step_size: 1.0e-6

# The make target sets method to each of nsaid, rls, ekf. The EKF's covariance is relative
# to each parameter's size (they span 0.01 to 400 here; the absolute defaults are for the
# 3-DOF's unit-size parameters): P(0)_ii = (r s_i)^2, random walk q s_i per update.
estimator:
  method: nsaid
  parameter_std_relative: 0.5
  process_noise_theta_relative: 3.0e-5

# DVL grade: velocity 0.01 m/s (DVL), angular rates 0.002 rad/s (gyro); position 0.02 m
# (USBL / depth sensor), attitude quaternion components 0.001 (~2 mrad, an AHRS).
sensors:
  seed: 1
  period: 0.1
  noise_std:
    q: [0.02, 0.02, 0.02, 0.001, 0.001, 0.001, 0.001]
    v: [0.01, 0.01, 0.01, 0.002, 0.002, 0.002]
  bias: {q: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0], v: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0]}

current:
  velocity: [0.0, 0.0, 0.0]   # m/s, world x, y, z (NED)
  std: 0.0
  time_constant: 100.0
  seed: 1
