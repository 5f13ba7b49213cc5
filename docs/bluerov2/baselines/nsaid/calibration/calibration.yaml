# fdi-drake calibrate: detection thresholds for results/bluerov2_baselines_nsaid.yaml (bluerov2_heavy_baselines)
# statistic cusum; 4 fault-free runs of 1800 s (faults removed), armed from 900 s: 1 h armed in all
# calibration seeds (sensors.seed = current.seed) 1001..1004; evaluation seeds are 1, 2, ...
# target 0.01 false alarms per hour: threshold = the Gumbel fit to 12 maxima over 300 s blocks, extrapolated to that rate, and at least 1.2 x the largest value seen
# velocity_error: largest armed statistic 40.11, Gumbel mu 17.11 beta 8.844, fitted 79.77 -> threshold 79.77 (gumbel fit)
# nominal_error: largest armed statistic 763.5, Gumbel mu 200.9 beta 132.9, fitted 1142 -> threshold 1142 (gumbel fit)
# isolation (when present): each parameter's tolerance is 1.5 x its largest fault-free deviation from the scaled nominal after arming; gate_rate_tol the largest fault-free direction rate
# paste into the scenario:
detection:
  statistic: cusum
  velocity_error_threshold: 79.77
  nominal_error_threshold: 1142.0
  velocity_error_scale: [0.01696, 0.01752, 0.02054, 0.07897, 0.07426, 0.0477]
  nominal_error_scale: [0.0114, 0.01111, 0.01424, 0.0168, 0.02266, 0.003199]
  cusum_drift: 18.0
  cusum_cap: 2.0
isolation:
  rel_tols: {m11: 0.322, m22: 0.316, m33: 0.329, m44: 0.43, m55: 0.715, m66: 0.163,
    dl1: 1.36, dl3: 0.916, dl5: 0.646, dq1: 2.35, dq2: 1.35, dq3: 1.81, dq4: 0.865,
    dq5: 1.22, dq6: 0.313, net_weight: 0.957, moment_z: 0.595, a11: 0.313, a12: 0.346,
    a13: 0.477, a14: 0.578, a21: 0.331, a22: 0.436, a23: 0.355, a24: 0.517, a35: 0.636,
    a36: 0.516, a37: 0.446, a38: 0.348, a41: 0.606, a42: 0.822, a43: 0.642, a44: 0.931,
    a45: 0.105, a46: 0.153, a47: 0.108, a48: 0.134, a51: 0.721, a52: 0.618, a53: 0.651,
    a54: 0.749, a55: 0.494, a56: 0.489, a57: 0.48, a58: 0.512, a61: 0.134, a62: 0.125,
    a63: 0.184, a64: 0.125}
  zero_floors: {m12: 8.07, m13: 4.83, m14: 1.17, m15: 1.74, m16: 1.35, m23: 6.88,
    m24: 1.65, m25: 1.19, m26: 1.16, m34: 1.18, m35: 1.14, m36: 1.13, m45: 0.163,
    m46: 0.145, m56: 0.163, dl2: 25.2, dl4: 0.78, dl6: 0.348, moment_x: 0.154, moment_y: 0.138,
    a15: 0.35, a16: 0.166, a17: 0.339, a18: 0.274, a25: 0.288, a26: 0.228, a27: 0.159,
    a28: 0.161, a31: 0.455, a32: 0.349, a33: 0.616, a34: 0.599, a65: 0.0437, a66: 0.0421,
    a67: 0.0474, a68: 0.0358}
  gate_rate_tol: 0.0177
