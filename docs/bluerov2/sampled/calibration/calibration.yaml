# fdi-drake calibrate: detection thresholds for results/bluerov2_heavy_sampled.yaml (bluerov2_heavy_sampled)
# statistic cusum; 4 fault-free runs of 6000 s (faults removed), armed from 1500 s: 5 h armed in all
# calibration seeds (sensors.seed = current.seed) 1001..1004; evaluation seeds are 1, 2, ...
# target 0.01 false alarms per hour: threshold = the Gumbel fit to 60 maxima over 300 s blocks, extrapolated to that rate, and at least 1.2 x the largest value seen
# velocity_error: largest armed statistic 0, Gumbel mu 0 beta 0, fitted 0 -> threshold 36 (cusum_drift (never above 0))
# nominal_error: largest armed statistic 461.7, Gumbel mu 83.63 beta 70.14, fitted 580.5 -> threshold 580.5 (gumbel fit)
# isolation (when present): each parameter's tolerance is 1.5 x its largest fault-free deviation from the scaled nominal after arming; gate_rate_tol the largest fault-free direction rate
# paste into the scenario:
detection:
  statistic: cusum
  velocity_error_threshold: 36.0
  nominal_error_threshold: 580.5
  velocity_error_scale: [0.01521, 0.0155, 0.01646, 0.06834, 0.07486, 0.04095]
  nominal_error_scale: [0.0122, 0.01283, 0.01599, 0.02049, 0.02559, 0.003505]
  cusum_drift: 36.0
  cusum_cap: 2.0
isolation:
  rel_tols: {m11: 0.302, m22: 0.39, m33: 0.163, m44: 0.137, m55: 0.167, m66: 0.182,
    dl1: 0.694, dl3: 0.567, dl5: 0.26, dq1: 0.817, dq2: 0.612, dq3: 1.03, dq4: 0.266,
    dq5: 0.659, dq6: 0.161, net_weight: 1.2, moment_z: 0.111, a11: 0.122, a12: 0.173,
    a13: 0.14, a14: 0.149, a21: 0.208, a22: 0.195, a23: 0.133, a24: 0.182, a35: 0.143,
    a36: 0.131, a37: 0.152, a38: 0.12, a41: 0.203, a42: 0.226, a43: 0.215, a44: 0.262,
    a45: 0.112, a46: 0.114, a47: 0.101, a48: 0.0887, a51: 0.203, a52: 0.291, a53: 0.282,
    a54: 0.274, a55: 0.134, a56: 0.173, a57: 0.166, a58: 0.144, a61: 0.183, a62: 0.173,
    a63: 0.192, a64: 0.186}
  zero_floors: {m12: 5.54, m13: 4.51, m14: 0.624, m15: 0.663, m16: 0.562, m23: 4.71,
    m24: 0.691, m25: 0.557, m26: 0.626, m34: 0.809, m35: 0.745, m36: 0.665, m45: 0.0592,
    m46: 0.073, m56: 0.0943, dl2: 15.9, dl4: 0.285, dl6: 0.242, moment_x: 0.0869,
    moment_y: 0.0805, a15: 0.142, a16: 0.137, a17: 0.157, a18: 0.176, a25: 0.17, a26: 0.137,
    a27: 0.145, a28: 0.191, a31: 0.162, a32: 0.188, a33: 0.144, a34: 0.204, a65: 0.0159,
    a66: 0.0128, a67: 0.0143, a68: 0.0149}
  gate_rate_tol: 0.00473
