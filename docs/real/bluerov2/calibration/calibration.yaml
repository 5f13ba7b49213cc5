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
  rel_tols: {m11: 0.127, m22: 0.198, m33: 0.121, m44: 0.147, m55: 0.15, m66: 0.114,
    dl1: 0.63, dl3: 0.426, dl5: 0.243, dq1: 0.744, dq2: 0.611, dq3: 0.672, dq4: 0.184,
    dq5: 0.398, dq6: 0.156, net_weight: 0.7, moment_z: 0.068, a11: 0.127, a12: 0.14,
    a13: 0.144, a14: 0.138, a21: 0.129, a22: 0.143, a23: 0.157, a24: 0.137, a35: 0.15,
    a36: 0.141, a37: 0.153, a38: 0.158, a41: 0.133, a42: 0.218, a43: 0.175, a44: 0.234,
    a45: 0.111, a46: 0.11, a47: 0.109, a48: 0.0934, a51: 0.177, a52: 0.241, a53: 0.26,
    a54: 0.335, a55: 0.102, a56: 0.121, a57: 0.0912, a58: 0.116, a61: 0.0588, a62: 0.076,
    a63: 0.106, a64: 0.0866, a11_rev: 0.26, a12_rev: 0.161, a13_rev: 0.181, a14_rev: 0.167,
    a21_rev: 0.163, a22_rev: 0.132, a23_rev: 0.194, a24_rev: 0.148, a35_rev: 0.188,
    a36_rev: 0.182, a37_rev: 0.166, a38_rev: 0.223, a41_rev: 0.279, a42_rev: 0.254,
    a43_rev: 0.185, a44_rev: 0.296, a45_rev: 0.116, a46_rev: 0.119, a47_rev: 0.129,
    a48_rev: 0.137, a51_rev: 0.214, a52_rev: 0.361, a53_rev: 0.32, a54_rev: 0.242,
    a55_rev: 0.128, a56_rev: 0.158, a57_rev: 0.144, a58_rev: 0.121, a61_rev: 0.0593,
    a62_rev: 0.0751, a63_rev: 0.0706, a64_rev: 0.11}
  zero_floors: {m12: 6.02, m13: 5.99, m14: 0.954, m15: 1.37, m16: 1.44, m23: 7.32,
    m24: 1.15, m25: 0.936, m26: 1.08, m34: 1.05, m35: 1.17, m36: 1.19, m45: 0.131,
    m46: 0.18, m56: 0.196, dl2: 40.0, dl4: 0.55, dl6: 0.582, moment_x: 0.159, moment_y: 0.161,
    a15: 0.263, a16: 0.255, a17: 0.256, a18: 0.202, a25: 0.265, a26: 0.342, a27: 0.278,
    a28: 0.275, a31: 0.229, a32: 0.296, a33: 0.337, a34: 0.172, a65: 0.0345, a66: 0.0372,
    a67: 0.0401, a68: 0.0374, a15_rev: 0.271, a16_rev: 0.256, a17_rev: 0.262, a18_rev: 0.255,
    a25_rev: 0.411, a26_rev: 0.396, a27_rev: 0.327, a28_rev: 0.409, a31_rev: 0.202,
    a32_rev: 0.32, a33_rev: 0.256, a34_rev: 0.251, a65_rev: 0.0342, a66_rev: 0.0406,
    a67_rev: 0.0432, a68_rev: 0.0263}
  gate_rate_tol: 0.00582
