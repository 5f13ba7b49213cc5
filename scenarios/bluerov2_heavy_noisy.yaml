# The 6-DOF BlueROV2 Heavy study (scenarios/bluerov2_heavy.yaml: same faults, duration
# and integrator) measured by DVL-grade sensors: zero-order-held Gaussian noise on q and v
# (see `sensors`). For this noise NS-AID's laws are compensated for the noise's bias,
# with gains x0.3 and three more input rows (below); detection and isolation are
# re-calibrated for it.

name: bluerov2_heavy_noisy
model: bluerov2_heavy
duration: 6000.0        # s: convergence until 2000 s, then two faults 2000 s apart
log_period: 0.1
seed: 0

# Parameter overrides by name (the model's 85 parameter names).
true_parameters: {}     # on the published values (von Benzon et al. 2022)
initial_estimate: {}    # on the model's generic guess (rigid-body mass only, generic drag,
                        # neutral buoyancy, a rounded thruster layout at 80 % thrust)
nominal: {}

# NS-AID gains: the noise-free study's alpha, and its gammas x0.3. Each gamma is times
# the model's fixed per-parameter weight L^(2n) (L = 0.15 m, n the entry's rotational
# order), which makes eq. (33)'s Lyapunov function a relative error.
# velocity_noise_std: the laws are compensated for the mean bias of this noise in the
# measured v (fdi_drake.fdi.nsaid, `noise_compensated_rates`): the sensors' std. Without
# it the noise biases the estimate (products of the noisy v with dv and of dv with
# itself): normalised error 0.65 at 2000 s on the evaluation seed, 0.013 noise-free, and
# neither fault isolable. How the rest was chosen (tools/experiments/bluerov2_numba.py,
# plant and NS-AID in numba, noise of these stds, calibration seeds 1001-1002 only): with the
# compensation and the study's gains the estimate still wanders (error 0.04-0.3, one
# seed diverged in scale); gains x0.3 keep it within 0.03-0.11 from 2000 s; x0.15 is
# slower without being better at the fault.
gains:
  alpha: 0.27
  gamma_M: 145.8        # mass matrix, upper triangle (21)
  gamma_Dl: 1620.0      # linear drag (6)
  gamma_Dq: 121500.0    # quadratic drag (6): its regressor |v| v is ~0.01-0.1
  gamma_G: 4.05         # net weight and restoring moment (4)
  gamma_a: 0.12         # actuator matrix (48): its regressor f(xi) is ~1-10 N
  dead_zone: 0.0
  leakage: 0.0
  projection: false
  velocity_noise_std: [0.01, 0.01, 0.01, 0.002, 0.002, 0.002]   # = sensors.noise_std.v

