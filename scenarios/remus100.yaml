# The REMUS 100 from its logs (issue 17; ../shared/MODELS-REMUS100.md): a torpedo AUV
# under its own depth and heading autopilots, logged at 10 Hz by an independent
# simulator. This file reads the shared logs as they are and sets the FDI's model of its
# actuators and sensors; the nominal and thresholds are calibrate --logs's on the three
# healthy logs (make calibrate-remus100, the fragment docs/remus100/calibration/
# calibration.yaml pasted below), the isolation tolerances calibrate-isolation --logs's
# on those and the twin's fault logs (make isolation-remus100, pasted after it; the
# study, with the fault logs and the leave-one-out: docs/studies/remus100.md).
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
  # ... through a steady current fitted to them (v - water track, forgetting over 300 s,
  # long against the 120 s heading legs): the water track's 0.02 m/s noise per sample
  # would sit on every lift, drag and fin term (docs/studies/remus100.md)
  current_fit_time: 300.0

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
  m15: 0.6206, m24: -0.6206, dl3: 34.3296, dl4: 0.649909, dl5: 12.3979, dl6: 7.67958,
  hull_drag: 6.11268, hull_lift: 46.8124, cross_flow: 127.867, net_weight: 0.0, moment_x: 0.0,
  moment_y: 0.0, moment_z: 5.96821, rudder_y: -3.13826, rudder_n: 2.61924, stern_z: -7.99271,
  stern_m: -3.74805, prop_x1: 0.162148, prop_x2: -0.998399, prop_k1: 0.000384833,
  prop_k2: -0.00218915}

detection: {  # calibrate --logs
  # rms over 30 s of the residuals, each channel over its healthy level: the healthy
  # logs' largest instantaneous errors come at the manoeuvres (a new heading, depth and
  # propeller speed every 120-400 s), where the model is least exact; a fault's error
  # persists (docs/studies/remus100.md, "Detection")
  statistic: rms, window: 30.0, velocity_error_threshold: 4.533, nominal_error_threshold: 3.583,
  velocity_error_scale: [0.01042, 0.009914, 0.01101, 0.01806, 0.002175, 0.002484],
  nominal_error_scale: [0.01066, 0.01006, 0.01125, 0.02174, 0.00224, 0.002565],
  arm_time: 1200.0}

isolation:
  method: relative
  gate: true
  average_window: 30.0
  persistence: 4
  # a fault set named only after a detection: calibrated on two healthy logs, the third
  # got 14 decided {drag} reports with no alarm (make leave-one-out-remus100, healthy_1)
  after_detection: true
  # a parameter whose tolerance is over 40 % names no component (fdi.components): chosen
  # on the twin logs (any value from rudder_n's 0.308, which must name the rudder, to
  # hull_lift's 0.613 lets the same parameters name their parts), not on the shared
  # fault logs (docs/studies/remus100.md)
  naming_max_tolerance: 0.4
  # the healthy logs' tolerances widened by the twin's fault logs (how far a part that did
  # not change moves while another re-converges): make isolation-remus100, the fragment
  # docs/remus100/isolation/calibration.yaml pasted (docs/studies/remus100.md)
  settle_time: 0.0
  rel_tols: {m11: 0.076, m22: 0.076, m33: 0.076, m44: 0.076, m55: 0.076, m66: 0.076,
    m15: 0.076, m24: 0.076, dl3: 1.5, dl4: 2.17, dl5: 2.54, dl6: 1.27,
    hull_drag: 0.285, hull_lift: 0.613, cross_flow: 0.921, moment_z: 0.087,
    rudder_y: 2.58, rudder_n: 0.308, stern_z: 2.69, stern_m: 0.0991, prop_x1: 0.157,
    prop_x2: 0.137, prop_k1: 0.0785, prop_k2: 0.0783}
  zero_floors: {net_weight: 0.0707, moment_x: 0.0163, moment_y: 0.01}
  gate_rate_tol: 0.00187
