# A user's workflow on a vehicle nobody tuned for (issue 16; docs/plant-mismatch.md): the
# real 3-DOF's FDI set-up (scenarios/paper_3dof_real.yaml: same inputs, faults, gains and
# FDI options) on another plant, within the sweep's range: thrusters lagging 0.25 s and
# pushing 0.7 x as hard in reverse, a 0.3 m/s current with a 0.1 m/s vertical part and
# 0.05 m/s gusts, sensors 1.5 x as noisy. The FDI starts from a datasheet lag 20 % off
# (0.3 s), the paper's arm time and no calibration: nothing here was tuned for this plant.
# `make workflow-other-3dof` runs the documented steps (12 trial logs, identify-lag,
# calibrate --logs --arm-time auto, merge, calibrate-isolation --twin, merge) and then the
# Monte Carlo on evaluation seeds 1-20.

name: paper_3dof_other
duration: 3600.0
log_period: 0.1

gains:                  # the paper's (Sec. V-C), the free scale held
  alpha: 1.0
  gamma_M: 1.0
  gamma_D1: 20.0
  gamma_D2: 30.0
  gamma_D3: 40.0
  gamma_G: 1.0
  gamma_a: 50.0
  hold_scale: true

inputs:                 # the paper's thruster commands
  amplitude: [1.0, 1.0, 1.0]
  frequency: [0.7, 1.1, 2.0]                             # rad/s
  phase: [0.0, -0.7853981633974483, -1.0471975511965976]  # rad

faults:                 # the paper's: thruster 1 at half thrust, then quadratic drag x1.5
  - time: 1200.0
    scale: {a11: 0.5, a21: 0.5, a31: 0.5}
  - time: 2400.0
    scale: {d2_11: 1.5, d2_12: 1.5, d2_13: 1.5, d2_22: 1.5, d2_23: 1.5, d2_33: 1.5}

# Detection and isolation as a new vehicle starts: the noisy study's statistic and
# decision settings; thresholds, scales, arm time, nominal and tolerances come from the
# vehicle's logs (calibrate --logs) and its identified twin (calibrate-isolation --twin).
detection:
  arm_time: 600.0       # s; the paper's: calibrate --arm-time auto searches from here
  hold_time: 30.0
  statistic: cusum
  cusum_drift: 18.0
  cusum_cap: 2.0
isolation:
  method: relative
  k_max: 8
  nominal: given
  gate: true
  gate_window: 50.0
  average_window: 30.0
  persistence: 4

integrator:             # as the real 3-DOF: error-controlled RK3
  scheme: runge_kutta3
  accuracy: 0.01
  max_step_size: 0.1
  use_error_control: true

sensors:                # 1.5 x the real 3-DOF's DVL-grade noise, and the water track
  seed: 1
  period: 0.1
  noise_std:
    q: [0.075, 0.075, 0.003]
    v: [0.0075, 0.0075, 0.003]
  water_track: true

current:                # world x, z
  velocity: [0.3, 0.1]  # m/s
  std: 0.05
  time_constant: 60.0
  seed: 1

plant:                  # the vehicle as it is (the FDI knows none of this)
  thruster_time_constant: [0.25]
  reverse_thrust_ratio: [0.7]

actuator:               # what the FDI is told
  time_constant: [0.3]  # s, the datasheet's (20 % off)
  asymmetric: true
