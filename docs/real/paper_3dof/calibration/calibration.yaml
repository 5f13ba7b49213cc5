# fdi-drake calibrate --logs: FDI settings for results/real/paper_3dof/untuned.yaml (paper_3dof_real) from recorded healthy logs
# statistic cusum; 12 log(s), assumed fault-free: results/real/paper_3dof/healthy_1001.csv (3600 s), results/real/paper_3dof/healthy_1002.csv (3600 s), results/real/paper_3dof/healthy_1003.csv (3600 s), results/real/paper_3dof/healthy_1004.csv (3600 s), results/real/paper_3dof/healthy_1005.csv (3600 s), results/real/paper_3dof/healthy_1006.csv (3600 s), results/real/paper_3dof/healthy_1007.csv (3600 s), results/real/paper_3dof/healthy_1008.csv (3600 s), results/real/paper_3dof/healthy_1009.csv (3600 s), results/real/paper_3dof/healthy_1010.csv (3600 s), results/real/paper_3dof/healthy_1011.csv (3600 s), results/real/paper_3dof/healthy_1012.csv (3600 s); armed from 600 s: 10 h armed in all
# nominal: identified from the logs (NS-AID's estimate averaged over each log's armed part, scaled to m11 = 1, median over the logs, the scenario's zeros kept); the thresholds and tolerances below are computed with it
# target 0.01 false alarms per hour: threshold = the Gumbel fit to 120 maxima over 300 s blocks, extrapolated to that rate, and at least 1.2 x the largest value seen
# velocity_error: largest armed statistic 44.64, Gumbel mu 2.148 beta 6.149, fitted 45.71 -> threshold 53.57 (1.2 x largest)
# nominal_error: largest armed statistic 5.076, Gumbel mu 0.504 beta 0.7442, fitted 5.777 -> threshold 6.091 (1.2 x largest)
# isolation (when present): each parameter's tolerance is 1.5 x its largest fault-free deviation from the scaled nominal after arming; gate_rate_tol the largest fault-free direction rate
# what the data support: no false alarm in 10 h armed shows a rate below 0.3 per hour (3 / T, 95 %): the target 0.01 per hour is below it, an extrapolation of the Gumbel fit that the data do not show (that needs 300 h of healthy logs)
# held out, each log's largest value over the threshold from the others: velocity_error up to 0.946 x; nominal_error up to 0.834 x
# paste into the scenario:
nominal: {m11: 1.0, m12: 0.0, m22: 0.974136, m33: 1.0, d1_11: 1.91594, d1_12: 0.0,
  d1_13: 0.0, d1_22: 1.93996, d1_23: 0.0, d1_33: 2.10793, d2_11: 2.92592, d2_12: 0.0,
  d2_13: 0.0, d2_22: 2.88786, d2_23: 0.0, d2_33: 2.96937, d3_11: 3.97344, d3_12: 0.0,
  d3_13: 0.0, d3_22: 3.89857, d3_23: 0.0, d3_33: 3.95549, net_weight: 0.19352, buoy_x: 0.793367,
  buoy_z: 0.958315, a11: 4.93432, a12: 4.81179, a13: 0.0, a21: 0.0, a22: 0.0, a23: 4.87817,
  a31: 4.74388, a32: -4.7956, a33: 5.05582, a11_rev: 3.8533, a12_rev: 3.87988, a13_rev: 0.0,
  a21_rev: 0.0, a22_rev: 0.0, a23_rev: 3.78673, a31_rev: 4.32037, a32_rev: -4.13217,
  a33_rev: 3.94217}
detection:
  statistic: cusum
  velocity_error_threshold: 53.57
  nominal_error_threshold: 6.091
  velocity_error_scale: [0.01357, 0.01389, 0.009053]
  nominal_error_scale: [0.03123, 0.03264, 0.07221]
  cusum_drift: 18.0
  cusum_cap: 2.0
isolation:
  rel_tols: {m11: 0.0483, m22: 0.0949, m33: 0.0483, d1_11: 0.16, d1_22: 0.145, d1_33: 0.256,
    d2_11: 0.117, d2_22: 0.113, d2_33: 0.483, d3_11: 0.115, d3_22: 0.102, d3_33: 0.192,
    net_weight: 0.333, buoy_x: 0.174, buoy_z: 0.168, a11: 0.0802, a12: 0.194, a23: 0.117,
    a31: 0.475, a32: 0.103, a33: 0.126, a11_rev: 0.15, a12_rev: 0.143, a23_rev: 0.191,
    a31_rev: 0.521, a32_rev: 0.138, a33_rev: 0.306}
  zero_floors: {m12: 0.0364, d1_12: 0.141, d1_13: 0.0997, d1_23: 0.123, d2_12: 0.132,
    d2_13: 0.118, d2_23: 0.142, d3_12: 0.156, d3_13: 0.148, d3_23: 0.129, a13: 0.18,
    a21: 0.248, a22: 0.299, a13_rev: 0.273, a21_rev: 0.275, a22_rev: 0.257}
  gate_rate_tol: 0.00104
