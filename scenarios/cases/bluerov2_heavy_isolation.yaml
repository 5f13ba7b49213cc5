# The runs with OTHER faults than scenarios/bluerov2_heavy.yaml's (T5 at half thrust, then
# a payload) that its isolation tolerances and settle time are calibrated on:
#   fdi-drake calibrate-isolation scenarios/bluerov2_heavy.yaml \
#       --cases scenarios/cases/bluerov2_heavy_isolation.yaml --out DIR
# (the fault-free run is always made). T6, T7, T8 each at half thrust (their columns of A
# x0.5) at 2000 s; T6's run then a payload unlike the study's: mass +10 % (the diagonal of
# M), drag +50 % (linear and quadratic) at 4000 s, over the study's 6000 s; T7's and T8's
# runs end at 4000 s.
- name: "T6 half, payload +10 % / +50 %"
  faults:
    - time: 2000.0
      scale: {a16: 0.5, a26: 0.5, a36: 0.5, a46: 0.5, a56: 0.5, a66: 0.5}
    - time: 4000.0
      scale: {m11: 1.1, m22: 1.1, m33: 1.1, m44: 1.1, m55: 1.1, m66: 1.1,
              dl1: 1.5, dl2: 1.5, dl3: 1.5, dl4: 1.5, dl5: 1.5, dl6: 1.5,
              dq1: 1.5, dq2: 1.5, dq3: 1.5, dq4: 1.5, dq5: 1.5, dq6: 1.5}
- name: T7 half
  duration: 4000.0
  faults:
    - time: 2000.0
      scale: {a17: 0.5, a27: 0.5, a37: 0.5, a47: 0.5, a57: 0.5, a67: 0.5}
- name: T8 half
  duration: 4000.0
  faults:
    - time: 2000.0
      scale: {a18: 0.5, a28: 0.5, a38: 0.5, a48: 0.5, a58: 0.5, a68: 0.5}
