# fdi-drake calibrate: detection thresholds for scenarios/bluerov2_heavy.yaml (bluerov2_heavy)
# statistic instantaneous; 1 fault-free runs of 6000 s (faults removed), armed from 1500 s: 1.25 h armed in all
# calibration seeds (sensors.seed = current.seed) 1001..1001; evaluation seeds are 1, 2, ...
# target 0.01 false alarms per hour: threshold = the Gumbel fit to 15 maxima over 300 s blocks, extrapolated to that rate, and at least 1.2 x the largest value seen
# velocity_error: largest armed statistic 0.1011, Gumbel mu 0.04032 beta 0.01693, fitted 0.1603 -> threshold 0.1603 (gumbel fit)
# nominal_error: largest armed statistic 0, Gumbel mu 0 beta 0, fitted 0 -> threshold 0 (gumbel fit)
# isolation (when present): each parameter's tolerance is 1.5 x its largest fault-free deviation from the scaled nominal after arming; gate_rate_tol the largest fault-free direction rate
# paste into the scenario:
detection: {statistic: instantaneous, velocity_error_threshold: 0.1603, nominal_error_threshold: 0.0}
isolation:
  rel_tols: {m11: 0.115, m22: 0.0863, m33: 0.044, m44: 0.16, m55: 0.22, m66: 0.195,
    dl1: 0.261, dl3: 0.0825, dl5: 0.179, dq1: 0.156, dq2: 0.122, dq3: 0.113, dq4: 0.634,
    dq5: 0.653, dq6: 0.23, net_weight: 0.144, moment_z: 0.176, a11: 0.11, a12: 0.135,
    a13: 0.073, a14: 0.104, a21: 0.0452, a22: 0.0815, a23: 0.0456, a24: 0.0915, a35: 0.0361,
    a36: 0.0432, a37: 0.0329, a38: 0.0535, a41: 0.111, a42: 0.299, a43: 0.0912, a44: 0.332,
    a45: 0.172, a46: 0.156, a47: 0.097, a48: 0.13, a51: 0.176, a52: 0.127, a53: 0.227,
    a54: 0.234, a55: 0.179, a56: 0.18, a57: 0.163, a58: 0.202, a61: 0.2, a62: 0.2,
    a63: 0.221, a64: 0.207}
  zero_floors: {m12: 1.01, m13: 1.33, m14: 0.177, m15: 0.28, m16: 0.166, m23: 1.99,
    m24: 0.453, m25: 0.203, m26: 0.222, m34: 0.234, m35: 0.229, m36: 0.156, m45: 0.0445,
    m46: 0.0262, m56: 0.0312, dl2: 4.13, dl4: 0.416, dl6: 0.0618, moment_x: 0.0391,
    moment_y: 0.045, a15: 0.0965, a16: 0.155, a17: 0.0338, a18: 0.0752, a25: 0.144,
    a26: 0.118, a27: 0.126, a28: 0.14, a31: 0.046, a32: 0.0537, a33: 0.0403, a34: 0.0382,
    a65: 0.01, a66: 0.01, a67: 0.0186, a68: 0.013}
  gate_rate_tol: 0.0012
