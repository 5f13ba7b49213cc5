# fdi-drake calibrate --logs: FDI settings for results/real/paper_3dof/untuned.yaml (paper_3dof_real) from recorded healthy logs
# statistic cusum; 12 log(s), assumed fault-free: results/real/paper_3dof/healthy_1001.csv (3600 s), results/real/paper_3dof/healthy_1002.csv (3600 s), results/real/paper_3dof/healthy_1003.csv (3600 s), results/real/paper_3dof/healthy_1004.csv (3600 s), results/real/paper_3dof/healthy_1005.csv (3600 s), results/real/paper_3dof/healthy_1006.csv (3600 s), results/real/paper_3dof/healthy_1007.csv (3600 s), results/real/paper_3dof/healthy_1008.csv (3600 s), results/real/paper_3dof/healthy_1009.csv (3600 s), results/real/paper_3dof/healthy_1010.csv (3600 s), results/real/paper_3dof/healthy_1011.csv (3600 s), results/real/paper_3dof/healthy_1012.csv (3600 s); armed from 900 s: 9 h armed in all
# arm time 900 s, chosen from the logs (replayed with the scenario's nominal): the largest values once every estimate had settled (from 1500 s) are velocity_error 21.12, nominal_error 17.37; the earliest from which every log stays within 1.2 x them (largest from each candidate until then: 900 s: 19.76, 14.28)
# nominal: identified from the logs (NS-AID's estimate averaged over each log's part from 900 s, scaled to m11 = 1, median over the logs, the scenario's zeros kept); the thresholds and tolerances below are computed with it
# target 0.01 false alarms per hour: threshold = the Gumbel fit to 108 maxima over 300 s blocks, extrapolated to that rate, and at least 1.2 x the largest value seen
# velocity_error: largest armed statistic 19.85, Gumbel mu 2.508 beta 3.419, fitted 26.73 -> threshold 26.73 (gumbel fit)
# nominal_error: largest armed statistic 17.4, Gumbel mu 7.51 beta 2.382, fitted 24.39 -> threshold 24.39 (gumbel fit)
# isolation (when present): each parameter's tolerance is 1.5 x its largest fault-free deviation from the scaled nominal after arming; gate_rate_tol the largest fault-free direction rate
# what the data support: no false alarm in 9 h armed shows a rate below 0.333 per hour (3 / T, 95 %): the target 0.01 per hour is below it, an extrapolation of the Gumbel fit that the data do not show (that needs 300 h of healthy logs)
# held out, each log's largest value over the threshold from the others: velocity_error up to 0.771 x; nominal_error up to 0.742 x
# paste into the scenario:
nominal: {m11: 1.0, m12: 0.0, m22: 0.979586, m33: 1.0, d1_11: 1.93749, d1_12: 0.0,
  d1_13: 0.0, d1_22: 1.95458, d1_23: 0.0, d1_33: 2.0869, d2_11: 2.95044, d2_12: 0.0,
  d2_13: 0.0, d2_22: 2.91522, d2_23: 0.0, d2_33: 2.96453, d3_11: 3.99476, d3_12: 0.0,
  d3_13: 0.0, d3_22: 3.91667, d3_23: 0.0, d3_33: 3.97744, net_weight: 0.195007, buoy_x: 0.798306,
  buoy_z: 0.957929, a11: 4.95463, a12: 4.86431, a13: 0.0, a21: 0.0, a22: 0.0, a23: 4.90848,
  a31: 4.84618, a32: -4.84196, a33: 5.03583, a11_rev: 3.89251, a12_rev: 3.90403, a13_rev: 0.0,
  a21_rev: 0.0, a22_rev: 0.0, a23_rev: 3.83485, a31_rev: 4.2121, a32_rev: -4.13429,
  a33_rev: 3.96079}
detection:
  statistic: cusum
  velocity_error_threshold: 26.73
  nominal_error_threshold: 24.39
  velocity_error_scale: [0.01331, 0.01367, 0.008726]
  nominal_error_scale: [0.02896, 0.02619, 0.04997]
  cusum_drift: 18.0
  cusum_cap: 2.0
  arm_time: 900.0
isolation:
  rel_tols: {m11: 0.0419, m22: 0.0737, m33: 0.0419, d1_11: 0.131, d1_22: 0.122, d1_33: 0.195,
    d2_11: 0.0969, d2_22: 0.0982, d2_33: 0.116, d3_11: 0.109, d3_22: 0.0993, d3_33: 0.0987,
    net_weight: 0.239, buoy_x: 0.116, buoy_z: 0.122, a11: 0.0923, a12: 0.0687, a23: 0.0794,
    a31: 0.219, a32: 0.0808, a33: 0.0866, a11_rev: 0.112, a12_rev: 0.104, a23_rev: 0.113,
    a31_rev: 0.442, a32_rev: 0.092, a33_rev: 0.133}
  zero_floors: {m12: 0.0317, d1_12: 0.107, d1_13: 0.0997, d1_23: 0.0847, d2_12: 0.118,
    d2_13: 0.0656, d2_23: 0.115, d3_12: 0.136, d3_13: 0.11, d3_23: 0.0737, a13: 0.178,
    a21: 0.244, a22: 0.162, a13_rev: 0.146, a21_rev: 0.184, a22_rev: 0.248}
  gate_rate_tol: 0.000725
