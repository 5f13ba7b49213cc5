# fdi-drake calibrate: detection thresholds for results/bluerov2_baselines_rls.yaml (bluerov2_heavy_baselines)
# statistic cusum; 4 fault-free runs of 4000 s (faults removed), armed from 1500 s: 2.778 h armed in all
# calibration seeds (sensors.seed = current.seed) 1001..1004; evaluation seeds are 1, 2, ...
# target 0.01 false alarms per hour: threshold = the Gumbel fit to 32 maxima over 300 s blocks, extrapolated to that rate, and at least 1.2 x the largest value seen
# velocity_error: largest armed statistic 2.156, Gumbel mu -0.09101 beta 0.3534, fitted 2.413 -> threshold 2.587 (1.2 x largest)
# nominal_error: largest armed statistic 340.5, Gumbel mu 85.84 beta 59.53, fitted 507.6 -> threshold 507.6 (gumbel fit)
# isolation (when present): each parameter's tolerance is 1.5 x its largest fault-free deviation from the scaled nominal after arming; gate_rate_tol the largest fault-free direction rate
# paste into the scenario:
detection:
  statistic: cusum
  velocity_error_threshold: 2.587
  nominal_error_threshold: 507.6
  velocity_error_scale: [0.01528, 0.01649, 0.0155, 0.08741, 0.12, 0.0446]
  nominal_error_scale: [0.01183, 0.01256, 0.01525, 0.02054, 0.02546, 0.003199]
  cusum_drift: 36.0
  cusum_cap: 2.0
isolation:
  rel_tols: {m11: 0.125, m22: 0.0787, m33: 0.0574, m44: 0.0434, m55: 0.0809, m66: 0.087,
    dl1: 0.374, dl3: 0.0889, dl5: 0.0778, dq1: 0.812, dq2: 0.222, dq3: 0.0929, dq4: 0.0578,
    dq5: 0.324, dq6: 0.069, net_weight: 0.0873, moment_z: 0.117, a11: 0.177, a12: 0.145,
    a13: 0.189, a14: 0.243, a21: 0.187, a22: 0.214, a23: 0.173, a24: 0.18, a35: 0.103,
    a36: 0.0759, a37: 0.077, a38: 0.0824, a41: 0.45, a42: 0.409, a43: 0.48, a44: 0.375,
    a45: 0.0418, a46: 0.0421, a47: 0.0338, a48: 0.0384, a51: 0.152, a52: 0.241, a53: 0.218,
    a54: 0.195, a55: 0.0875, a56: 0.0821, a57: 0.0861, a58: 0.0873, a61: 0.103, a62: 0.0743,
    a63: 0.0866, a64: 0.0794}
  zero_floors: {m12: 0.618, m13: 0.474, m14: 0.142, m15: 0.39, m16: 0.2, m23: 0.842,
    m24: 0.203, m25: 0.217, m26: 0.105, m34: 0.135, m35: 0.171, m36: 0.445, m45: 0.01,
    m46: 0.01, m56: 0.029, dl2: 9.29, dl4: 0.0539, dl6: 0.02, moment_x: 0.0118, moment_y: 0.0224,
    a15: 0.15, a16: 0.0973, a17: 0.0924, a18: 0.154, a25: 0.11, a26: 0.0813, a27: 0.0957,
    a28: 0.108, a31: 0.223, a32: 0.259, a33: 0.212, a34: 0.235, a65: 0.01, a66: 0.01,
    a67: 0.01, a68: 0.01}
  gate_rate_tol: 0.00209
