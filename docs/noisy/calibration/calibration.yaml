# fdi-drake calibrate: detection thresholds for scenarios/paper_3dof_noisy.yaml (paper_3dof_noisy)
# statistic cusum; 12 fault-free runs of 3600 s (faults removed), armed from 600 s: 10 h armed in all
# calibration seeds (sensors.seed = current.seed) 1001..1012; evaluation seeds are 1, 2, ...
# target 0.01 false alarms per hour: threshold = the Gumbel fit to 120 maxima over 300 s blocks, extrapolated to that rate, and at least 1.2 x the largest value seen
# velocity_error: largest armed statistic 77.89, Gumbel mu 3.458 beta 7.034, fitted 53.29 -> threshold 93.47 (1.2 x largest)
# nominal_error: largest armed statistic 223.4, Gumbel mu 39.7 beta 24.02, fitted 209.9 -> threshold 268.1 (1.2 x largest)
# isolation (when present): each parameter's tolerance is 1.5 x its largest fault-free deviation from the scaled nominal after arming; gate_rate_tol the largest fault-free direction rate
# paste into the scenario:
detection:
  statistic: cusum
  velocity_error_threshold: 93.47
  nominal_error_threshold: 268.1
  velocity_error_scale: [0.01309, 0.01338, 0.007929]
  nominal_error_scale: [0.008573, 0.0082, 0.00649]
  cusum_drift: 18.0
  cusum_cap: 2.0
isolation:
  rel_tols: {m11: 0.119, m22: 0.13, m33: 0.178, d1_11: 0.213, d1_22: 0.218, d1_33: 0.179,
    d2_11: 0.183, d2_22: 0.17, d2_33: 0.196, d3_11: 0.172, d3_22: 0.169, d3_33: 0.18,
    net_weight: 0.342, buoy_x: 0.159, buoy_z: 0.163, a11: 0.13, a12: 0.138, a23: 0.14,
    a31: 0.193, a32: 0.17, a33: 0.168}
  zero_floors: {m12: 0.0214, d1_12: 0.0956, d1_13: 0.0957, d1_23: 0.0845, d2_12: 0.116,
    d2_13: 0.134, d2_23: 0.109, d3_12: 0.167, d3_13: 0.116, d3_23: 0.129, a13: 0.136,
    a21: 0.151, a22: 0.14}
  gate_rate_tol: 0.000811
