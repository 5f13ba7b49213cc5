# fdi-drake identify-lag: the thrusters' lag from 1 healthy log(s): results/real/bluerov2/healthy_1001.csv
# candidate lag (s): velocity error rms per channel | score (each channel over its least, summed)
#   0.100: 0.01777 0.01775 0.01665 0.10003 0.08939 0.06168 | 7.428
#   0.140: 0.01642 0.01680 0.01583 0.07851 0.08153 0.05608 | 6.000
#   0.180: 0.01643 0.01706 0.01637 0.08467 0.08885 0.06118 | 6.642
#   0.220: 0.01751 0.01818 0.01782 0.11046 0.10953 0.07348 | 9.077
# paste into the scenario (or merge: calibration.merge_fragment):
actuator:
  time_constant: [0.148]
