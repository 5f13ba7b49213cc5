# The paper's 3-DOF UUV study (scenarios/paper_3dof.yaml: same faults, every knob
# written out) measured by DVL-grade sensors: zero-order-held Gaussian noise on q and v.
# Still water (no current). Load with fdi_drake.config.scenario.load_scenario().

name: paper_3dof_noisy
duration: 3600.0        # s, simulated time
log_period: 0.1         # s, sampling period of the logs
seed: 0                 # for reproducibility of any random parts

# Parameter overrides by name (see fdi_drake.models.uuv3dof.parameters.PARAMETER_NAMES):
true_parameters: {}     # on parameters.PAPER_TRUE (the plant before any fault)
initial_estimate: {}    # on parameters.PAPER_INITIAL_ESTIMATE (the estimator's start)
nominal: {}             # on the true parameters (the fault-free reference for FDI)

# NS-AID gains, paper Sec. V-C.
gains:
  alpha: 1.0
  gamma_M: 1.0          # mass block
  gamma_D1: 20.0        # drag matrix D1 (weighted by |surge|)
  gamma_D2: 30.0        # drag matrix D2 (weighted by |heave|)
  gamma_D3: 40.0        # drag matrix D3 (weighted by |pitch rate|)
  gamma_G: 1.0          # gravity / buoyancy
  gamma_a: 50.0         # actuator matrix A
  dead_zone: 0.0        # m/s; robust adaptation: theta_hat stops while ||dv|| is below this
  leakage: 0.0          # 1/s; robust adaptation: pull towards the scaled initial estimate
  projection: false     # robust adaptation: keep the mass and drag diagonals >= 0

# Thruster commands xi_j(t) = amplitude_j * sin(frequency_j * t + phase_j), j = 1..3.
inputs:
  amplitude: [1.0, 1.0, 1.0]
  frequency: [0.7, 1.1, 2.0]                             # rad/s
  phase: [0.0, -0.7853981633974483, -1.0471975511965976]  # rad: 0, -pi/4, -pi/3

# Faults: at `time` (s) the named true parameters are multiplied by `scale` and/or
# shifted by `offset`; `ramp` > 0 spreads the change linearly over that many seconds.
faults:
  # Thruster 1 loses half its effectiveness.
  - time: 1200.0
    scale: {a11: 0.5, a21: 0.5, a31: 0.5}
    offset: {}
    ramp: 0.0
  # Quadratic drag grows by 50 %.
  - time: 2400.0
    scale: {d2_11: 1.5, d2_12: 1.5, d2_13: 1.5, d2_22: 1.5, d2_23: 1.5, d2_33: 1.5}
    offset: {}
    ramp: 0.0

# MB-FD: model-based fault detection, calibrated for this noise. The thresholds, the
# per-channel noise levels and (below) the isolation tolerances and gate rate come from
#   fdi-drake calibrate scenarios/paper_3dof_noisy.yaml --hours 10 \
#       --false-alarms-per-hour 0.01 --out docs/noisy/calibration
# on 12 fault-free runs with the calibration seeds 1001..1012 (make calibrate), never the
# evaluation seeds 1..N of the Monte Carlo study: docs/noisy/calibration/calibration.yaml.
detection:
  velocity_error_threshold: 93.47  # on the velocity-error CUSUM
  nominal_error_threshold: 268.1   # on the nominal-error CUSUM (per channel)
  arm_time: 600.0                  # s; detections are only reported after this
  hold_time: 30.0                  # s; an alarm ends after its signal stayed under threshold this long
  statistic: cusum                 # instantaneous | rms | cusum: what is thresholded
  window: 5.0                      # s; the rms statistic's window (unused by cusum)
  velocity_error_scale: [0.01309, 0.01338, 0.007929]  # per-channel noise levels of dv
  nominal_error_scale: [0.008573, 0.0082, 0.00649]    # ... and of dv_nominal
  cusum_drift: 18.0                # subtracted per sample from the normalised square
  cusum_cap: 2.0                   # the CUSUM is held at most this x its threshold

