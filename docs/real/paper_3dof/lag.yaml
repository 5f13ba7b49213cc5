# fdi-drake identify-lag: the thrusters' lag from 1 healthy log(s): results/real/paper_3dof/healthy_1001.csv
# candidate lag (s): velocity error rms per channel | score (each channel over its least, summed)
#   0.100: 0.02476 0.02375 0.02364 | 11.678
#   0.140: 0.01373 0.01404 0.01002 | 3.000
#   0.180: 0.02127 0.01978 0.01541 | 6.752
#   0.220: 0.04675 0.04343 0.03329 | 32.203
# paste into the scenario (or merge: calibration.merge_fragment):
actuator:
  time_constant: [0.148]
