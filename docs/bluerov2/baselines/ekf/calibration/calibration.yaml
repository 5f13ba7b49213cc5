# fdi-drake calibrate: detection thresholds for results/bluerov2_baselines_ekf.yaml (bluerov2_heavy_baselines)
# statistic cusum; 4 fault-free runs of 4000 s (faults removed), armed from 1500 s: 2.778 h armed in all
# calibration seeds (sensors.seed = current.seed) 1001..1004; evaluation seeds are 1, 2, ...
# target 0.01 false alarms per hour: threshold = the Gumbel fit to 32 maxima over 300 s blocks, extrapolated to that rate, and at least 1.2 x the largest value seen
# velocity_error: largest armed statistic 6.833, Gumbel mu -0.2356 beta 1.058, fitted 7.264 -> threshold 8.199 (1.2 x largest)
# nominal_error: largest armed statistic 340.5, Gumbel mu 85.84 beta 59.53, fitted 507.6 -> threshold 507.6 (gumbel fit)
# isolation (when present): each parameter's tolerance is 1.5 x its largest fault-free deviation from the scaled nominal after arming; gate_rate_tol the largest fault-free direction rate
# paste into the scenario:
detection:
  statistic: cusum
  velocity_error_threshold: 8.199
  nominal_error_threshold: 507.6
  velocity_error_scale: [0.01235, 0.01294, 0.01695, 0.01981, 0.0247, 0.003515]
  nominal_error_scale: [0.01183, 0.01256, 0.01525, 0.02054, 0.02546, 0.003199]
  cusum_drift: 36.0
  cusum_cap: 2.0
isolation:
  rel_tols: {m11: 0.0844, m22: 0.0699, m33: 0.0418, m44: 0.0278, m55: 0.0359, m66: 0.0285,
    dl1: 0.0388, dl3: 0.0397, dl5: 0.0316, dq1: 0.124, dq2: 0.0531, dq3: 0.0404, dq4: 0.028,
    dq5: 0.0404, dq6: 0.0301, net_weight: 0.0481, moment_z: 0.0258, a11: 0.0462, a12: 0.0649,
    a13: 0.075, a14: 0.0699, a21: 0.0654, a22: 0.0406, a23: 0.0752, a24: 0.0334, a35: 0.0395,
    a36: 0.0422, a37: 0.0394, a38: 0.0399, a41: 0.0209, a42: 0.0267, a43: 0.0236,
    a44: 0.0188, a45: 0.027, a46: 0.0299, a47: 0.0299, a48: 0.0281, a51: 0.0242, a52: 0.035,
    a53: 0.0394, a54: 0.0222, a55: 0.0328, a56: 0.0374, a57: 0.039, a58: 0.0356, a61: 0.0289,
    a62: 0.0291, a63: 0.0301, a64: 0.0303}
  zero_floors: {m12: 0.0483, m13: 0.0622, m14: 0.0104, m15: 0.0129, m16: 0.01, m23: 0.0574,
    m24: 0.0178, m25: 0.0123, m26: 0.01, m34: 0.0103, m35: 0.01, m36: 0.01, m45: 0.01,
    m46: 0.01, m56: 0.01, dl2: 4.01, dl4: 0.01, dl6: 0.01, moment_x: 0.01, moment_y: 0.01,
    a15: 0.01, a16: 0.0186, a17: 0.0117, a18: 0.0143, a25: 0.01, a26: 0.0635, a27: 0.0515,
    a28: 0.0136, a31: 0.045, a32: 0.0869, a33: 0.0429, a34: 0.0904, a65: 0.01, a66: 0.01,
    a67: 0.01, a68: 0.01}
  gate_rate_tol: 0.000109
