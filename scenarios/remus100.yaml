# The REMUS 100 from its logs (issue 17; ../shared/MODELS-REMUS100.md): a torpedo AUV
# under its own depth and heading autopilots, logged at 10 Hz by an independent
# simulator. Work in progress: this file reads the shared logs as they are and sets the
# FDI's model of its actuators and sensors; its thresholds and tolerances are not yet
# calibrated (docs/models.md, "REMUS 100 against its logs").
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

detection:
  arm_time: 1200.0

isolation:
  method: relative
  gate: true
  average_window: 30.0
  persistence: 4
