# fdi-drake calibrate --logs: FDI settings for results/real/bluerov2/untuned.yaml (bluerov2_heavy_real) from recorded healthy logs
# statistic cusum; 4 log(s), assumed fault-free: results/real/bluerov2/healthy_1001.csv (6000 s), results/real/bluerov2/healthy_1002.csv (6000 s), results/real/bluerov2/healthy_1003.csv (6000 s), results/real/bluerov2/healthy_1004.csv (6000 s); armed from 1500 s: 5 h armed in all
# arm time 1500 s, the scenario's: every estimate had settled before it in the logs (from 500 s)
# nominal: identified from the logs (NS-AID's estimate averaged over each log's part from 1500 s, scaled to m11 = 19.86, median over the logs, the scenario's zeros kept); the thresholds and tolerances below are computed with it
# target 0.01 false alarms per hour: threshold = the Gumbel fit to 60 maxima over 300 s blocks, extrapolated to that rate, and at least 1.2 x the largest value seen
# velocity_error: largest armed statistic 2.725, Gumbel mu -0.1129 beta 0.2743, fitted 1.83; at drift x 0.694: Gumbel mu 1.804 beta 6.582 -> threshold 48.44 (sparse cusum, 1 of 60 block maxima above 0: gumbel fit at drift x 0.694)
# nominal_error: largest armed statistic 323.1, Gumbel mu 74.83 beta 60.74, fitted 505.2 -> threshold 505.2 (gumbel fit)
# isolation (when present): each parameter's tolerance is 1.5 x its largest fault-free deviation from the scaled nominal after arming; gate_rate_tol the largest fault-free direction rate
# what the data support: no false alarm in 5 h armed shows a rate below 0.599 per hour (3 / T, 95 %): the target 0.01 per hour is below it, an extrapolation of the Gumbel fit that the data do not show (that needs 300 h of healthy logs)
# held out, each log's largest value over the threshold from the others: velocity_error up to 0 x; nominal_error up to 0.639 x
# paste into the scenario:
nominal: {m11: 19.86, m12: 0.0, m13: 0.0, m14: 0.0, m15: 0.0, m16: 0.0, m22: 21.0627,
  m23: 0.0, m24: 0.0, m25: 0.0, m26: 0.0, m33: 33.9475, m34: 0.0, m35: 0.0, m36: 0.0,
  m44: 0.572061, m45: 0.0, m46: 0.0, m55: 0.471123, m56: 0.0, m66: 0.7527, dl1: 16.1406,
  dl2: 0.0, dl3: 35.2588, dl4: 0.0, dl5: 0.994295, dl6: 0.0, dq1: 137.166, dq2: 227.348,
  dq3: 196.785, dq4: 1.5294, dq5: 0.713125, dq6: 1.7781, net_weight: 0.94883, moment_x: 0.0,
  moment_y: 0.0, moment_z: 1.52899, a11: 0.780274, a12: 0.754568, a13: -0.800619,
  a14: -0.793675, a15: 0.0, a16: 0.0, a17: 0.0, a18: 0.0, a21: -0.759026, a22: 0.798372,
  a23: -0.76556, a24: 0.802638, a25: 0.0, a26: 0.0, a27: 0.0, a28: 0.0, a31: 0.0,
  a32: 0.0, a33: 0.0, a34: 0.0, a35: -1.0394, a36: -1.053, a37: -1.04619, a38: -1.0413,
  a41: 0.0845717, a42: -0.0848603, a43: 0.08595, a44: -0.080287, a45: -0.286484, a46: 0.28319,
  a47: -0.284174, a48: 0.281972, a51: 0.0805344, a52: 0.0760992, a53: -0.076505, a54: -0.0740402,
  a55: 0.158251, a56: 0.158058, a57: -0.157673, a58: -0.159176, a61: -0.225582, a62: 0.22526,
  a63: 0.225793, a64: -0.21835, a65: 0.0, a66: 0.0, a67: 0.0, a68: 0.0, a11_rev: 0.559768,
  a12_rev: 0.579424, a13_rev: -0.629513, a14_rev: -0.625335, a15_rev: 0.0, a16_rev: 0.0,
  a17_rev: 0.0, a18_rev: 0.0, a21_rev: -0.652389, a22_rev: 0.657259, a23_rev: -0.651481,
  a24_rev: 0.651406, a25_rev: 0.0, a26_rev: 0.0, a27_rev: 0.0, a28_rev: 0.0, a31_rev: 0.0,
  a32_rev: 0.0, a33_rev: 0.0, a34_rev: 0.0, a35_rev: -0.846295, a36_rev: -0.86565,
  a37_rev: -0.834767, a38_rev: -0.840436, a41_rev: 0.060998, a42_rev: -0.0591273,
  a43_rev: 0.0640303, a44_rev: -0.0592758, a45_rev: -0.227421, a46_rev: 0.224688,
  a47_rev: -0.223415, a48_rev: 0.223846, a51_rev: 0.0578795, a52_rev: 0.056305, a53_rev: -0.0617967,
  a54_rev: -0.0618778, a55_rev: 0.126274, a56_rev: 0.125183, a57_rev: -0.12595, a58_rev: -0.126006,
  a61_rev: -0.197661, a62_rev: 0.199592, a63_rev: 0.198289, a64_rev: -0.203021, a65_rev: 0.0,
  a66_rev: 0.0, a67_rev: 0.0, a68_rev: 0.0}
