# The paper's simulated LRF (Sousa, Vale and Ventura, ICINCO 2015, section 4.1).
# Equal to the built-in model 'sim180' (tests/sensor_model_test.cc checks it).
name: sim180
fov_deg: 180
std_m: 0.05
max_range_m: 100
min_range_m: 0.02
linear_resolution_m: 0.001
angular_resolution_deg: 0.5
angular_std_deg: 0.01
# [range_m, minimum reflectivity detected at that range], ascending in range:
# a 10% target at full range, almost anything up close.
reflectivity:
  - [0, 0.02]
  - [100, 0.10]
