# fdi-drake calibrate: detection thresholds for results/bluerov2_baselines_rls.yaml (bluerov2_heavy_baselines)
# statistic cusum; 4 fault-free runs of 1800 s (faults removed), armed from 900 s: 1 h armed in all
# calibration seeds (sensors.seed = current.seed) 1001..1004; evaluation seeds are 1, 2, ...
# target 0.01 false alarms per hour: threshold = the Gumbel fit to 12 maxima over 300 s blocks, extrapolated to that rate, and at least 1.2 x the largest value seen
# velocity_error: largest armed statistic 1.29e+05, Gumbel mu -1311 beta 2.858e+04, fitted 2.012e+05 -> threshold 2.012e+05 (gumbel fit)
# nominal_error: largest armed statistic 763.5, Gumbel mu 200.9 beta 132.9, fitted 1142 -> threshold 1142 (gumbel fit)
# isolation (when present): each parameter's tolerance is 1.5 x its largest fault-free deviation from the scaled nominal after arming; gate_rate_tol the largest fault-free direction rate
# paste into the scenario:
detection:
  statistic: cusum
  velocity_error_threshold: 201200.0
  nominal_error_threshold: 1142.0
  velocity_error_scale: [0.5883, 1.222, 0.3104, 6.488, 35.98, 6.644]
  nominal_error_scale: [0.0114, 0.01111, 0.01424, 0.0168, 0.02266, 0.003199]
  cusum_drift: 18.0
  cusum_cap: 2.0
isolation:
  rel_tols: {m11: 6080.0, m22: 3060.0, m33: 2450.0, m44: 275.0, m55: 1440.0, m66: 1150.0,
    dl1: 6990.0, dl3: 2600.0, dl5: 571.0, dq1: 250.0, dq2: 4920.0, dq3: 2360.0, dq4: 150.0,
    dq5: 15900.0, dq6: 837.0, net_weight: 2550.0, moment_z: 174.0, a11: 3420.0, a12: 3620.0,
    a13: 3820.0, a14: 4270.0, a21: 2770.0, a22: 3720.0, a23: 2790.0, a24: 3640.0,
    a35: 3160.0, a36: 2150.0, a37: 2770.0, a38: 1830.0, a41: 223.0, a42: 89.8, a43: 79.1,
    a44: 228.0, a45: 497.0, a46: 365.0, a47: 277.0, a48: 437.0, a51: 922.0, a52: 713.0,
    a53: 840.0, a54: 1160.0, a55: 2080.0, a56: 1200.0, a57: 1130.0, a58: 2040.0, a61: 701.0,
    a62: 759.0, a63: 783.0, a64: 725.0}
  zero_floors: {m12: 3390.0, m13: 148.0, m14: 2350.0, m15: 158.0, m16: 506.0, m23: 5950.0,
    m24: 1320.0, m25: 935.0, m26: 206.0, m34: 758.0, m35: 198.0, m36: 437.0, m45: 144.0,
    m46: 20.9, m56: 112.0, dl2: 25100.0, dl4: 391.0, dl6: 88.6, moment_x: 29.9, moment_y: 125.0,
    a15: 1480.0, a16: 163.0, a17: 454.0, a18: 1910.0, a25: 1420.0, a26: 220.0, a27: 112.0,
    a28: 920.0, a31: 20.8, a32: 189.0, a33: 90.2, a34: 20.9, a65: 14.0, a66: 44.9,
    a67: 55.6, a68: 4.35}
  gate_rate_tol: 0.025