# QS-FI: the relative method behind the settling gate, with per-parameter tolerances
# of 1.5 x the largest fault-free deviation seen in calibration (the smallest change of
# each parameter that can be isolated at this noise) and the gate's rate from the same
# runs; the estimate is averaged over 30 s before it is isolated, and a result is only
# reported once 4 consecutive evaluations agree: on faulty runs of the calibration seeds
# 1001-1004 the smallest persistence without a wrong report is 2, doubled for margin.
isolation:
  method: relative      # exhaustive | fast | relative
  eps: 0.05
  k_max: 5
  period: 10.0          # s; evaluations at t = period, 2 period, ...
  nominal: given        # given (the nominal above) | latched (theta_hat at latch_time)
  latch_time: 1000.0    # s; used with nominal: latched
  rel_tol: 0.2          # relative method: tolerance of parameters not in rel_tols
  zero_floor: 0.1       # relative method: bound for zero nominals not in zero_floors
  gate: true            # report only while the estimator is settled
  gate_window: 50.0     # s
  gate_rate_tol: 0.000811  # 1/s: max rate of the estimate's direction over the window
  average_window: 30.0  # s; isolate the estimate averaged over this long
  persistence: 4        # report a result once 4 consecutive evaluations agree (40 s)
  rel_tols: {m11: 0.119, m22: 0.13, m33: 0.178, d1_11: 0.213, d1_22: 0.218, d1_33: 0.179,
    d2_11: 0.183, d2_22: 0.17, d2_33: 0.196, d3_11: 0.172, d3_22: 0.169, d3_33: 0.18,
    net_weight: 0.342, buoy_x: 0.159, buoy_z: 0.163, a11: 0.13, a12: 0.138, a23: 0.14,
    a31: 0.193, a32: 0.17, a33: 0.168}
  zero_floors: {m12: 0.0214, d1_12: 0.0956, d1_13: 0.0957, d1_23: 0.0845, d2_12: 0.116,
    d2_13: 0.134, d2_23: 0.109, d3_12: 0.167, d3_13: 0.116, d3_23: 0.129, a13: 0.136,
    a21: 0.151, a22: 0.14}

# Drake simulator settings (integration_scheme as in SimulatorConfig).
integrator:
  scheme: runge_kutta3  # e.g. runge_kutta2, runge_kutta3, runge_kutta5, radau3, implicit_euler
  accuracy: 0.01        # Drake default 1e-4 gives the same flags and detections, 4x slower
  max_step_size: 0.1    # s
  use_error_control: true
  min_step_size: 1.0e-6  # s; error control asking for less stops the run (it diverged)

# Which parameter estimator feeds the detector and the isolator.
estimator:
  method: nsaid         # nsaid | rls | ekf

# What the FDI systems measure: q and v plus Gaussian noise drawn every `period` s and
# held in between, plus a constant bias. DVL-grade: 5 cm in position, 2 mrad in pitch,
# 5 mm/s in velocity, 2 mrad/s in pitch rate.
sensors:
  seed: 1               # same seed, same noise bit for bit
  period: 0.1           # s
  noise_std:
    q: [0.05, 0.05, 0.002]    # x (m), z (m), pitch (rad)
    v: [0.005, 0.005, 0.002]  # surge (m/s), heave (m/s), pitch rate (rad/s)
  bias:
    q: [0.0, 0.0, 0.0]
    v: [0.0, 0.0, 0.0]

# Ocean current (world frame x, z): none here. velocity: [0.1, 0.0], std: 0.02 would add
# a 0.1 m/s current with a Gauss-Markov part (correlation time time_constant).
current:
  velocity: [0.0, 0.0]  # m/s
  std: 0.0              # m/s, per component
  time_constant: 100.0  # s
  seed: 1
