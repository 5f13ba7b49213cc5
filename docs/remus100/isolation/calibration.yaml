# fdi-drake calibrate-isolation: isolation tolerances for results/remus100/healthy.yaml (on 9 logs) (remus100)
# logs: healthy_1, healthy_2, healthy_3, healthy_0.5_at_90, rudder_0.5, propeller_0.7, stern_0.5, flood_5N, fouled_hull (the faults their cases give)
# each tolerance is 1.5 x the largest deviation from the scaled nominal while unchanged, where the gate is open after arming; symmetric thrusters' entries pooled
# settle_time: given (--settle-time); the held-out reports in isolation_tolerances.json are for the record
# each tolerance at least the scenario's (its healthy logs'): 0 kept (none)
# paste into the scenario:
isolation:
  settle_time: 0.0
  rel_tols:
    m11: 0.076
    m22: 0.076
    m33: 0.076
    m44: 0.076
    m55: 0.076
    m66: 0.076
    m15: 0.076
    m24: 0.076
    dl3: 1.5
    dl4: 2.17
    dl5: 2.54
    dl6: 1.27
    hull_drag: 0.285
    hull_lift: 0.613
    cross_flow: 0.921
    moment_z: 0.087
    rudder_y: 2.58
    rudder_n: 0.308
    stern_z: 2.69
    stern_m: 0.0991
    prop_x1: 0.157
    prop_x2: 0.137
    prop_k1: 0.0785
    prop_k2: 0.0783
  zero_floors:
    net_weight: 0.0707
    moment_x: 0.0163
    moment_y: 0.01
