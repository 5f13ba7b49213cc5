# rov4dof_calibrated.yaml with isolation.scales: per_block: the relative isolation fits
# the heave row's scale apart from the others' (README.md, "One scale per block").
# Everything below `faults:` is the calibration made again with per_block, as README.md
# says (calibrate --logs on the healthy log, rov4dof.yaml with isolation.scales: per_block);
# its tolerances differ from rov4dof_calibrated.yaml's by at most 5 %. From the
# repository's root:
#   PYTHONPATH=examples/rov4dof fdi-drake run examples/rov4dof/rov4dof_per_block.yaml --out out/per_block
model: rov4dof.model:MODEL
duration: 3000.0        # s
faults:
  # Thruster 1 (port aft) at half thrust: its column of A (a31 is a structural zero).
  - {time: 1500.0, scale: {a11: 0.5, a21: 0.5, a41: 0.5}}
nominal: {m11: 16.0, m22: 20.9637, m33: 23.811, m44: 0.44564, dl1: 5.96587, dl2: 9.0073,
  dl3: 10.9952, dl4: 0.499682, dq1: 25.0536, dq2: 44.9079, dq3: 54.9146, dq4: 1.18281,
  net_weight: -1.8312, a11: 28.1716, a12: 28.1726, a13: 0.0, a14: 0.0, a21: -10.2506,
  a22: 10.2529, a23: 19.988, a24: 0.0, a31: 0.0, a32: 0.0, a33: 0.0, a34: 22.8955,
  a41: 5.37665, a42: -5.37751, a43: 1.97705, a44: 0.0}
detection: {statistic: instantaneous, velocity_error_threshold: 0.03937, nominal_error_threshold: 0.01347}
isolation:
  method: relative
  gate: true
  scales: per_block  # one scale for the heave row, one for the rest (README.md)
  rel_tols: {m11: 0.0158, m22: 0.0104, m33: 0.01, m44: 0.0403, dl1: 0.0875, dl2: 0.0153,
    dl3: 0.01, dl4: 0.026, dq1: 0.0499, dq2: 0.0153, dq3: 0.01, dq4: 0.0382, net_weight: 0.01,
    a11: 0.0163, a12: 0.0182, a21: 0.0203, a22: 0.031, a23: 0.0142, a34: 0.01, a41: 0.0202,
    a42: 0.0215, a43: 0.0279}
  zero_floors: {a13: 0.0143, a14: 0.0117, a24: 0.0103, a31: 0.01, a32: 0.01, a33: 0.01,
    a44: 0.01}
  gate_rate_tol: 6.99e-05
