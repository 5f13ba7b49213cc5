# "A real vehicle": the BlueROV2 Heavy noisy study (scenarios/bluerov2_heavy_noisy.yaml:
# same inputs, gains, faults, DVL-grade sensors) on a plant that is not its model, as
# real vehicles are (issue 16): thrusters that lag their commands by 0.15 s and push 0.8 x
# as hard in reverse, a 0.2 m/s current with Gauss-Markov gusts. The FDI starts from a
# datasheet lag 20 % off the plant's (0.18 s) and is told the one identified from the
# vehicle's first healthy log (0.148 s: `fdi-drake identify-lag`), models forward and
# reverse thrust separately (actuator.asymmetric: 48 reverse coefficients
# a<row><thruster>_rev), reads
# the DVL's water track (sensors.water_track), holds m11 (the free scale of
# W theta = 0: gains.hold_scale), and is calibrated on the vehicle's own healthy logs
# only: the nominal is the identified healthy model (`nominal:`), detection and isolation
# settings from the same logs (`make calibrate-real-bluerov2`), the settle time from its
# identified twin (`make twin-isolation-real-bluerov2`).

name: bluerov2_heavy_real
model: bluerov2_heavy
duration: 6000.0        # s: convergence until 2000 s, then two faults 2000 s apart
log_period: 0.1
seed: 0

# Parameter overrides by name (the model's 85 parameter names).
true_parameters: {}     # on the published values (von Benzon et al. 2022)
initial_estimate: {}    # on the model's generic guess (rigid-body mass only, generic drag,
                        # neutral buoyancy, a rounded thruster layout at 80 % thrust)
nominal: {m11: 19.86, m12: 0.0, m13: 0.0, m14: 0.0, m15: 0.0, m16: 0.0, m22: 21.0627, m23: 0.0,
      m24: 0.0, m25: 0.0, m26: 0.0, m33: 33.9475, m34: 0.0, m35: 0.0, m36: 0.0, m44: 0.572061,
      m45: 0.0, m46: 0.0, m55: 0.471123, m56: 0.0, m66: 0.7527, dl1: 16.1406, dl2: 0.0,
      dl3: 35.2588, dl4: 0.0, dl5: 0.994295, dl6: 0.0, dq1: 137.166, dq2: 227.348, dq3: 196.785,
      dq4: 1.5294, dq5: 0.713125, dq6: 1.7781, net_weight: 0.94883, moment_x: 0.0, moment_y: 0.0,
      moment_z: 1.52899, a11: 0.780274, a12: 0.754568, a13: -0.800619, a14: -0.793675,
      a15: 0.0, a16: 0.0, a17: 0.0, a18: 0.0, a21: -0.759026, a22: 0.798372, a23: -0.76556,
      a24: 0.802638, a25: 0.0, a26: 0.0, a27: 0.0, a28: 0.0, a31: 0.0, a32: 0.0, a33: 0.0,
      a34: 0.0, a35: -1.0394, a36: -1.053, a37: -1.04619, a38: -1.0413, a41: 0.0845717,
      a42: -0.0848603, a43: 0.08595, a44: -0.080287, a45: -0.286484, a46: 0.28319, a47: -0.284174,
      a48: 0.281972, a51: 0.0805344, a52: 0.0760992, a53: -0.076505, a54: -0.0740402,
      a55: 0.158251, a56: 0.158058, a57: -0.157673, a58: -0.159176, a61: -0.225582, a62: 0.22526,
      a63: 0.225793, a64: -0.21835, a65: 0.0, a66: 0.0, a67: 0.0, a68: 0.0, a11_rev: 0.559768,
      a12_rev: 0.579424, a13_rev: -0.629513, a14_rev: -0.625335, a15_rev: 0.0, a16_rev: 0.0,
      a17_rev: 0.0, a18_rev: 0.0, a21_rev: -0.652389, a22_rev: 0.657259, a23_rev: -0.651481,
      a24_rev: 0.651406, a25_rev: 0.0, a26_rev: 0.0, a27_rev: 0.0, a28_rev: 0.0, a31_rev: 0.0,
      a32_rev: 0.0, a33_rev: 0.0, a34_rev: 0.0, a35_rev: -0.846295, a36_rev: -0.86565,
      a37_rev: -0.834767, a38_rev: -0.840436, a41_rev: 0.060998, a42_rev: -0.0591273,
      a43_rev: 0.0640303, a44_rev: -0.0592758, a45_rev: -0.227421, a46_rev: 0.224688,
      a47_rev: -0.223415, a48_rev: 0.223846, a51_rev: 0.0578795, a52_rev: 0.056305, a53_rev: -0.0617967,
      a54_rev: -0.0618778, a55_rev: 0.126274, a56_rev: 0.125183, a57_rev: -0.12595, a58_rev: -0.126006,
      a61_rev: -0.197661, a62_rev: 0.199592, a63_rev: 0.198289, a64_rev: -0.203021, a65_rev: 0.0,
      a66_rev: 0.0, a67_rev: 0.0, a68_rev: 0.0}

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
  hold_scale: true      # m11 held at its initial estimate (the scale)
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
# alone over the 6 channels; drift 36 = 6 x that). Thresholds, channel scales and the
# nominal above from the vehicle's healthy logs alone: 4 fault-free trial runs of
# calibration seeds 1001-1004 exported as CSV (make real-logs-bluerov2), the lag
# identified from the first (0.148 s), then `fdi-drake calibrate --logs --arm-time auto`
# (make calibrate-real-bluerov2: docs/real/bluerov2/calibration/calibration.yaml, pasted
# here). Every estimate settled by 500 s in the logs, so the arm time stays the
# scenario's 1500 s. The velocity CUSUM was above 0 in 1 of the 60 blocks (largest
# 2.725), too sparse to fit: its threshold is the Gumbel fit's 0.01 per hour for the same
# CUSUM at 0.694 x its drift, which bounds it (1.2 x 2.725 = 3.27 gave 0.43 false alarms
# per hour); the nominal error's the Gumbel fit's 0.01 per hour (5 h show only 0.6 per
# hour).
detection:
  velocity_error_threshold: 48.44
  nominal_error_threshold: 505.2
  arm_time: 1500.0
  hold_time: 30.0
  statistic: cusum
  window: 5.0
  velocity_error_scale: [0.01639, 0.01674, 0.01594, 0.07793, 0.08158, 0.0563]
  nominal_error_scale: [0.01395, 0.01513, 0.01589, 0.1006, 0.09517, 0.1298]
  cusum_drift: 36.0
  cusum_cap: 2.0

