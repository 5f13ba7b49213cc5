# The paper's 3-DOF UUV study, every knob written out with its default value.
# Load with fdi_drake.config.scenario.load_scenario(); every field is optional, and an
# empty file gives exactly this study (minus the faults below).

name: paper_3dof
model: uuv3dof          # the vehicle model (`fdi-drake models` lists them); the default
duration: 3600.0        # s, simulated time
log_period: 0.1         # s, sampling period of the logs
seed: 0                 # for reproducibility of any random parts

# Parameter overrides by name (the model's parameter_names; for the 3-DOF
# fdi_drake.models.uuv3dof.parameters.PARAMETER_NAMES):
true_parameters: {}     # on the model's theta_true (3-DOF: PAPER_TRUE; the plant before any fault)
initial_estimate: {}    # on its theta_initial_estimate (the estimator's start)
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
  velocity_noise_std: []  # per v channel: compensate the laws for this noise's bias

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

# MB-FD: model-based fault detection.
detection:
  velocity_error_threshold: 0.02   # on ||dv||
  nominal_error_threshold: 0.05    # on ||dv_nominal||
  arm_time: 600.0                  # s; detections are only reported after this
  hold_time: 30.0                  # s; an alarm ends after its signal stayed under threshold this long
  nominal: given                   # given | latched: the nominal observer's parameters (latched: the estimate at arm_time)
  statistic: instantaneous         # instantaneous | rms | cusum: what is thresholded
  window: 5.0                      # s; the rms statistic's window
  velocity_error_scale: [1.0, 1.0, 1.0]  # rms/cusum: per-channel noise levels (calibrate)
  nominal_error_scale: [1.0, 1.0, 1.0]
  cusum_drift: 18.0                # cusum: subtracted per sample from the normalised square
  cusum_cap: 2.0                   # cusum: held at most this x its threshold

# QS-FI: quotient-space fault isolation (Algorithms 1-2).
isolation:
  method: exhaustive    # exhaustive | fast | relative
  eps: 0.05
  k_max: 5
  period: 10.0          # s; evaluations at t = period, 2 period, ...
  nominal: given        # given (the nominal above) | latched (theta_hat at latch_time)
  latch_time: 1000.0    # s; used with nominal: latched
  rel_tol: 0.2          # relative method: tolerance on each non-zero parameter
  zero_floor: 0.1       # relative method: bound for zero nominals, x typical size
  gate: false           # report only while the estimator is settled
  gate_window: 50.0     # s
  gate_rate_tol: 0.0005 # 1/s: max rate of the estimate's direction over the window
  settle_time: 0.0      # s; the gate also waits this long after the detector's last onset
  rel_tols: {}          # relative method: per-parameter tolerances (calibrate)
  zero_floors: {}       # ... for the zero nominals
  average_window: 0.0   # s; > 0: isolate the estimate averaged over this long
  persistence: 1        # report a result once this many consecutive evaluations agree
  after_detection: false  # true: a fault set only once the detector raised an onset
  from_arming: false      # true: undecided until the detector has armed

# Drake simulator settings (integration_scheme as in SimulatorConfig).
integrator:
  scheme: runge_kutta3  # e.g. runge_kutta2, runge_kutta3, runge_kutta5, radau3, implicit_euler
  accuracy: 0.01        # Drake default 1e-4 gives the same flags and detections, 4x slower
  max_step_size: 0.1    # s
  use_error_control: true
  min_step_size: 1.0e-6  # s; error control asking for less stops the run (it diverged)

# Parameter estimator: nsaid (the paper's NS-AID) | rls | ekf (baselines; README).
estimator:
  method: nsaid
  fixed_parameter: m11        # rls/ekf: held at its initial estimate (the scale)
  pitch_fixed_parameter: m33  # rls/ekf: ... and the pitch row's own scale
  sample_period: 0.1          # s; rls/ekf update period
  initial_covariance: 100.0   # rls: P(0) = this x identity
  forgetting_factor: 0.995    # rls: per update
  filter_bandwidth: 1.0       # rad/s; rls: regressor filter lambda / (s + lambda)
  initial_parameter_variance: 0.01  # ekf
  process_noise_v: 0.01       # ekf: m/s per update
  process_noise_theta: 0.003  # ekf: per update
  measurement_noise_std: []   # ekf: empty = the sensors' v noise (else 1e-3)

# What the FDI systems measure; all zero = the plant's exact q and v.
sensors:
  seed: 1
  period: 0.1           # s; noise drawn and held this long
  noise_std: {q: [0.0, 0.0, 0.0], v: [0.0, 0.0, 0.0]}  # x, z, pitch; surge, heave, pitch rate
  bias: {q: [0.0, 0.0, 0.0], v: [0.0, 0.0, 0.0]}

# Ocean current (world x, z), unknown to the FDI; all zero = still water.
current:
  velocity: [0.0, 0.0]  # m/s, constant part
  std: 0.0              # m/s, stationary std of the Gauss-Markov part
  time_constant: 100.0  # s
  seed: 1
