# Hokuyo URG-04LX-UG01 as the paper states it (section 5.1); the minimum range
# is the manual's 20 mm. Equal to the built-in model 'urg04lx'
# (tests/sensor_model_test.cc checks it).
name: urg04lx
fov_deg: 240
std_m: 0.05
max_range_m: 4
min_range_m: 0.02
linear_resolution_m: 0.001
angular_resolution_deg: 0.36
angular_std_deg: 0.01
# [range_m, minimum reflectivity detected at that range], ascending in range.
reflectivity:
  - [0, 0.02]
  - [4, 0.10]
