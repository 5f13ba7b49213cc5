# fdi-drake calibrate --logs: FDI settings for results/remus100/untuned.yaml (remus100) from recorded healthy logs
# statistic instantaneous; 3 log(s), assumed fault-free: ../shared/logs/remus100/healthy_1.csv.gz (7200 s), ../shared/logs/remus100/healthy_2.csv.gz (7200 s), ../shared/logs/remus100/healthy_3.csv.gz (7200 s); armed from 1200 s: 5 h armed in all
# arm time 1200 s, the scenario's: every estimate had settled before it in the logs (from 100 s)
# nominal: identified from the logs (NS-AID's estimate averaged over each log's part from 1200 s, scaled to m11 = 31.87, median over the logs, the scenario's zeros kept); the thresholds and tolerances below are computed with it
# target 0.01 false alarms per hour: threshold = the Gumbel fit to 60 maxima over 300 s blocks, extrapolated to that rate, and at least 1.2 x the largest value seen
# velocity_error: largest armed statistic 0.09254, Gumbel mu 0.06587 beta 0.00744, fitted 0.1186 -> threshold 0.1186 (gumbel fit)
# nominal_error: largest armed statistic 0.14, Gumbel mu 0.07862 beta 0.01702, fitted 0.1992 -> threshold 0.1992 (gumbel fit)
# isolation (when present): each parameter's tolerance is 1.5 x its largest fault-free deviation from the scaled nominal after arming; gate_rate_tol the largest fault-free direction rate
# what the data support: no false alarm in 5 h armed shows a rate below 0.599 per hour (3 / T, 95 %): the target 0.01 per hour is below it, an extrapolation of the Gumbel fit that the data do not show (that needs 300 h of healthy logs)
# held out, each log's largest value over the threshold from the others: velocity_error up to 0.804 x; nominal_error up to 0.764 x
# paste into the scenario:
nominal: {m11: 31.87, m22: 60.47, m33: 60.47, m44: 0.158, m55: 7.466, m66: 7.454,
  m15: 0.6206, m24: -0.6206, dl3: -20.4058, dl4: -0.179848, dl5: 2.04098, dl6: 7.40998,
  hull_drag: 6.09279, hull_lift: 16.0097, cross_flow: 97.1719, net_weight: 0.0, moment_x: 0.0,
  moment_y: 0.0, moment_z: 5.75038, rudder_y: -1.01514, rudder_n: 2.26955, stern_z: -2.39896,
  stern_m: -3.73278, prop_x1: 0.161939, prop_x2: -1.00051, prop_k1: 0.000382999, prop_k2: -0.00219926}
detection: {statistic: instantaneous, velocity_error_threshold: 0.1186, nominal_error_threshold: 0.1992,
  arm_time: 1200.0}
isolation:
  rel_tols: {m11: 0.0515, m22: 0.0515, m33: 0.0515, m44: 0.0515, m55: 0.0515, m66: 0.0515,
    m15: 0.0515, m24: 0.0515, dl3: 0.927, dl4: 7.54, dl5: 16.6, dl6: 0.262, hull_drag: 0.0507,
    hull_lift: 0.631, cross_flow: 0.254, moment_z: 0.0562, rudder_y: 2.28, rudder_n: 0.193,
    stern_z: 1.36, stern_m: 0.082, prop_x1: 0.0508, prop_x2: 0.0543, prop_k1: 0.0589,
    prop_k2: 0.0967}
  zero_floors: {net_weight: 0.115, moment_x: 0.0201, moment_y: 0.01}
  gate_rate_tol: 0.00336
