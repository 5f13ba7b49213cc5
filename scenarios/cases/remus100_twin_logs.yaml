# Logs of the shared REMUS 100 logs' format with faults and currents they do not have
# (issue 17: "other components, other current directions and speeds up to 0.5 m/s"),
# written by tools/remus100_twin_logs.py from the model's own plant under its autopilot
# (make twin-logs-remus100; the table: docs/remus100/twin_logs.md). A case: a name, a
# steady current (speed m/s, direction deg NED, towards), the mission's seed (its
# headings, depths and propeller speeds, and the sensors' noise) and optionally a fault
# (scale and offset per parameter of scenarios/remus100.yaml's model) at fault_time.
duration: 7200.0
fault_time: 3600.0
cases:
  - name: healthy_0.5_at_90
    current: {speed: 0.5, direction: 90}
    mission_seed: 11
  - name: rudder_0.5
    current: {speed: 0.4, direction: -150}
    mission_seed: 12
    fault: {scale: {rudder_y: 0.5, rudder_n: 0.5}}
  - name: propeller_0.7
    current: {speed: 0.5, direction: 150}
    mission_seed: 13
    fault: {scale: {prop_x1: 0.7, prop_x2: 0.7, prop_k1: 0.7, prop_k2: 0.7}}
  - name: stern_0.5
    current: {speed: 0.1, direction: 0}
    mission_seed: 14
    fault: {scale: {stern_z: 0.5, stern_m: 0.5}}
  - name: flood_5N
    current: {speed: 0.5, direction: -90}
    mission_seed: 15
    fault: {offset: {net_weight: 5.0}}
  - name: fouled_hull
    current: {speed: 0.3, direction: 60}
    mission_seed: 16
    fault: {scale: {hull_drag: 1.5}}
