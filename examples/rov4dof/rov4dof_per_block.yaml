# rov4dof_calibrated.yaml with isolation.scales: per_block: the relative isolation fits
# the heave row's scale apart from the others' (README.md, "One scale per block").
# Everything below `faults:` is the calibration made again with per_block, as README.md
# says (calibrate --logs on the healthy log, rov4dof.yaml with isolation.scales: per_block);
# its tolerances differ from rov4dof_calibrated.yaml's by at most 3 %. From the
# repository's root:
#   PYTHONPATH=examples/rov4dof fdi-drake run examples/rov4dof/rov4dof_per_block.yaml --out out/per_block
model: rov4dof.model:MODEL
duration: 3000.0        # s
faults:
  # Thruster 1 (port aft) at half thrust: its column of A (a31 is a structural zero).
  - {time: 1500.0, scale: {a11: 0.5, a21: 0.5, a41: 0.5}}
nominal: {m11: 16.0, m22: 20.9717, m33: 23.8317, m44: 0.446474, dl1: 5.98731, dl2: 9.00779,
  dl3: 11.0031, dl4: 0.499525, dq1: 25.0105, dq2: 44.9215, dq3: 54.9688, dq4: 1.18675,
  net_weight: -1.83285, a11: 28.1766, a12: 28.1771, a13: 0.0, a14: 0.0, a21: -10.2531,
  a22: 10.2546, a23: 19.9903, a24: 0.0, a31: 0.0, a32: 0.0, a33: 0.0, a34: 22.9155,
  a41: 5.38952, a42: -5.39, a43: 1.98207, a44: 0.0}
detection: {statistic: instantaneous, velocity_error_threshold: 0.02347, nominal_error_threshold: 0.01067,
  arm_time: 900.0, nominal: given}
isolation:
  method: relative
  gate: true
  scales: per_block  # one scale for the heave row, one for the rest (README.md)
  rel_tols: {m11: 0.01, m22: 0.01, m33: 0.01, m44: 0.03, dl1: 0.0133, dl2: 0.0134,
    dl3: 0.01, dl4: 0.0146, dq1: 0.0194, dq2: 0.01, dq3: 0.01, dq4: 0.022, net_weight: 0.01,
    a11: 0.01, a12: 0.01, a21: 0.0129, a22: 0.0182, a23: 0.01, a34: 0.01, a41: 0.016,
    a42: 0.0156, a43: 0.0178}
  zero_floors: {a13: 0.01, a14: 0.01, a24: 0.01, a31: 0.01, a32: 0.01, a33: 0.01,
    a44: 0.01}
  gate_rate_tol: 4.01e-05
  nominal: given