detection:
  statistic: cusum
  velocity_error_threshold: 48.44
  nominal_error_threshold: 505.2
  velocity_error_scale: [0.01639, 0.01674, 0.01594, 0.07793, 0.08158, 0.0563]
  nominal_error_scale: [0.01395, 0.01513, 0.01589, 0.1006, 0.09517, 0.1298]
  cusum_drift: 36.0
  cusum_cap: 2.0
  arm_time: 1500.0
isolation:
  rel_tols: {m11: 0.0888, m22: 0.18, m33: 0.115, m44: 0.141, m55: 0.161, m66: 0.123,
    dl1: 0.618, dl3: 0.412, dl5: 0.235, dq1: 0.725, dq2: 0.578, dq3: 0.678, dq4: 0.2,
    dq5: 0.401, dq6: 0.213, net_weight: 0.701, moment_z: 0.0673, a11: 0.135, a12: 0.105,
    a13: 0.114, a14: 0.123, a21: 0.118, a22: 0.141, a23: 0.157, a24: 0.125, a35: 0.155,
    a36: 0.136, a37: 0.136, a38: 0.146, a41: 0.156, a42: 0.211, a43: 0.173, a44: 0.253,
    a45: 0.108, a46: 0.106, a47: 0.0891, a48: 0.0837, a51: 0.187, a52: 0.249, a53: 0.275,
    a54: 0.34, a55: 0.117, a56: 0.128, a57: 0.109, a58: 0.112, a61: 0.142, a62: 0.142,
    a63: 0.166, a64: 0.15, a11_rev: 0.261, a12_rev: 0.163, a13_rev: 0.186, a14_rev: 0.18,
    a21_rev: 0.191, a22_rev: 0.192, a23_rev: 0.213, a24_rev: 0.16, a35_rev: 0.174,
    a36_rev: 0.175, a37_rev: 0.141, a38_rev: 0.178, a41_rev: 0.283, a42_rev: 0.276,
    a43_rev: 0.19, a44_rev: 0.271, a45_rev: 0.113, a46_rev: 0.115, a47_rev: 0.118,
    a48_rev: 0.129, a51_rev: 0.236, a52_rev: 0.361, a53_rev: 0.323, a54_rev: 0.251,
    a55_rev: 0.117, a56_rev: 0.168, a57_rev: 0.157, a58_rev: 0.136, a61_rev: 0.0729,
    a62_rev: 0.0776, a63_rev: 0.0652, a64_rev: 0.0749}
  zero_floors: {m12: 6.07, m13: 6.04, m14: 0.973, m15: 1.4, m16: 1.46, m23: 7.28,
    m24: 1.15, m25: 0.945, m26: 1.06, m34: 1.04, m35: 1.16, m36: 1.22, m45: 0.132,
    m46: 0.18, m56: 0.197, dl2: 41.1, dl4: 0.558, dl6: 0.571, moment_x: 0.16, moment_y: 0.162,
    a15: 0.263, a16: 0.259, a17: 0.257, a18: 0.199, a25: 0.271, a26: 0.349, a27: 0.282,
    a28: 0.27, a31: 0.23, a32: 0.291, a33: 0.337, a34: 0.174, a65: 0.033, a66: 0.0364,
    a67: 0.0405, a68: 0.0375, a15_rev: 0.274, a16_rev: 0.254, a17_rev: 0.263, a18_rev: 0.253,
    a25_rev: 0.411, a26_rev: 0.393, a27_rev: 0.333, a28_rev: 0.41, a31_rev: 0.205,
    a32_rev: 0.329, a33_rev: 0.254, a34_rev: 0.256, a65_rev: 0.0347, a66_rev: 0.0411,
    a67_rev: 0.0437, a68_rev: 0.0253}
  gate_rate_tol: 0.00582