# QS-FI: relative method behind the settling gate, as the noise-free study; the estimate
# averaged over 30 s and a result reported once 4 evaluations agree (the 3-DOF noisy
# study's choices, taken as they are), compared with the identified nominal above (its
# zeros are structural: a thruster's missing force components, judged by zero_floors).
# The gate's rate and per-parameter tolerances (1.5 x the largest deviation from the
# nominal, at each group's scale) from the healthy logs, or from the identified twin's
# runs with the noisy study's cases (T6 with a payload, T7, T8) where those are larger,
# and the settle time from the same twin runs (make twin-isolation-real-bluerov2:
# docs/real/bluerov2/twin_isolation/calibration.yaml, pasted here).
# after_detection: a fault set is reported only once the detector has raised an onset
# (the noisy study's reason: dq3, poorly excited, wanders past its tolerance).
isolation:
  method: relative
  eps: 0.05
  k_max: 20
  period: 10.0
  nominal: given         # the identified healthy model (nominal: above)
  latch_time: 1900.0
  rel_tol: 0.2
  zero_floor: 0.1
  # One scale per group of equations (surge, sway, heave, roll with pitch, yaw:
  # VehicleModel.dof_blocks), not one for all: W theta = 0 ties the groups' scales to the
  # held m11 only through C(v) v and zero off-diagonal mass entries, so after the payload
  # each group's entries move together but catch up with m11 over thousands of seconds,
  # which one scale reads as faults of the thrusters. Chosen on seeds 21-25 (replays, not
  # evaluation seeds), the tolerances then re-calibrated per group from the same healthy
  # logs (docs/plant-mismatch.md).
  scales: per_dof
  gate: true
  gate_window: 50.0
  gate_rate_tol: 0.00582
  settle_time: 200.0    # s; the gate stays shut this long after the detector's last onset
  # A thruster is named only when at least 2 of its 12 coefficients are out of
  # tolerance: a thruster's fault moves its whole column of A, so one entry alone (a12
  # or a31_rev for a few hundred seconds after the payload, while NS-AID re-converges) is
  # that entry's estimation error. Not tuned: the least evidence a column can give;
  # looked at on seeds 21-24 (not evaluation seeds; docs/plant-mismatch.md).
  thruster_min_parameters: 2
  # The same for the hull's drag (12 coefficients): a payload or a changed shape moves
  # several at once, while one alone (dq4 for about 800 s after T5, while a45
  # re-converges on little |p|p excitation) is another part's fault taken up by it. On
  # seeds 21-24: wrong reports after T5 30 of 588 -> 0 of 623, the payload's last
  # report still exact on 4 of 4; 3 loses the payload's drag (docs/plant-mismatch.md).
  component_min_parameters: {drag: 2}
  rel_tols: {m11: 0.127, m22: 0.201, m33: 0.191, m44: 0.147, m55: 0.162, m66: 0.197,
      dl1: 0.63, dl3: 0.426, dl5: 0.243, dq1: 0.744, dq2: 0.611, dq3: 0.672, dq4: 0.191,
      dq5: 0.564, dq6: 0.156, net_weight: 0.7, moment_z: 0.141, a11: 0.127, a12: 0.14,
      a13: 0.144, a14: 0.211, a21: 0.129, a22: 0.143, a23: 0.157, a24: 0.137, a35: 0.162,
      a36: 0.141, a37: 0.179, a38: 0.158, a41: 0.153, a42: 0.218, a43: 0.175, a44: 0.234,
      a45: 0.111, a46: 0.119, a47: 0.118, a48: 0.104, a51: 0.177, a52: 0.241, a53: 0.26,
      a54: 0.335, a55: 0.152, a56: 0.162, a57: 0.165, a58: 0.138, a61: 0.149, a62: 0.19,
      a63: 0.164, a64: 0.173, a11_rev: 0.26, a12_rev: 0.161, a13_rev: 0.19, a14_rev: 0.167,
      a21_rev: 0.163, a22_rev: 0.143, a23_rev: 0.194, a24_rev: 0.178, a35_rev: 0.188,
      a36_rev: 0.182, a37_rev: 0.222, a38_rev: 0.223, a41_rev: 0.279, a42_rev: 0.254,
      a43_rev: 0.196, a44_rev: 0.296, a45_rev: 0.137, a46_rev: 0.164, a47_rev: 0.139,
      a48_rev: 0.137, a51_rev: 0.214, a52_rev: 0.361, a53_rev: 0.32, a54_rev: 0.26,
      a55_rev: 0.167, a56_rev: 0.166, a57_rev: 0.15, a58_rev: 0.143, a61_rev: 0.14,
      a62_rev: 0.103, a63_rev: 0.119, a64_rev: 0.24}
  zero_floors: {m12: 6.02, m13: 5.99, m14: 0.954, m15: 1.37, m16: 1.44, m23: 7.32,
      m24: 1.15, m25: 0.936, m26: 1.08, m34: 1.3, m35: 1.17, m36: 1.19, m45: 0.131,
      m46: 0.18, m56: 0.196, dl2: 40.0, dl4: 0.699, dl6: 0.748, moment_x: 0.159,
      moment_y: 0.161, a15: 0.263, a16: 0.255, a17: 0.263, a18: 0.279, a25: 0.265,
      a26: 0.342, a27: 0.278, a28: 0.275, a31: 0.248, a32: 0.296, a33: 0.337, a34: 0.265,
      a65: 0.0345, a66: 0.0465, a67: 0.0401, a68: 0.0374, a15_rev: 0.271, a16_rev: 0.289,
      a17_rev: 0.276, a18_rev: 0.255, a25_rev: 0.411, a26_rev: 0.396, a27_rev: 0.327,
      a28_rev: 0.409, a31_rev: 0.248, a32_rev: 0.32, a33_rev: 0.325, a34_rev: 0.251,
      a65_rev: 0.0342, a66_rev: 0.0406, a67_rev: 0.0432, a68_rev: 0.0276}
  average_window: 30.0
  persistence: 4
  after_detection: true   # QS-FI triggered by MB-FD (see the comment above)

