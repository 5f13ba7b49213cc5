# fdi-drake calibrate: detection thresholds for results/bluerov2_baselines_ekf.yaml (bluerov2_heavy_baselines)
# statistic cusum; 4 fault-free runs of 4000 s (faults removed), armed from 1500 s: 2.778 h armed in all
# calibration seeds (sensors.seed = current.seed) 1001..1004; evaluation seeds are 1, 2, ...
# target 0.01 false alarms per hour: threshold = the Gumbel fit to 32 maxima over 300 s blocks, extrapolated to that rate, and at least 1.2 x the largest value seen
# velocity_error: largest armed statistic 9.175, Gumbel mu -0.3691 beta 1.28, fitted 8.702 -> threshold 11.01 (1.2 x largest)
# nominal_error: largest armed statistic 340.5, Gumbel mu 85.84 beta 59.53, fitted 507.6 -> threshold 507.6 (gumbel fit)
# isolation (when present): each parameter's tolerance is 1.5 x its largest fault-free deviation from the scaled nominal after arming; gate_rate_tol the largest fault-free direction rate
# paste into the scenario:
detection:
  statistic: cusum
  velocity_error_threshold: 11.01
  nominal_error_threshold: 507.6
  velocity_error_scale: [0.01248, 0.01284, 0.01653, 0.01504, 0.01866, 0.003552]
  nominal_error_scale: [0.01183, 0.01256, 0.01525, 0.02054, 0.02546, 0.003199]
  cusum_drift: 36.0
  cusum_cap: 2.0
isolation:
  rel_tols: {m11: 0.0847, m22: 0.0737, m33: 0.0404, m44: 0.0307, m55: 0.0361, m66: 0.0328,
    dl1: 0.0401, dl3: 0.0403, dl5: 0.029, dq1: 0.127, dq2: 0.0628, dq3: 0.0421, dq4: 0.0342,
    dq5: 0.0726, dq6: 0.0299, net_weight: 0.178, moment_z: 0.0309, a11: 0.0599, a12: 0.0594,
    a13: 0.0756, a14: 0.0721, a21: 0.0633, a22: 0.0477, a23: 0.0642, a24: 0.0369,
    a35: 0.0484, a36: 0.0392, a37: 0.0437, a38: 0.0494, a41: 0.0297, a42: 0.0458,
    a43: 0.0324, a44: 0.0464, a45: 0.0325, a46: 0.0316, a47: 0.037, a48: 0.0316, a51: 0.0302,
    a52: 0.0301, a53: 0.0359, a54: 0.0337, a55: 0.0293, a56: 0.0394, a57: 0.0398,
    a58: 0.0337, a61: 0.0302, a62: 0.0297, a63: 0.0294, a64: 0.0299}
  zero_floors: {m12: 0.272, m13: 0.218, m14: 0.0236, m15: 0.042, m16: 0.0202, m23: 0.17,
    m24: 0.0388, m25: 0.0279, m26: 0.0169, m34: 0.0276, m35: 0.029, m36: 0.025, m45: 0.01,
    m46: 0.01, m56: 0.01, dl2: 3.5, dl4: 0.0127, dl6: 0.01, moment_x: 0.01, moment_y: 0.01,
    a15: 0.0217, a16: 0.0184, a17: 0.0193, a18: 0.0178, a25: 0.0223, a26: 0.0161,
    a27: 0.014, a28: 0.0156, a31: 0.027, a32: 0.0672, a33: 0.0449, a34: 0.0862, a65: 0.01,
    a66: 0.01, a67: 0.01, a68: 0.01}
  gate_rate_tol: 0.000132
