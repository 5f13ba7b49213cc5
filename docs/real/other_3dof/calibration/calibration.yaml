# fdi-drake calibrate --logs: FDI settings for results/real/other_3dof/untuned.yaml (paper_3dof_other) from recorded healthy logs
# statistic cusum; 12 log(s), assumed fault-free: results/real/other_3dof/healthy_1001.csv (3600 s), results/real/other_3dof/healthy_1002.csv (3600 s), results/real/other_3dof/healthy_1003.csv (3600 s), results/real/other_3dof/healthy_1004.csv (3600 s), results/real/other_3dof/healthy_1005.csv (3600 s), results/real/other_3dof/healthy_1006.csv (3600 s), results/real/other_3dof/healthy_1007.csv (3600 s), results/real/other_3dof/healthy_1008.csv (3600 s), results/real/other_3dof/healthy_1009.csv (3600 s), results/real/other_3dof/healthy_1010.csv (3600 s), results/real/other_3dof/healthy_1011.csv (3600 s), results/real/other_3dof/healthy_1012.csv (3600 s); armed from 600 s: 10 h armed in all
# arm time 600 s, chosen from the logs (replayed with the scenario's nominal): the largest values once every estimate had settled (from 1100 s) are velocity_error 28.36, nominal_error 6.575; the earliest from which every log stays within 1.2 x them (largest from each candidate until then: 600 s: 16.44, 6.388)
# nominal: identified from the logs (NS-AID's estimate averaged over each log's part from 600 s, scaled to m11 = 1, median over the logs, the scenario's zeros kept); the thresholds and tolerances below are computed with it
# target 0.01 false alarms per hour: threshold = the Gumbel fit to 120 maxima over 300 s blocks, extrapolated to that rate, and at least 1.2 x the largest value seen
# velocity_error: largest armed statistic 24.77, Gumbel mu 2.344 beta 3.917, fitted 30.09 -> threshold 30.09 (gumbel fit)
# nominal_error: largest armed statistic 90.4, Gumbel mu 18.76 beta 10.02, fitted 89.78 -> threshold 108.5 (1.2 x largest)
# isolation (when present): each parameter's tolerance is 1.5 x its largest fault-free deviation from the scaled nominal after arming; gate_rate_tol the largest fault-free direction rate
# what the data support: no false alarm in 10 h armed shows a rate below 0.3 per hour (3 / T, 95 %): the target 0.01 per hour is below it, an extrapolation of the Gumbel fit that the data do not show (that needs 300 h of healthy logs)
# held out, each log's largest value over the threshold from the others: velocity_error up to 0.855 x; nominal_error up to 1.09 x (crossed by 1 of 12: results/real/other_3dof/healthy_1005.csv): the logs do not pin the statistic's tail; expect more false alarms than the target until more healthy logs are added
# paste into the scenario:
nominal: {m11: 1.0, m12: 0.0, m22: 0.97256, m33: 1.0, d1_11: 1.93404, d1_12: 0.0,
  d1_13: 0.0, d1_22: 1.91303, d1_23: 0.0, d1_33: 2.14519, d2_11: 2.88039, d2_12: 0.0,
  d2_13: 0.0, d2_22: 2.85168, d2_23: 0.0, d2_33: 2.93762, d3_11: 3.91527, d3_12: 0.0,
  d3_13: 0.0, d3_22: 3.84785, d3_23: 0.0, d3_33: 3.92902, net_weight: 0.195729, buoy_x: 0.789756,
  buoy_z: 0.950166, a11: 4.95709, a12: 4.74185, a13: 0.0, a21: 0.0, a22: 0.0, a23: 4.85725,
  a31: 4.78917, a32: -4.81635, a33: 5.09306, a11_rev: 3.23171, a12_rev: 3.43235, a13_rev: 0.0,
  a21_rev: 0.0, a22_rev: 0.0, a23_rev: 3.24304, a31_rev: 3.72221, a32_rev: -3.47755,
  a33_rev: 3.36994}
detection:
  statistic: cusum
  velocity_error_threshold: 30.09
  nominal_error_threshold: 108.5
  velocity_error_scale: [0.01958, 0.02036, 0.01259]
  nominal_error_scale: [0.0423, 0.01812, 0.06228]
  cusum_drift: 18.0
  cusum_cap: 2.0
  arm_time: 600.0
isolation:
  rel_tols: {m11: 0.0832, m22: 0.116, m33: 0.0832, d1_11: 0.207, d1_22: 0.239, d1_33: 0.511,
    d2_11: 0.176, d2_22: 0.163, d2_33: 0.628, d3_11: 0.142, d3_22: 0.186, d3_33: 0.381,
    net_weight: 0.451, buoy_x: 0.218, buoy_z: 0.284, a11: 0.186, a12: 0.262, a23: 0.112,
    a31: 0.283, a32: 0.274, a33: 0.239, a11_rev: 0.274, a12_rev: 0.254, a23_rev: 0.301,
    a31_rev: 0.685, a32_rev: 0.318, a33_rev: 0.45}
  zero_floors: {m12: 0.0455, d1_12: 0.184, d1_13: 0.225, d1_23: 0.179, d2_12: 0.184,
    d2_13: 0.226, d2_23: 0.152, d3_12: 0.308, d3_13: 0.212, d3_23: 0.17, a13: 0.199,
    a21: 0.318, a22: 0.534, a13_rev: 0.294, a21_rev: 0.386, a22_rev: 0.275}
  gate_rate_tol: 0.00131