# Error-controlled RK3 (accuracy 1e-2, steps up to 0.1 s). The noisy study's fixed step of
# 0.1 s is not enough here: on this plant NS-AID's start (dv up to ~1.4 in the first
# 100 s, from the generic initial estimate) blew up on 3 of evaluation seeds 1-10 and on
# calibration seed 1004 in the first 300 s (|dv| to 28-590, theta_hat to 2e4-1e6; a fixed
# 0.05 s step too, on 1004); error control kept all 11 bounded (|dv| <= 1.66, |theta_hat|
# <= 494), at about 3x the cost.
integrator:
  scheme: runge_kutta3
  accuracy: 0.01
  max_step_size: 0.1
  use_error_control: true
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
  water_track: true     # the DVL's water track too: the drag on the velocity through the water

# 0.2 m/s along world x with Gauss-Markov gusts of 0.03 m/s (correlation time 60 s).
current:
  velocity: [0.2, 0.0, 0.0]   # m/s, world x, y, z (NED)
  std: 0.03
  time_constant: 60.0
  seed: 1

# The vehicle as it is (the FDI knows none of this; it sees the commands as sent).
plant:
  thruster_time_constant: [0.15]  # s, every thruster
  reverse_thrust_ratio: [0.8]     # a negative command: 0.8 x the T200 curve

# What the FDI knows of its actuators.
actuator:
  time_constant: [0.148]          # s: identified from the first healthy log (the datasheet's 0.18 s, 20 % off the plant's, told the FDI to identify it)
  asymmetric: true                # forward and reverse coefficients, both estimated
