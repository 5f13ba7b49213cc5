# fdi-drake calibrate: detection thresholds for scenarios/bluerov2_heavy_noisy.yaml (bluerov2_heavy_noisy)
# statistic cusum; 2 fault-free runs of 6000 s (faults removed), armed from 1500 s: 2.5 h armed in all
# calibration seeds (sensors.seed = current.seed) 1001..1002; evaluation seeds are 1, 2, ...
# target 0.01 false alarms per hour: threshold = the Gumbel fit to 30 maxima over 300 s blocks, extrapolated to that rate, and at least 1.2 x the largest value seen
# velocity_error: largest armed statistic 6.27, Gumbel mu -0.265 beta 0.9135, fitted 6.207 -> threshold 7.524 (1.2 x largest)
# nominal_error: largest armed statistic 545.3, Gumbel mu 79.42 beta 78.64, fitted 636.6 -> threshold 654.4 (1.2 x largest)
# isolation (when present): each parameter's tolerance is 1.5 x its largest fault-free deviation from the scaled nominal after arming; gate_rate_tol the largest fault-free direction rate
# paste into the scenario:
detection:
  statistic: cusum
  velocity_error_threshold: 7.524
  nominal_error_threshold: 654.4
  velocity_error_scale: [0.01808, 0.01836, 0.02186, 0.07661, 0.0765, 0.04317]
  nominal_error_scale: [0.01141, 0.01122, 0.01436, 0.01702, 0.02222, 0.00315]
  cusum_drift: 36.0
  cusum_cap: 2.0
isolation:
  rel_tols: {m11: 0.771, m22: 0.772, m33: 0.686, m44: 0.45, m55: 0.667, m66: 0.283,
    dl1: 1.27, dl3: 1.32, dl5: 0.648, dq1: 2.52, dq2: 1.85, dq3: 2.17, dq4: 0.645,
    dq5: 1.52, dq6: 0.272, net_weight: 1.59, moment_z: 0.518, a11: 0.833, a12: 0.94,
    a13: 0.969, a14: 0.963, a21: 1.03, a22: 0.915, a23: 0.926, a24: 0.994, a35: 1.07,
    a36: 0.94, a37: 0.903, a38: 0.905, a41: 0.563, a42: 0.844, a43: 0.526, a44: 0.618,
    a45: 0.152, a46: 0.192, a47: 0.26, a48: 0.294, a51: 0.612, a52: 0.633, a53: 0.469,
    a54: 0.609, a55: 0.571, a56: 0.537, a57: 0.505, a58: 0.605, a61: 0.144, a62: 0.157,
    a63: 0.225, a64: 0.183}
  zero_floors: {m12: 5.82, m13: 5.89, m14: 0.993, m15: 1.25, m16: 1.39, m23: 7.64,
    m24: 1.46, m25: 1.17, m26: 1.06, m34: 1.33, m35: 1.22, m36: 1.25, m45: 0.164,
    m46: 0.164, m56: 0.157, dl2: 27.1, dl4: 0.612, dl6: 0.289, moment_x: 0.138, moment_y: 0.136,
    a15: 0.371, a16: 0.238, a17: 0.348, a18: 0.307, a25: 0.245, a26: 0.234, a27: 0.2,
    a28: 0.18, a31: 0.358, a32: 0.291, a33: 0.541, a34: 0.565, a65: 0.0457, a66: 0.0439,
    a67: 0.0491, a68: 0.0569}
  gate_rate_tol: 0.0337
