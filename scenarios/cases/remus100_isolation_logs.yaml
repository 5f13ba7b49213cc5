# The REMUS 100's logs with known faults that its isolation tolerances and settle time are
# calibrated on (make isolation-remus100):
#   fdi-drake calibrate-isolation scenarios/remus100.yaml \
#       --cases scenarios/cases/remus100_isolation_logs.yaml --logs LOG ... --out DIR
# Each case names a log by its file name and gives its fault, as
# scenarios/cases/remus100_twin_logs.yaml wrote it (the identified twin under its
# autopilot, make twin-logs-remus100); every other log given (the three shared healthy
# logs, the twin's healthy one) is fault-free. The shared fault logs are never given.
- name: rudder_0.5
  faults: [{time: 3600.0, scale: {rudder_y: 0.5, rudder_n: 0.5}}]
- name: propeller_0.7
  faults: [{time: 3600.0, scale: {prop_x1: 0.7, prop_x2: 0.7, prop_k1: 0.7, prop_k2: 0.7}}]
- name: stern_0.5
  faults: [{time: 3600.0, scale: {stern_z: 0.5, stern_m: 0.5}}]
- name: flood_5N
  faults: [{time: 3600.0, offset: {net_weight: 5.0}}]
- name: fouled_hull
  faults: [{time: 3600.0, scale: {hull_drag: 1.5}}]
