# fdi-drake identify-lag: the thrusters' lag from 1 healthy log(s): results/real/other_3dof/healthy_1001.csv
# candidate lag (s): velocity error rms per channel | score (each channel over its least, summed)
#   0.200: 0.02675 0.02618 0.02023 | 6.169
#   0.250: 0.01969 0.02013 0.01247 | 3.000
#   0.300: 0.03292 0.02954 0.02151 | 7.923
#   0.350: 0.06385 0.05352 0.03810 | 26.917
# paste into the scenario (or merge: calibration.merge_fragment):
actuator:
  time_constant: [0.245]
