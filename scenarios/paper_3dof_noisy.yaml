# The paper's 3-DOF UUV study (scenarios/paper_3dof.yaml: same faults, every knob
# written out) measured by DVL-grade sensors: zero-order-held Gaussian noise on q and v.
# Still water (no current). Load with fdi_drake.scenario.load_scenario().

name: paper_3dof_noisy
duration: 3600.0        # s, simulated time
log_period: 0.1         # s, sampling period of the logs
seed: 0                 # for reproducibility of any random parts

# Parameter overrides by name (see fdi_drake.parameters.PARAMETER_NAMES):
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

# MB-FD: model-based fault detection. These are still the noise-free defaults: the
# thresholds, arming time and statistic for this noise come from calibration on noisy
# fault-free runs and will be filled in from it.
detection:
  velocity_error_threshold: 0.02   # on ||dv||
  nominal_error_threshold: 0.05    # on ||dv_nominal||
  arm_time: 600.0                  # s; detections are only reported after this
  hold_time: 30.0                  # s; an alarm ends after its signal stayed under threshold this long
  statistic: instantaneous         # instantaneous | rms | cusum: what is thresholded
  window: 5.0                      # s; the rms statistic's window

# QS-FI: quotient-space fault isolation (Algorithms 1-2). Defaults as well, until
# calibration.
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
