# fdi-drake calibrate --logs: FDI settings for results/remus100/untuned.yaml (remus100) from recorded healthy logs
# statistic rms; 3 log(s), assumed fault-free: ../shared/logs/remus100/healthy_1.csv.gz (7200 s), ../shared/logs/remus100/healthy_2.csv.gz (7200 s), ../shared/logs/remus100/healthy_3.csv.gz (7200 s); armed from 1200 s: 5 h armed in all
# arm time 1200 s, the scenario's: every estimate had settled before it in the logs (from 500 s)
# nominal: identified from the logs (NS-AID's estimate averaged over each log's part from 1200 s, scaled to m11 = 31.87, median over the logs, the scenario's zeros kept); the thresholds and tolerances below are computed with it
# target 0.01 false alarms per hour: threshold = the Gumbel fit to 60 maxima over 300 s blocks, extrapolated to that rate, and at least 1.2 x the largest value seen
# velocity_error: largest armed statistic 3.778, Gumbel mu 2.744 beta 0.2265, fitted 4.349 -> threshold 4.533 (1.2 x largest)
# nominal_error: largest armed statistic 2.589, Gumbel mu 1.615 beta 0.2777, fitted 3.583 -> threshold 3.583 (gumbel fit)
# isolation (when present): each parameter's tolerance is 1.5 x its largest fault-free deviation from the scaled nominal after arming; gate_rate_tol the largest fault-free direction rate
# what the data support: no false alarm in 5 h armed shows a rate below 0.599 per hour (3 / T, 95 %): the target 0.01 per hour is below it, an extrapolation of the Gumbel fit that the data do not show (that needs 300 h of healthy logs)
# held out, each log's largest value over the threshold from the others: velocity_error up to 0.869 x; nominal_error up to 0.729 x
# paste into the scenario:
nominal: {m11: 31.87, m22: 60.47, m33: 60.47, m44: 0.158, m55: 7.466, m66: 7.454,
  m15: 0.6206, m24: -0.6206, dl3: 34.3296, dl4: 0.649909, dl5: 12.3979, dl6: 7.67958,
  hull_drag: 6.11268, hull_lift: 46.8124, cross_flow: 127.867, net_weight: 0.0, moment_x: 0.0,
  moment_y: 0.0, moment_z: 5.96821, rudder_y: -3.13826, rudder_n: 2.61924, stern_z: -7.99271,
  stern_m: -3.74805, prop_x1: 0.162148, prop_x2: -0.998399, prop_k1: 0.000384833,
  prop_k2: -0.00218915}
detection:
  statistic: rms
  velocity_error_threshold: 4.533
  nominal_error_threshold: 3.583
  velocity_error_scale: [0.01042, 0.009914, 0.01101, 0.01806, 0.002175, 0.002484]
  nominal_error_scale: [0.01066, 0.01006, 0.01125, 0.02174, 0.00224, 0.002565]
  window: 30.0
  arm_time: 1200.0
isolation:
  rel_tols: {m11: 0.0451, m22: 0.0451, m33: 0.0451, m44: 0.0451, m55: 0.0451, m66: 0.0451,
    m15: 0.0451, m24: 0.0451, dl3: 0.932, dl4: 0.748, dl5: 0.552, dl6: 0.172, hull_drag: 0.0444,
    hull_lift: 0.386, cross_flow: 0.239, moment_z: 0.0534, rudder_y: 0.407, rudder_n: 0.0958,
    stern_z: 0.685, stern_m: 0.0594, prop_x1: 0.0458, prop_x2: 0.0453, prop_k1: 0.0465,
    prop_k2: 0.0495}
  zero_floors: {net_weight: 0.0707, moment_x: 0.01, moment_y: 0.01}
  gate_rate_tol: 0.00187
