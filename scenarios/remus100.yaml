# The REMUS 100 from its logs (issue 17; ../shared/MODELS-REMUS100.md): a torpedo AUV
# under its own depth and heading autopilots, logged at 10 Hz by an independent
# simulator. Work in progress: this file reads the shared logs as they are and sets the
# FDI's model of its actuators and sensors; the nominal, thresholds and tolerances are
# calibrate --logs's on the three healthy logs (make calibrate-remus100, the fragment
# docs/remus100/calibration/calibration.yaml pasted below; docs/models.md, "The REMUS 100
# against its logs", also for the leave-one-out: make leave-one-out-remus100).
name: remus100
model: remus100
log_period: 0.5         # s: the detector's sampling and the logs

gains:
  alpha: 1.0
  # The mass block is held at the published values: on these logs (quasi-static, pitch
  # and roll rates at the sensors' noise) the inertias wander (m44 x4.6 in 600 s at
  # gamma_M 0.003) and MODELS-REMUS100.md's offline fit does not determine them either.
  gamma_M: 0.0
  gamma_D: 0.03         # each parameter's nominal rate gamma / alpha = 0.03 per s
  gamma_G: 0.03         # (natural weights over the published envelope: remus100's
  gamma_a: 0.03         # gain_weights)
  hold_scale: true
  velocity_noise_std: [0.01, 0.01, 0.01, 0.002, 0.002, 0.002]   # the DVL's and gyros'

sensors:
  water_track: true     # the log's ur, vr, wr: the model is in the velocity through the water

actuator:
  time_constant: [0.1, 0.1, 1.0]   # s: fins, propeller (published)

log:
  time: t
  position: [x, y, z]
  euler: [phi, theta, psi]
  v: [u, v, w, p, q, r]
  water_track: [ur, vr, wr]
  xi: [rudder, stern, rpm]

# the vehicle's healthy model, identified from the logs (calibrate --logs)
nominal: {m11: 31.87, m22: 60.47, m33: 60.47, m44: 0.158, m55: 7.466, m66: 7.454,
  m15: 0.6206, m24: -0.6206, dl3: -20.4058, dl4: -0.179848, dl5: 2.04098, dl6: 7.40998,
  hull_drag: 6.09279, hull_lift: 16.0097, cross_flow: 97.1719, net_weight: 0.0, moment_x: 0.0,
  moment_y: 0.0, moment_z: 5.75038, rudder_y: -1.01514, rudder_n: 2.26955, stern_z: -2.39896,
  stern_m: -3.73278, prop_x1: 0.161939, prop_x2: -1.00051, prop_k1: 0.000382999, prop_k2: -0.00219926}

detection: {  # calibrate --logs
  statistic: instantaneous, velocity_error_threshold: 0.1186, nominal_error_threshold: 0.1992,
  arm_time: 1200.0}

isolation:
  method: relative
  gate: true
  average_window: 30.0
  persistence: 4
  rel_tols: {m11: 0.0515, m22: 0.0515, m33: 0.0515, m44: 0.0515, m55: 0.0515, m66: 0.0515,
    m15: 0.0515, m24: 0.0515, dl3: 0.927, dl4: 7.54, dl5: 16.6, dl6: 0.262, hull_drag: 0.0507,
    hull_lift: 0.631, cross_flow: 0.254, moment_z: 0.0562, rudder_y: 2.28, rudder_n: 0.193,
    stern_z: 1.36, stern_m: 0.082, prop_x1: 0.0508, prop_x2: 0.0543, prop_k1: 0.0589,
    prop_k2: 0.0967}
  zero_floors: {net_weight: 0.115, moment_x: 0.0201, moment_y: 0.01}
  gate_rate_tol: 0.00336
