# fdi-drake calibrate: detection thresholds for results/bluerov2_baselines_nsaid.yaml (bluerov2_heavy_baselines)
# statistic cusum; 4 fault-free runs of 4000 s (faults removed), armed from 1500 s: 2.778 h armed in all
# calibration seeds (sensors.seed = current.seed) 1001..1004; evaluation seeds are 1, 2, ...
# target 0.01 false alarms per hour: threshold = the Gumbel fit to 32 maxima over 300 s blocks, extrapolated to that rate, and at least 1.2 x the largest value seen
# velocity_error: largest armed statistic 0, Gumbel mu 0 beta 0, fitted 0 -> threshold 36 (cusum_drift (never above 0))
# nominal_error: largest armed statistic 340.5, Gumbel mu 85.84 beta 59.53, fitted 507.6 -> threshold 507.6 (gumbel fit)
# isolation (when present): each parameter's tolerance is 1.5 x its largest fault-free deviation from the scaled nominal after arming; gate_rate_tol the largest fault-free direction rate
# paste into the scenario:
detection:
  statistic: cusum
  velocity_error_threshold: 36.0
  nominal_error_threshold: 507.6
  velocity_error_scale: [0.01495, 0.01537, 0.01592, 0.06965, 0.07612, 0.04354]
  nominal_error_scale: [0.01183, 0.01256, 0.01525, 0.02054, 0.02546, 0.003199]
  cusum_drift: 36.0
  cusum_cap: 2.0
isolation:
  rel_tols: {m11: 0.313, m22: 0.414, m33: 0.16, m44: 0.144, m55: 0.145, m66: 0.147,
    dl1: 0.707, dl3: 0.501, dl5: 0.239, dq1: 0.807, dq2: 0.534, dq3: 0.933, dq4: 0.265,
    dq5: 0.66, dq6: 0.119, net_weight: 1.18, moment_z: 0.0903, a11: 0.11, a12: 0.116,
    a13: 0.124, a14: 0.138, a21: 0.186, a22: 0.121, a23: 0.135, a24: 0.142, a35: 0.129,
    a36: 0.131, a37: 0.146, a38: 0.096, a41: 0.209, a42: 0.241, a43: 0.221, a44: 0.252,
    a45: 0.0869, a46: 0.0674, a47: 0.0593, a48: 0.0666, a51: 0.203, a52: 0.246, a53: 0.28,
    a54: 0.26, a55: 0.117, a56: 0.158, a57: 0.144, a58: 0.109, a61: 0.127, a62: 0.114,
    a63: 0.144, a64: 0.106}
  zero_floors: {m12: 5.67, m13: 4.66, m14: 0.632, m15: 0.64, m16: 0.55, m23: 4.31,
    m24: 0.574, m25: 0.568, m26: 0.61, m34: 0.648, m35: 0.755, m36: 0.718, m45: 0.0576,
    m46: 0.0663, m56: 0.0815, dl2: 13.1, dl4: 0.256, dl6: 0.231, moment_x: 0.0802,
    moment_y: 0.0761, a15: 0.137, a16: 0.14, a17: 0.166, a18: 0.151, a25: 0.165, a26: 0.141,
    a27: 0.146, a28: 0.182, a31: 0.159, a32: 0.196, a33: 0.138, a34: 0.201, a65: 0.0157,
    a66: 0.0128, a67: 0.0136, a68: 0.0151}
  gate_rate_tol: 0.00456
