# fdi-drake identify-lag: the thrusters' lag from 1 healthy log(s): results/real/paper_3dof/healthy_1001.csv
# candidate lag (s): velocity error rms per channel | score (each channel over its least, summed)
#   0.100: 0.02478 0.02368 0.02351 | 11.200
#   0.140: 0.01409 0.01426 0.01016 | 3.000
#   0.180: 0.02165 0.02003 0.01584 | 6.762
#   0.220: 0.04718 0.04351 0.03386 | 31.612
# paste into the scenario (or merge: calibration.merge_fragment):
actuator:
  time_constant: [0.147]
