# fdi-drake calibrate: detection thresholds for results/bluerov2_baselines_rls.yaml (bluerov2_heavy_baselines)
# statistic cusum; 4 fault-free runs of 4000 s (faults removed), armed from 1500 s: 2.778 h armed in all
# calibration seeds (sensors.seed = current.seed) 1001..1004; evaluation seeds are 1, 2, ...
# target 0.01 false alarms per hour: threshold = the Gumbel fit to 32 maxima over 300 s blocks, extrapolated to that rate, and at least 1.2 x the largest value seen
# velocity_error: largest armed statistic 1402, Gumbel mu -51.76 beta 194.1, fitted 1323 -> threshold 1683 (1.2 x largest)
# nominal_error: largest armed statistic 340.5, Gumbel mu 85.84 beta 59.53, fitted 507.6 -> threshold 507.6 (gumbel fit)
# isolation (when present): each parameter's tolerance is 1.5 x its largest fault-free deviation from the scaled nominal after arming; gate_rate_tol the largest fault-free direction rate
# paste into the scenario:
detection:
  statistic: cusum
  velocity_error_threshold: 1683.0
  nominal_error_threshold: 507.6
  velocity_error_scale: [0.01751, 0.01801, 0.01656, 0.1611, 0.2474, 0.09617]
  nominal_error_scale: [0.01183, 0.01256, 0.01525, 0.02054, 0.02546, 0.003199]
  cusum_drift: 36.0
  cusum_cap: 2.0
isolation:
  rel_tols: {m11: 0.647, m22: 0.644, m33: 0.597, m44: 0.294, m55: 0.44, m66: 0.337,
    dl1: 1.27, dl3: 0.63, dl5: 0.574, dq1: 21.8, dq2: 0.94, dq3: 0.531, dq4: 0.522,
    dq5: 2.75, dq6: 0.994, net_weight: 0.591, moment_z: 0.548, a11: 0.732, a12: 0.793,
    a13: 1.38, a14: 1.48, a21: 0.883, a22: 0.749, a23: 0.711, a24: 0.741, a35: 0.667,
    a36: 0.462, a37: 0.67, a38: 0.5, a41: 1.16, a42: 1.47, a43: 1.46, a44: 1.27, a45: 0.451,
    a46: 0.382, a47: 0.343, a48: 0.394, a51: 0.79, a52: 0.994, a53: 1.2, a54: 1.03,
    a55: 0.439, a56: 0.346, a57: 0.362, a58: 0.42, a61: 0.913, a62: 0.779, a63: 1.03,
    a64: 1.08}
  zero_floors: {m12: 5.85, m13: 1.63, m14: 0.537, m15: 0.934, m16: 0.781, m23: 3.17,
    m24: 0.445, m25: 0.634, m26: 0.72, m34: 0.396, m35: 0.571, m36: 1.68, m45: 0.0309,
    m46: 0.0355, m56: 0.0789, dl2: 25.4, dl4: 0.275, dl6: 0.122, moment_x: 0.0481,
    moment_y: 0.0662, a15: 0.417, a16: 0.419, a17: 0.338, a18: 0.421, a25: 0.27, a26: 0.264,
    a27: 0.284, a28: 0.271, a31: 0.679, a32: 0.748, a33: 0.694, a34: 0.722, a65: 0.0207,
    a66: 0.0293, a67: 0.0262, a68: 0.0249}
  gate_rate_tol: 0.00969
