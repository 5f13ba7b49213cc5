# fdi-drake calibrate-isolation: isolation tolerances for results/real/other_3dof/calibrated.yaml (its identified twin, seed 1001) (paper_3dof_other (identified twin))
# runs: fault-free, t2 x0.5, t3 x0.5 (the scenario's own faults never run)
# each tolerance is 1.5 x the largest deviation from the scaled nominal while unchanged, where the gate is open after arming; symmetric thrusters' entries pooled
# settle_time: the smallest candidate with no wrong report in any held-out faulted run
# each tolerance at least the scenario's (its healthy logs'): 31 kept (d1_11, d1_22, d2_11, d2_22, d3_11, d3_22, d3_33, net_weight, buoy_x, a11, a12, a31, a32, a11_rev, a12_rev, a23_rev, a32_rev, a33_rev, d1_12, d1_23, d2_12, d2_13, d2_23, d3_12, d3_13, d3_23, a21, a22, a13_rev, a21_rev, a22_rev)
# paste into the scenario:
isolation:
  settle_time: 0.0
  rel_tols:
    m11: 0.0936
    m22: 0.144
    m33: 0.0936
    d1_11: 0.207
    d1_22: 0.239
    d1_33: 0.613
    d2_11: 0.176
    d2_22: 0.163
    d2_33: 0.638
    d3_11: 0.142
    d3_22: 0.186
    d3_33: 0.381
    net_weight: 0.451
    buoy_x: 0.218
    buoy_z: 0.322
    a11: 0.186
    a12: 0.262
    a23: 0.191
    a31: 0.283
    a32: 0.274
    a33: 0.294
    a11_rev: 0.274
    a12_rev: 0.254
    a23_rev: 0.301
    a31_rev: 0.908
    a32_rev: 0.318
    a33_rev: 0.45
  zero_floors:
    m12: 0.0528
    d1_12: 0.184
    d1_13: 0.236
    d1_23: 0.179
    d2_12: 0.184
    d2_13: 0.226
    d2_23: 0.152
    d3_12: 0.308
    d3_13: 0.212
    d3_23: 0.17
    a13: 0.208
    a21: 0.318
    a22: 0.534
    a13_rev: 0.294
    a21_rev: 0.386
    a22_rev: 0.275