# Thruster commands: a SUM of sinusoids per thruster (one Drake Sine of all 56 terms and a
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
# Rows 1-4 are the noise-free study's. At this noise row 4 alone no longer tells the four
# vertical thrusters' columns apart (a T5 fault moved the estimates of T8's a38 and a48
# by 0.2-0.3 as well), so rows 5-7 drive the vertical thrusters' other three patterns:
# row 5 the one in the null space of their Z, K and M (1, -1, -1, 1), slow; rows 6-7 the
# roll and pitch patterns (1, -1, 1, -1) and (1, 1, -1, -1), small and fast (3.9 and
# 4.5 rad/s, well above the roll/pitch resonance: at 2.5-3.1 rad/s roll reached 44 deg).
# Explorer, calibration seed 1002: 1000 s after T5's fault a35, a45, a55 are -0.47 to
# -0.52 from the latched nominal, every other entry of A within 0.06.
# Roll within [-33, 30] deg, pitch [-29, 23] deg before the first fault; up to 55 / 45
# deg after T5 loses half its thrust (the heave pattern then rolls and pitches the
# vehicle).
inputs:
  amplitude:
    - [-0.1, 0.1, 0.1, -0.1, 0.22, 0.22, 0.22, 0.22]
    - [0.05, 0.05, -0.05, -0.05, 0.0, 0.0, 0.0, 0.0]
    - [-0.05, 0.05, -0.05, 0.05, 0.0, 0.0, 0.0, 0.0]
    - [0.05, 0.05, 0.05, 0.05, 0.05, 0.05, 0.05, 0.05]
    - [0.0, 0.0, 0.0, 0.0, 0.1, -0.1, -0.1, 0.1]
    - [0.0, 0.0, 0.0, 0.0, 0.08, -0.08, 0.08, -0.08]
    - [0.0, 0.0, 0.0, 0.0, 0.08, 0.08, -0.08, -0.08]
  frequency:            # rad/s
    - [0.23, 0.23, 0.23, 0.23, 0.37, 0.37, 0.37, 0.37]
    - [0.61, 0.61, 0.61, 0.61, 0.61, 0.61, 0.61, 0.61]
    - [0.83, 0.83, 0.83, 0.83, 0.83, 0.83, 0.83, 0.83]
    - [2.9, 3.3, 3.7, 4.1, 4.3, 4.7, 5.3, 5.9]
    - [0.29, 0.29, 0.29, 0.29, 0.43, 0.43, 0.43, 0.43]
    - [3.9, 3.9, 3.9, 3.9, 3.9, 3.9, 3.9, 3.9]
    - [4.5, 4.5, 4.5, 4.5, 4.5, 4.5, 4.5, 4.5]
  phase:                # rad
    - [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
    - [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
    - [0.5, 0.5, 0.5, 0.5, 0.5, 0.5, 0.5, 0.5]
    - [0.0, 1.1, 2.3, 0.6, 1.9, 0.3, 2.8, 1.5]
    - [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
    - [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
    - [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]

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

# MB-FD on CUSUMs of the normalised residuals z = sum_i (r_i / s_i)^2 (mean 6 on noise
# alone over the 6 channels; drift 36 = 6 x that, as the 3-DOF noisy study's 18 = 6 x 3).
# Thresholds, per-channel scales, the isolation tolerances and the gate's rate from
#   fdi-drake calibrate scenarios/bluerov2_heavy_noisy.yaml --hours 5 --out \
#       docs/bluerov2/noisy/calibration            (in make calibrate-bluerov2)
# on fault-free runs with the calibration seeds 1001-1004 (never the evaluation seeds 1,
# 2). The velocity CUSUM never left 0 on them (its z of 6 channels has mean 6 on noise:
# P(z > 36) ~ 3e-6), so its threshold is the drift (fdi_drake.app.calibration).
detection:
  velocity_error_threshold: 36.0
  nominal_error_threshold: 581.2
  arm_time: 1500.0
  hold_time: 30.0
  statistic: cusum
  window: 5.0
  velocity_error_scale: [0.01494, 0.01538, 0.01591, 0.06869, 0.07608, 0.04133]
  nominal_error_scale: [0.01184, 0.01253, 0.01527, 0.02046, 0.02573, 0.00317]
  cusum_drift: 36.0
  cusum_cap: 2.0

# QS-FI: relative method behind the settling gate, as the noise-free study; the estimate
# averaged over 30 s and a result reported once 4 evaluations agree (the 3-DOF noisy
# study's choices, taken as they are). The nominal is NS-AID's own estimate latched at
# 1900 s, where the given nominal is non-zero (its zeros are structural: a thruster's
# missing force components, judged by their zero_floors): the estimate converges only to
# within the noise's spread of the truth, so it is compared with itself before the fault.
# Tolerances and gate rate: the same calibration (1.5 x the largest fault-free deviation
# from the latched nominal), run with rel_tols and zero_floors empty (the relative
# method's scale fit reads them; make calibrate-bluerov2 empties them first).
# after_detection: a fault set is reported only once the detector (calibrated to 0.01
# false alarms per hour) has raised an onset. Without it, on 10 evaluation seeds, two
# fault-free runs reported faults the detector never saw (dq3, poorly excited, wandering
# past its tolerance on seed 5: 103 of its 253 decided reports); switched on after that,
# so checked on fresh seeds 11-20 (fault-free: no false alarm, no wrong report; README).
isolation:
  method: relative
  eps: 0.05
  k_max: 20
  period: 10.0
  nominal: latched
  latch_time: 1900.0
  rel_tol: 0.2
  zero_floor: 0.1
  gate: true
  gate_window: 50.0
  gate_rate_tol: 0.00456
  rel_tols: {m11: 0.326, m22: 0.423, m33: 0.154, m44: 0.157, m55: 0.185, m66: 0.193,
    dl1: 0.744, dl3: 0.564, dl5: 0.235, dq1: 0.81, dq2: 0.591, dq3: 0.937,
    dq4: 0.276, dq5: 0.677, dq6: 0.179, net_weight: 1.21, moment_z: 0.113, a11: 0.134,
    a12: 0.158, a13: 0.132, a14: 0.154, a21: 0.212, a22: 0.198, a23: 0.14,
    a24: 0.171, a35: 0.145, a36: 0.133, a37: 0.158, a38: 0.125, a41: 0.223,
    a42: 0.235, a43: 0.207, a44: 0.254, a45: 0.108, a46: 0.109, a47: 0.105,
    a48: 0.0873, a51: 0.199, a52: 0.28, a53: 0.282, a54: 0.269, a55: 0.141,
    a56: 0.17, a57: 0.17, a58: 0.142, a61: 0.188, a62: 0.168, a63: 0.193,
    a64: 0.192}
  zero_floors: {m12: 5.65, m13: 4.7, m14: 0.638, m15: 0.652, m16: 0.583, m23: 4.91,
    m24: 0.695, m25: 0.567, m26: 0.678, m34: 0.768, m35: 0.759, m36: 0.713,
    m45: 0.0583, m46: 0.0727, m56: 0.0946, dl2: 17.1, dl4: 0.266, dl6: 0.233,
    moment_x: 0.087, moment_y: 0.086, a15: 0.144, a16: 0.14, a17: 0.166, a18: 0.177,
    a25: 0.165, a26: 0.14, a27: 0.146, a28: 0.183, a31: 0.162, a32: 0.197,
    a33: 0.141, a34: 0.203, a65: 0.0162, a66: 0.0134, a67: 0.0139, a68: 0.0152}
  average_window: 30.0
  persistence: 4
  after_detection: true   # QS-FI triggered by MB-FD (see the comment above)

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

estimator:
  method: nsaid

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
