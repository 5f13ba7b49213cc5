# fdi-drake calibrate-isolation: isolation tolerances for scenarios/paper_3dof_real.yaml (its identified twin, seed 1001) (paper_3dof_real (identified twin))
# runs: fault-free, t2 x0.5, t3 x0.5 (the scenario's own faults never run)
# each tolerance is 1.5 x the largest deviation from the scaled nominal while unchanged, where the gate is open after arming; symmetric thrusters' entries pooled
# settle_time: the smallest candidate with no wrong report in any held-out faulted run
# each tolerance at least the scenario's (its healthy logs'): 37 kept (m11, m22, m33, d1_11, d1_33, d2_11, d2_22, d3_11, d3_22, d3_33, net_weight, buoy_x, buoy_z, a23, a31, a33, a11_rev, a12_rev, a23_rev, a31_rev, a33_rev, m12, d1_12, d1_13, d1_23, d2_12, d2_13, d2_23, d3_12, d3_13, d3_23, a13, a21, a22, a13_rev, a21_rev, a22_rev)
# paste into the scenario:
isolation:
  settle_time: 500.0
  rel_tols:
    m11: 0.0419
    m22: 0.0737
    m33: 0.0419
    d1_11: 0.131
    d1_22: 0.126
    d1_33: 0.195
    d2_11: 0.0969
    d2_22: 0.0982
    d2_33: 0.164
    d3_11: 0.109
    d3_22: 0.0993
    d3_33: 0.0987
    net_weight: 0.239
    buoy_x: 0.116
    buoy_z: 0.122
    a11: 0.0946
    a12: 0.0731
    a23: 0.0794
    a31: 0.219
    a32: 0.0859
    a33: 0.0866
    a11_rev: 0.112
    a12_rev: 0.104
    a23_rev: 0.113
    a31_rev: 0.442
    a32_rev: 0.12
    a33_rev: 0.133
  zero_floors:
    m12: 0.0317
    d1_12: 0.107
    d1_13: 0.0997
    d1_23: 0.0847
    d2_12: 0.118
    d2_13: 0.0656
    d2_23: 0.115
    d3_12: 0.136
    d3_13: 0.11
    d3_23: 0.0737
    a13: 0.178
    a21: 0.244
    a22: 0.162
    a13_rev: 0.146
    a21_rev: 0.184
    a22_rev: 0.248
