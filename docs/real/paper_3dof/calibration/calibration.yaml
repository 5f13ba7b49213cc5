# fdi-drake calibrate --logs: FDI settings for results/real/paper_3dof/untuned.yaml (paper_3dof_real) from recorded healthy logs
# statistic cusum; 12 log(s), assumed fault-free: results/real/paper_3dof/healthy_1001.csv (3600 s), results/real/paper_3dof/healthy_1002.csv (3600 s), results/real/paper_3dof/healthy_1003.csv (3600 s), results/real/paper_3dof/healthy_1004.csv (3600 s), results/real/paper_3dof/healthy_1005.csv (3600 s), results/real/paper_3dof/healthy_1006.csv (3600 s), results/real/paper_3dof/healthy_1007.csv (3600 s), results/real/paper_3dof/healthy_1008.csv (3600 s), results/real/paper_3dof/healthy_1009.csv (3600 s), results/real/paper_3dof/healthy_1010.csv (3600 s), results/real/paper_3dof/healthy_1011.csv (3600 s), results/real/paper_3dof/healthy_1012.csv (3600 s); armed from 900 s: 9 h armed in all
# arm time 900 s, chosen from the logs (replayed with the scenario's nominal): the largest values once every estimate had settled (from 1500 s) are velocity_error 19.99, nominal_error 37.61; the earliest from which every log stays within 1.2 x them (largest from each candidate until then: 600 s: 60.02, 38.58; 700 s: 28.87, 38.58; 800 s: 28.87, 38.58; 900 s: 19, 38.58)
# nominal: identified from the logs (NS-AID's estimate averaged over each log's part from 900 s, scaled to m11 = 1, median over the logs, the scenario's zeros kept); the thresholds and tolerances below are computed with it
# target 0.01 false alarms per hour: threshold = the Gumbel fit to 108 maxima over 300 s blocks, extrapolated to that rate, and at least 1.2 x the largest value seen
# velocity_error: largest armed statistic 18.85, Gumbel mu 2.475 beta 3.341, fitted 26.14 -> threshold 26.14 (gumbel fit)
# nominal_error: largest armed statistic 13.19, Gumbel mu 4.939 beta 2.04, fitted 19.39 -> threshold 19.39 (gumbel fit)
# isolation (when present): each parameter's tolerance is 1.5 x its largest fault-free deviation from the scaled nominal after arming; gate_rate_tol the largest fault-free direction rate
# what the data support: no false alarm in 9 h armed shows a rate below 0.333 per hour (3 / T, 95 %): the target 0.01 per hour is below it, an extrapolation of the Gumbel fit that the data do not show (that needs 300 h of healthy logs)
# held out, each log's largest value over the threshold from the others: velocity_error up to 0.743 x; nominal_error up to 0.705 x
# paste into the scenario:
nominal: {m11: 1.0, m12: 0.0, m22: 0.977224, m33: 1.0, d1_11: 1.92793, d1_12: 0.0,
  d1_13: 0.0, d1_22: 1.94195, d1_23: 0.0, d1_33: 2.09568, d2_11: 2.93679, d2_12: 0.0,
  d2_13: 0.0, d2_22: 2.89261, d2_23: 0.0, d2_33: 2.93931, d3_11: 3.97693, d3_12: 0.0,
  d3_13: 0.0, d3_22: 3.89982, d3_23: 0.0, d3_33: 3.98558, net_weight: 0.193669, buoy_x: 0.798652,
  buoy_z: 0.954658, a11: 4.93818, a12: 4.83846, a13: 0.0, a21: 0.0, a22: 0.0, a23: 4.88814,
  a31: 4.84732, a32: -4.80834, a33: 5.04585, a11_rev: 3.87844, a12_rev: 3.89234, a13_rev: 0.0,
  a21_rev: 0.0, a22_rev: 0.0, a23_rev: 3.79653, a31_rev: 4.19624, a32_rev: -4.15119,
  a33_rev: 3.92849}
detection:
  statistic: cusum
  velocity_error_threshold: 26.14
  nominal_error_threshold: 19.39
  velocity_error_scale: [0.0133, 0.01369, 0.008783]
  nominal_error_scale: [0.02896, 0.03255, 0.05094]
  cusum_drift: 18.0
  cusum_cap: 2.0
  arm_time: 900.0
isolation:
  rel_tols: {m11: 0.0422, m22: 0.0721, m33: 0.0422, d1_11: 0.139, d1_22: 0.122, d1_33: 0.192,
    d2_11: 0.0983, d2_22: 0.0969, d2_33: 0.116, d3_11: 0.11, d3_22: 0.0993, d3_33: 0.0982,
    net_weight: 0.245, buoy_x: 0.116, buoy_z: 0.12, a11: 0.0921, a12: 0.0681, a23: 0.0791,
    a31: 0.22, a32: 0.0825, a33: 0.0872, a11_rev: 0.111, a12_rev: 0.106, a23_rev: 0.113,
    a31_rev: 0.438, a32_rev: 0.0907, a33_rev: 0.124}
  zero_floors: {m12: 0.0325, d1_12: 0.108, d1_13: 0.0992, d1_23: 0.0852, d2_12: 0.122,
    d2_13: 0.0657, d2_23: 0.12, d3_12: 0.137, d3_13: 0.11, d3_23: 0.077, a13: 0.179,
    a21: 0.247, a22: 0.166, a13_rev: 0.148, a21_rev: 0.185, a22_rev: 0.249}
  gate_rate_tol: 0.000721
