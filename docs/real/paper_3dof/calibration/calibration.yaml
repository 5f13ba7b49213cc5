# fdi-drake calibrate --logs: FDI settings for results/real/paper_3dof/untuned.yaml (paper_3dof_real) from recorded healthy logs
# statistic cusum; 4 log(s), assumed fault-free: results/real/paper_3dof/healthy_1001.csv (3600 s), results/real/paper_3dof/healthy_1002.csv (3600 s), results/real/paper_3dof/healthy_1003.csv (3600 s), results/real/paper_3dof/healthy_1004.csv (3600 s); armed from 600 s: 3.333 h armed in all
# nominal: identified from the logs (NS-AID's estimate averaged over each log's armed part, scaled to m11 = 1, median over the logs, the scenario's zeros kept); the thresholds and tolerances below are computed with it
# target 0.01 false alarms per hour: threshold = the Gumbel fit to 40 maxima over 300 s blocks, extrapolated to that rate, and at least 1.2 x the largest value seen
# velocity_error: largest armed statistic 82.62, Gumbel mu 1.524 beta 13.29, fitted 95.67 -> threshold 99.14 (1.2 x largest)
# nominal_error: largest armed statistic 27.32, Gumbel mu 25.47 beta 0.5637, fitted 29.46 -> threshold 32.78 (1.2 x largest)
# isolation (when present): each parameter's tolerance is 1.5 x its largest fault-free deviation from the scaled nominal after arming; gate_rate_tol the largest fault-free direction rate
# what the data support: no false alarm in 3.333 h armed shows a rate below 0.899 per hour (3 / T, 95 %): the target 0.01 per hour is below it, an extrapolation of the Gumbel fit that the data do not show (that needs 300 h of healthy logs)
# paste into the scenario:
nominal: {m11: 1.0, m12: 0.0, m22: 0.982024, m33: 1.0, d1_11: 2.19931, d1_12: 0.0,
  d1_13: 0.0, d1_22: 2.07302, d1_23: 0.0, d1_33: 1.73892, d2_11: 3.51135, d2_12: 0.0,
  d2_13: 0.0, d2_22: 3.74087, d2_23: 0.0, d2_33: 3.66189, d3_11: 4.63625, d3_12: 0.0,
  d3_13: 0.0, d3_22: 4.15413, d3_23: 0.0, d3_33: 3.74794, net_weight: 0.227641, buoy_x: 0.788349,
  buoy_z: 1.07073, a11: 5.6427, a12: 5.52761, a13: 0.0, a21: 0.0, a22: 0.0, a23: 5.36042,
  a31: 4.7828, a32: -5.81859, a33: 4.66558, a11_rev: 4.24527, a12_rev: 4.40927, a13_rev: 0.0,
  a21_rev: 0.0, a22_rev: 0.0, a23_rev: 4.9272, a31_rev: 5.31238, a32_rev: -3.87833,
  a33_rev: 4.9324}
detection:
  statistic: cusum
  velocity_error_threshold: 99.14
  nominal_error_threshold: 32.78
  velocity_error_scale: [0.02155, 0.02012, 0.01595]
  nominal_error_scale: [0.1308, 0.1798, 0.2875]
  cusum_drift: 18.0
  cusum_cap: 2.0
isolation:
  rel_tols: {m11: 0.0551, m22: 0.0909, m33: 0.0551, d1_11: 0.152, d1_22: 0.147, d1_33: 0.27,
    d2_11: 0.12, d2_22: 0.156, d2_33: 0.463, d3_11: 0.0927, d3_22: 0.0959, d3_33: 0.227,
    net_weight: 0.382, buoy_x: 0.256, buoy_z: 0.155, a11: 0.0985, a12: 0.193, a23: 0.106,
    a31: 0.424, a32: 0.169, a33: 0.165, a11_rev: 0.127, a12_rev: 0.213, a23_rev: 0.104,
    a31_rev: 0.506, a32_rev: 0.428, a33_rev: 0.251}
  zero_floors: {m12: 0.0201, d1_12: 0.119, d1_13: 0.122, d1_23: 0.095, d2_12: 0.101,
    d2_13: 0.179, d2_23: 0.313, d3_12: 0.143, d3_13: 0.133, d3_23: 0.23, a13: 0.183,
    a21: 0.166, a22: 0.25, a13_rev: 0.21, a21_rev: 0.283, a22_rev: 0.22}
  gate_rate_tol: 0.00115
