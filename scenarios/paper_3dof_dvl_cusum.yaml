# The paper's study under DVL-grade sensor noise (issue 7), detected with a CUSUM on the
# per-channel normalised residuals. The detection section is `fdi-drake calibrate
# scenarios/paper_3dof_dvl_cusum.yaml --hours 10 --false-alarms-per-hour 0.01`:
# 12 fault-free runs of 3600 s, calibration seeds 1001..1012 (evaluation seeds are 1, 2, ...),
# 10 h armed; threshold = max(Gumbel fit to 120 maxima over 300 s blocks, extrapolated to
# 0.01 per hour; 1.2 x the largest value seen). velocity_error: largest 77.89, fit 53.29;
# nominal_error: largest 223.4, fit 209.9 (README, "Detection under sensor noise").
name: paper_3dof_dvl_cusum
faults:
  - time: 1200.0
    scale: {a11: 0.5, a21: 0.5, a31: 0.5}
  - time: 2400.0
    scale: {d2_11: 1.5, d2_12: 1.5, d2_13: 1.5, d2_22: 1.5, d2_23: 1.5, d2_33: 1.5}
sensors: {seed: 1, period: 0.1, noise_std: {q: [0.05, 0.05, 0.002], v: [0.005, 0.005, 0.002]}}
detection:
  arm_time: 600.0
  hold_time: 30.0
  statistic: cusum
  velocity_error_threshold: 93.47
  nominal_error_threshold: 268.1
  velocity_error_scale: [0.01309, 0.01338, 0.007929]
  nominal_error_scale: [0.008573, 0.0082, 0.00649]
  cusum_drift: 18.0
  cusum_cap: 2.0
