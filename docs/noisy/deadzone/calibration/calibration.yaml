# fdi-drake calibrate: detection thresholds for scenarios/paper_3dof_noisy_deadzone.yaml (paper_3dof_noisy_deadzone)
# statistic cusum; 12 fault-free runs of 3600 s (faults removed), armed from 600 s: 10 h armed in all
# calibration seeds (sensors.seed = current.seed) 1001..1012; evaluation seeds are 1, 2, ...
# target 0.01 false alarms per hour: threshold = the Gumbel fit to 120 maxima over 300 s blocks, extrapolated to that rate, and at least 1.2 x the largest value seen
# velocity_error: largest armed statistic 13.13, Gumbel mu 0.7007 beta 2.213, fitted 16.38 -> threshold 16.38 (gumbel fit)
# nominal_error: largest armed statistic 232.1, Gumbel mu 39.57 beta 24.26, fitted 211.4 -> threshold 278.6 (1.2 x largest)
# isolation (when present): each parameter's tolerance is 1.5 x its largest fault-free deviation from the scaled nominal after arming; gate_rate_tol the largest fault-free direction rate
# paste into the scenario:
detection:
  statistic: cusum
  velocity_error_threshold: 16.38
  nominal_error_threshold: 278.6
  velocity_error_scale: [0.01312, 0.01342, 0.01111]
  nominal_error_scale: [0.008572, 0.0082, 0.006491]
  cusum_drift: 18.0
  cusum_cap: 2.0
isolation:
  rel_tols: {m11: 0.047, m22: 0.0552, m33: 0.0698, d1_11: 0.0891, d1_22: 0.0976, d1_33: 0.0908,
    d2_11: 0.0904, d2_22: 0.0826, d2_33: 0.104, d3_11: 0.0726, d3_22: 0.0827, d3_33: 0.0772,
    net_weight: 0.171, buoy_x: 0.0694, buoy_z: 0.0602, a11: 0.0616, a12: 0.0566, a23: 0.0669,
    a31: 0.0741, a32: 0.0837, a33: 0.067}
  zero_floors: {m12: 0.012, d1_12: 0.0598, d1_13: 0.0558, d1_23: 0.0645, d2_12: 0.0791,
    d2_13: 0.0808, d2_23: 0.0855, d3_12: 0.0867, d3_13: 0.0693, d3_23: 0.0643, a13: 0.0714,
    a21: 0.0954, a22: 0.0874}
  gate_rate_tol: 0.000496
