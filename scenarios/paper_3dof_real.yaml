# "A real vehicle": the paper's 3-DOF UUV study (scenarios/paper_3dof_noisy.yaml: same
# inputs, faults, DVL-grade sensors) on a plant that is not its model, as real vehicles
# are (issue 16): thrusters that lag their commands by 0.15 s and push 0.8 x as hard in
# reverse, a 0.2 m/s current with Gauss-Markov gusts. The FDI starts from a lag 20 % off
# the plant's (0.18 s, a datasheet value) and is told the one identified from the
# vehicle's first healthy log (0.148 s: `fdi-drake identify-lag`), models forward and
# reverse thrust separately (actuator.asymmetric), reads the DVL's water track
# (sensors.water_track), holds the free scale of W theta = 0 (gains.hold_scale), and is
# calibrated on the vehicle's own healthy logs only (the lag, detection, isolation and
# nominal below: `make calibrate-real-3dof`).

name: paper_3dof_real
duration: 3600.0        # s, simulated time
log_period: 0.1         # s, sampling period of the logs
seed: 0                 # for reproducibility of any random parts

# Parameter overrides by name (see fdi_drake.models.uuv3dof.parameters.PARAMETER_NAMES):
true_parameters: {}     # on parameters.PAPER_TRUE (the plant before any fault)
initial_estimate: {}    # on parameters.PAPER_INITIAL_ESTIMATE (the estimator's start)
nominal: {m11: 1.0, m12: 0.0, m22: 0.979586, m33: 1.0, d1_11: 1.93749, d1_12: 0.0, d1_13: 0.0,
      d1_22: 1.95458, d1_23: 0.0, d1_33: 2.0869, d2_11: 2.95044, d2_12: 0.0, d2_13: 0.0,
      d2_22: 2.91522, d2_23: 0.0, d2_33: 2.96453, d3_11: 3.99476, d3_12: 0.0, d3_13: 0.0,
      d3_22: 3.91667, d3_23: 0.0, d3_33: 3.97744, net_weight: 0.195007, buoy_x: 0.798306,
      buoy_z: 0.957929, a11: 4.95463, a12: 4.86431, a13: 0.0, a21: 0.0, a22: 0.0, a23: 4.90848,
      a31: 4.84618, a32: -4.84196, a33: 5.03583, a11_rev: 3.89251, a12_rev: 3.90403,
      a13_rev: 0.0, a21_rev: 0.0, a22_rev: 0.0, a23_rev: 3.83485, a31_rev: 4.2121, a32_rev: -4.13429,
      a33_rev: 3.96079}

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
  hold_scale: true      # m11 and m33 held: no drift along W theta = 0's free scales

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

# MB-FD and (below) QS-FI, and the nominal above, from the vehicle's healthy logs alone:
# 12 fault-free trial runs of calibration seeds 1001-1012 (9 h armed), exported as CSV
# (make real-logs-3dof), then `fdi-drake calibrate --logs` on them with the identified lag
# (make calibrate-real-3dof: docs/real/paper_3dof/calibration/calibration.yaml, pasted
# here). The arm time is the logs': from 900 s every log's statistics stay within 1.2 x
# their values once every estimate settled (1500 s); armed at 600 s, the convergence
# transient set the thresholds. The nominal is the identified healthy model (NS-AID's
# estimate from 900 s, median over the logs). Both thresholds: the Gumbel fit's 0.01 per
# hour (9 h of logs show only 0.33 per hour).
detection:
  velocity_error_threshold: 26.73
  nominal_error_threshold: 24.39
  arm_time: 900.0                  # s; chosen from the logs (calibrate --arm-time auto)
  hold_time: 30.0                  # s; an alarm ends after its signal stayed under threshold this long
  statistic: cusum
  window: 5.0                      # s; the rms statistic's window (unused by cusum)
  velocity_error_scale: [0.01331, 0.01367, 0.008726]
  nominal_error_scale: [0.02896, 0.02619, 0.04997]
  cusum_drift: 18.0
  cusum_cap: 2.0

# QS-FI: the relative method behind the settling gate, the gate's rate from the healthy
# logs; per-parameter tolerances 1.5 x the largest deviation from the identified nominal
# on the healthy logs, or on runs of the identified twin with T2 or T3 at half thrust
# where that is larger, and the settle time from the same twin runs (the smallest with no
# wrong held-out report: make twin-isolation-real-3dof,
# docs/real/paper_3dof/twin_isolation/calibration.yaml, pasted here: a32_rev 0.12, d2_33
# 0.123, a11 0.0946 come from the twin); the estimate averaged over 30 s, a result
# reported once 4 consecutive evaluations agree (the noisy study's choices, as they are).
isolation:
  method: relative      # exhaustive | fast | relative
  eps: 0.05
  k_max: 8             # the study's faults change up to 7 parameters with reverse copies
  period: 10.0          # s; evaluations at t = period, 2 period, ...
  nominal: given        # given (the nominal above) | latched (theta_hat at latch_time)
  latch_time: 1000.0    # s; used with nominal: latched
  rel_tol: 0.2          # relative method: tolerance of parameters not in rel_tols
  zero_floor: 0.1       # relative method: bound for zero nominals not in zero_floors
  gate: true            # report only while the estimator is settled
  gate_window: 50.0     # s
  gate_rate_tol: 0.000725
  average_window: 30.0  # s; isolate the estimate averaged over this long
  persistence: 4        # report a result once 4 consecutive evaluations agree (40 s)
  rel_tols: {m11: 0.0419, m22: 0.0737, m33: 0.0419, d1_11: 0.131, d1_22: 0.126,
      d1_33: 0.195, d2_11: 0.0969, d2_22: 0.0982, d2_33: 0.164, d3_11: 0.109, d3_22: 0.0993,
      d3_33: 0.0987, net_weight: 0.239, buoy_x: 0.116, buoy_z: 0.122, a11: 0.0946,
      a12: 0.0731, a23: 0.0794, a31: 0.219, a32: 0.0859, a33: 0.0866, a11_rev: 0.112,
      a12_rev: 0.104, a23_rev: 0.113, a31_rev: 0.442, a32_rev: 0.12, a33_rev: 0.133}
  zero_floors: {m12: 0.0317, d1_12: 0.107, d1_13: 0.0997, d1_23: 0.0847, d2_12: 0.118,
      d2_13: 0.0656, d2_23: 0.115, d3_12: 0.136, d3_13: 0.11, d3_23: 0.0737, a13: 0.178,
      a21: 0.244, a22: 0.162, a13_rev: 0.146, a21_rev: 0.184, a22_rev: 0.248}
  settle_time: 500.0    # s; the gate stays shut this long after the detector's last onset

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
  water_track: true     # the DVL's water track too: the drag on the velocity through the water

# Ocean current (world frame x, z): 0.2 m/s along x with Gauss-Markov gusts of 0.03 m/s
# (correlation time 60 s).
current:
  velocity: [0.2, 0.0]  # m/s
  std: 0.03             # m/s, per component
  time_constant: 60.0   # s
  seed: 1

# The vehicle as it is (the FDI knows none of this; it sees the commands as sent).
plant:
  thruster_time_constant: [0.15]  # s, every thruster
  reverse_thrust_ratio: [0.8]     # a negative command: 0.8 x the model's thrust curve

# What the FDI knows of its actuators.
actuator:
  time_constant: [0.148]          # s: identified from the first healthy log (the datasheet's 0.18 s, 20 % off the plant's, told the FDI to identify it)
  asymmetric: true                # forward and reverse coefficients, both estimated
