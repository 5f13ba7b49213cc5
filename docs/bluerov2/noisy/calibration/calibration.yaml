# fdi-drake calibrate: detection thresholds for scenarios/bluerov2_heavy_noisy.yaml (bluerov2_heavy_noisy)
# statistic cusum; 4 fault-free runs of 6000 s (faults removed), armed from 1500 s: 5 h armed in all
# calibration seeds (sensors.seed = current.seed) 1001..1004; evaluation seeds are 1, 2, ...
# target 0.01 false alarms per hour: threshold = the Gumbel fit to 60 maxima over 300 s blocks, extrapolated to that rate, and at least 1.2 x the largest value seen
# velocity_error: largest armed statistic 0, Gumbel mu 0 beta 0, fitted 0 -> threshold 36 (cusum_drift (never above 0))
# nominal_error: largest armed statistic 471.9, Gumbel mu 87.76 beta 69.65, fitted 581.2 -> threshold 581.2 (gumbel fit)
# isolation (when present): each parameter's tolerance is 1.5 x its largest fault-free deviation from the scaled nominal after arming; gate_rate_tol the largest fault-free direction rate
# paste into the scenario:
detection:
  statistic: cusum
  velocity_error_threshold: 36.0
  nominal_error_threshold: 581.2
  velocity_error_scale: [0.01494, 0.01538, 0.01591, 0.06869, 0.07608, 0.04133]
  nominal_error_scale: [0.01184, 0.01253, 0.01527, 0.02046, 0.02573, 0.00317]
  cusum_drift: 36.0
  cusum_cap: 2.0
isolation:
  rel_tols: {m11: 0.326, m22: 0.423, m33: 0.154, m44: 0.157, m55: 0.185, m66: 0.193,
    dl1: 0.744, dl3: 0.564, dl5: 0.235, dq1: 0.81, dq2: 0.591, dq3: 0.937, dq4: 0.276,
    dq5: 0.677, dq6: 0.179, net_weight: 1.21, moment_z: 0.113, a11: 0.134, a12: 0.158,
    a13: 0.132, a14: 0.154, a21: 0.212, a22: 0.198, a23: 0.14, a24: 0.171, a35: 0.145,
    a36: 0.133, a37: 0.158, a38: 0.125, a41: 0.223, a42: 0.235, a43: 0.207, a44: 0.254,
    a45: 0.108, a46: 0.109, a47: 0.105, a48: 0.0873, a51: 0.199, a52: 0.28, a53: 0.282,
    a54: 0.269, a55: 0.141, a56: 0.17, a57: 0.17, a58: 0.142, a61: 0.188, a62: 0.168,
    a63: 0.193, a64: 0.192}
  zero_floors: {m12: 5.65, m13: 4.7, m14: 0.638, m15: 0.652, m16: 0.583, m23: 4.91,
    m24: 0.695, m25: 0.567, m26: 0.678, m34: 0.768, m35: 0.759, m36: 0.713, m45: 0.0583,
    m46: 0.0727, m56: 0.0946, dl2: 17.1, dl4: 0.266, dl6: 0.233, moment_x: 0.087,
    moment_y: 0.086, a15: 0.144, a16: 0.14, a17: 0.166, a18: 0.177, a25: 0.165, a26: 0.14,
    a27: 0.146, a28: 0.183, a31: 0.162, a32: 0.197, a33: 0.141, a34: 0.203, a65: 0.0162,
    a66: 0.0134, a67: 0.0139, a68: 0.0152}
  gate_rate_tol: 0.00456
