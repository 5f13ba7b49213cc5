# fdi-drake calibrate --logs: FDI settings for results/real/paper_3dof/untuned_ekf.yaml (paper_3dof_real) from recorded healthy logs
# statistic cusum; 12 log(s), assumed fault-free: results/real/paper_3dof/healthy_1001.csv (3600 s), results/real/paper_3dof/healthy_1002.csv (3600 s), results/real/paper_3dof/healthy_1003.csv (3600 s), results/real/paper_3dof/healthy_1004.csv (3600 s), results/real/paper_3dof/healthy_1005.csv (3600 s), results/real/paper_3dof/healthy_1006.csv (3600 s), results/real/paper_3dof/healthy_1007.csv (3600 s), results/real/paper_3dof/healthy_1008.csv (3600 s), results/real/paper_3dof/healthy_1009.csv (3600 s), results/real/paper_3dof/healthy_1010.csv (3600 s), results/real/paper_3dof/healthy_1011.csv (3600 s), results/real/paper_3dof/healthy_1012.csv (3600 s); armed from 900 s: 9 h armed in all
# arm time 900 s, the scenario's: every estimate had settled before it in the logs (from 200 s)
# nominal: identified from the logs (the EKF's estimate averaged over each log's part from 900 s, scaled to m11 = 1, median over the logs, the scenario's zeros kept); the thresholds and tolerances below are computed with it
# target 0.01 false alarms per hour: threshold = the Gumbel fit to 108 maxima over 300 s blocks, extrapolated to that rate, and at least 1.2 x the largest value seen
# velocity_error: largest armed statistic 82.4, Gumbel mu 5.21 beta 9.569, fitted 73.01 -> threshold 98.88 (1.2 x largest)
# nominal_error: largest armed statistic 1.407, Gumbel mu 0.05346 beta 0.1963, fitted 1.444 -> threshold 1.689 (1.2 x largest)
# isolation (when present): each parameter's tolerance is 1.5 x its largest fault-free deviation from the scaled nominal after arming; gate_rate_tol the largest fault-free direction rate
# what the data support: no false alarm in 9 h armed shows a rate below 0.333 per hour (3 / T, 95 %): the target 0.01 per hour is below it, an extrapolation of the Gumbel fit that the data do not show (that needs 300 h of healthy logs)
# held out, each log's largest value over the threshold from the others: velocity_error up to 1.34 x (crossed by 1 of 12: results/real/paper_3dof/healthy_1002.csv); nominal_error up to 1.08 x (crossed by 1 of 12: results/real/paper_3dof/healthy_1001.csv): the logs do not pin the statistic's tail; expect more false alarms than the target until more healthy logs are added
# paste into the scenario:
nominal: {m11: 1.0, m12: 0.0, m22: 0.735741, m33: 1.0, d1_11: 1.81527, d1_12: 0.0,
  d1_13: 0.0, d1_22: 1.33149, d1_23: 0.0, d1_33: 1.83532, d2_11: 2.66411, d2_12: 0.0,
  d2_13: 0.0, d2_22: 1.81238, d2_23: 0.0, d2_33: 2.12, d3_11: 4.12983, d3_12: 0.0,
  d3_13: 0.0, d3_22: 2.41203, d3_23: 0.0, d3_33: 3.89477, net_weight: 0.160789, buoy_x: 0.762006,
  buoy_z: 0.900351, a11: 5.55912, a12: 4.67534, a13: 0.0, a21: 0.0, a22: 0.0, a23: 3.57471,
  a31: 5.00033, a32: -4.64209, a33: 4.70114, a11_rev: 3.59298, a12_rev: 3.39624, a13_rev: 0.0,
  a21_rev: 0.0, a22_rev: 0.0, a23_rev: 3.23056, a31_rev: 4.04498, a32_rev: -3.51814,
  a33_rev: 3.82259}
detection:
  statistic: cusum
  velocity_error_threshold: 98.88
  nominal_error_threshold: 1.689
  velocity_error_scale: [0.1237, 0.1028, 0.05924]
  nominal_error_scale: [0.5382, 0.5022, 0.2745]
  cusum_drift: 18.0
  cusum_cap: 2.0
  arm_time: 900.0
isolation:
  rel_tols: {m11: 0.074, m22: 0.243, m33: 0.074, d1_11: 0.0712, d1_22: 0.17, d1_33: 0.0815,
    d2_11: 0.166, d2_22: 0.267, d2_33: 0.126, d3_11: 0.0912, d3_22: 0.225, d3_33: 0.0925,
    net_weight: 0.718, buoy_x: 0.0913, buoy_z: 0.0759, a11: 0.151, a12: 0.0774, a23: 0.098,
    a31: 0.0904, a32: 0.0617, a33: 0.0735, a11_rev: 0.0928, a12_rev: 0.107, a23_rev: 0.0823,
    a31_rev: 0.0936, a32_rev: 0.0515, a33_rev: 0.069}
  zero_floors: {m12: 0.073, d1_12: 0.119, d1_13: 0.115, d1_23: 0.0502, d2_12: 0.171,
    d2_13: 0.219, d2_23: 0.146, d3_12: 0.347, d3_13: 0.209, d3_23: 0.221, a13: 0.642,
    a21: 0.269, a22: 0.079, a13_rev: 0.438, a21_rev: 0.441, a22_rev: 0.147}
  gate_rate_tol: 0.00112
