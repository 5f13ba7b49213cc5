# fdi-drake calibrate --logs: FDI settings for results/real/paper_3dof/untuned_rls.yaml (paper_3dof_real) from recorded healthy logs
# statistic cusum; 12 log(s), assumed fault-free: results/real/paper_3dof/healthy_1001.csv (3600 s), results/real/paper_3dof/healthy_1002.csv (3600 s), results/real/paper_3dof/healthy_1003.csv (3600 s), results/real/paper_3dof/healthy_1004.csv (3600 s), results/real/paper_3dof/healthy_1005.csv (3600 s), results/real/paper_3dof/healthy_1006.csv (3600 s), results/real/paper_3dof/healthy_1007.csv (3600 s), results/real/paper_3dof/healthy_1008.csv (3600 s), results/real/paper_3dof/healthy_1009.csv (3600 s), results/real/paper_3dof/healthy_1010.csv (3600 s), results/real/paper_3dof/healthy_1011.csv (3600 s), results/real/paper_3dof/healthy_1012.csv (3600 s); armed from 900 s: 9 h armed in all
# arm time 900 s, the scenario's: every estimate had settled before it in the logs (from 100 s)
# nominal: identified from the logs (RLS's estimate averaged over each log's part from 900 s, scaled to m11 = 1, median over the logs, the scenario's zeros kept); the thresholds and tolerances below are computed with it
# target 0.01 false alarms per hour: threshold = the Gumbel fit to 108 maxima over 300 s blocks, extrapolated to that rate, and at least 1.2 x the largest value seen
# velocity_error: largest armed statistic 149.5, Gumbel mu 1.241 beta 22.99, fitted 164.1; at drift x 0.79: Gumbel mu 14.24 beta 34.45 -> threshold 258.3 (sparse cusum, 51 of 108 block maxima above 0: gumbel fit at drift x 0.79)
# nominal_error: largest armed statistic 3.248, Gumbel mu 0.6308 beta 0.4877, fitted 4.086 -> threshold 4.086 (gumbel fit)
# isolation (when present): each parameter's tolerance is 1.5 x its largest fault-free deviation from the scaled nominal after arming; gate_rate_tol the largest fault-free direction rate
# what the data support: no false alarm in 9 h armed shows a rate below 0.333 per hour (3 / T, 95 %): the target 0.01 per hour is below it, an extrapolation of the Gumbel fit that the data do not show (that needs 300 h of healthy logs)
# held out, each log's largest value over the threshold from the others: velocity_error up to 0.623 x; nominal_error up to 0.834 x
# paste into the scenario:
nominal: {m11: 1.0, m12: 0.0, m22: 0.721827, m33: 1.0, d1_11: 1.77031, d1_12: 0.0,
  d1_13: 0.0, d1_22: 1.17579, d1_23: 0.0, d1_33: 1.59655, d2_11: 2.38526, d2_12: 0.0,
  d2_13: 0.0, d2_22: 1.76705, d2_23: 0.0, d2_33: 1.85859, d3_11: 3.63345, d3_12: 0.0,
  d3_13: 0.0, d3_22: 2.40709, d3_23: 0.0, d3_33: 3.88742, net_weight: 0.142191, buoy_x: 0.724755,
  buoy_z: 0.849303, a11: 5.14487, a12: 4.29894, a13: 0.0, a21: 0.0, a22: 0.0, a23: 3.17099,
  a31: 4.81384, a32: -4.26264, a33: 4.48745, a11_rev: 3.67124, a12_rev: 3.10807, a13_rev: 0.0,
  a21_rev: 0.0, a22_rev: 0.0, a23_rev: 3.30125, a31_rev: 3.83603, a32_rev: -3.31681,
  a33_rev: 3.38998}
detection:
  statistic: cusum
  velocity_error_threshold: 258.3
  nominal_error_threshold: 4.086
  velocity_error_scale: [0.2338, 0.1942, 0.1247]
  nominal_error_scale: [0.4757, 0.5194, 0.2588]
  cusum_drift: 18.0
  cusum_cap: 2.0
  arm_time: 900.0
isolation:
  rel_tols: {m11: 0.248, m22: 0.344, m33: 0.248, d1_11: 0.228, d1_22: 0.504, d1_33: 0.336,
    d2_11: 0.397, d2_22: 0.633, d2_33: 0.291, d3_11: 0.205, d3_22: 0.391, d3_33: 0.187,
    net_weight: 0.501, buoy_x: 0.106, buoy_z: 0.121, a11: 0.238, a12: 0.126, a23: 0.4,
    a31: 0.18, a32: 0.141, a33: 0.124, a11_rev: 0.169, a12_rev: 0.174, a23_rev: 0.519,
    a31_rev: 0.151, a32_rev: 0.154, a33_rev: 0.17}
  zero_floors: {m12: 0.0526, d1_12: 0.2, d1_13: 0.132, d1_23: 0.159, d2_12: 0.259,
    d2_13: 0.409, d2_23: 0.154, d3_12: 0.314, d3_13: 0.178, d3_23: 0.282, a13: 0.758,
    a21: 0.508, a22: 0.156, a13_rev: 0.475, a21_rev: 0.607, a22_rev: 0.126}
  gate_rate_tol: 0.00288
