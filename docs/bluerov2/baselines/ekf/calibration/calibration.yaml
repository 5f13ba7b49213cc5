# fdi-drake calibrate: detection thresholds for results/bluerov2_baselines_ekf.yaml (bluerov2_heavy_baselines)
# statistic cusum; 4 fault-free runs of 1800 s (faults removed), armed from 900 s: 1 h armed in all
# calibration seeds (sensors.seed = current.seed) 1001..1004; evaluation seeds are 1, 2, ...
# target 0.01 false alarms per hour: threshold = the Gumbel fit to 12 maxima over 300 s blocks, extrapolated to that rate, and at least 1.2 x the largest value seen
# velocity_error: largest armed statistic 365.9, Gumbel mu 31.95 beta 83.93, fitted 626.6 -> threshold 626.6 (gumbel fit)
# nominal_error: largest armed statistic 763.5, Gumbel mu 200.9 beta 132.9, fitted 1142 -> threshold 1142 (gumbel fit)
# isolation (when present): each parameter's tolerance is 1.5 x its largest fault-free deviation from the scaled nominal after arming; gate_rate_tol the largest fault-free direction rate
# paste into the scenario:
detection:
  statistic: cusum
  velocity_error_threshold: 626.6
  nominal_error_threshold: 1142.0
  velocity_error_scale: [0.01368, 0.01362, 0.01622, 0.01602, 0.02201, 0.003344]
  nominal_error_scale: [0.0114, 0.01111, 0.01424, 0.0168, 0.02266, 0.003199]
  cusum_drift: 18.0
  cusum_cap: 2.0
isolation:
  rel_tols: {m11: 0.567, m22: 0.548, m33: 0.325, m44: 0.0395, m55: 0.0449, m66: 0.0357,
    dl1: 0.684, dl3: 0.307, dl5: 0.0419, dq1: 1.05, dq2: 0.705, dq3: 0.549, dq4: 0.0435,
    dq5: 0.149, dq6: 0.0334, net_weight: 0.408, moment_z: 0.0609, a11: 0.609, a12: 0.609,
    a13: 0.634, a14: 0.679, a21: 0.631, a22: 0.587, a23: 0.646, a24: 0.598, a35: 0.408,
    a36: 0.357, a37: 0.445, a38: 0.632, a41: 0.0552, a42: 0.0681, a43: 0.0596, a44: 0.0707,
    a45: 0.0323, a46: 0.0294, a47: 0.0334, a48: 0.0351, a51: 0.0528, a52: 0.0559,
    a53: 0.0686, a54: 0.0589, a55: 0.0374, a56: 0.0411, a57: 0.039, a58: 0.0419, a61: 0.0354,
    a62: 0.0345, a63: 0.0327, a64: 0.0329}
  zero_floors: {m12: 0.0927, m13: 0.0587, m14: 0.0121, m15: 0.0574, m16: 0.0175, m23: 0.0762,
    m24: 0.0712, m25: 0.0135, m26: 0.0135, m34: 0.0131, m35: 0.0158, m36: 0.015, m45: 0.01,
    m46: 0.01, m56: 0.01, dl2: 4.57, dl4: 0.0144, dl6: 0.01, moment_x: 0.01, moment_y: 0.01,
    a15: 0.133, a16: 0.0927, a17: 0.0693, a18: 0.25, a25: 0.0783, a26: 0.0995, a27: 0.116,
    a28: 0.112, a31: 0.069, a32: 0.111, a33: 0.0653, a34: 0.0989, a65: 0.01, a66: 0.01,
    a67: 0.01, a68: 0.01}
  gate_rate_tol: 0.000261
