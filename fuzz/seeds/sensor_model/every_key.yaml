name: "lidar 2"
fov_deg: 270
std_m: 0.03
max_range_m: 30
min_range_m: 0.1
linear_resolution_m: 0
angular_resolution_deg: 0.25
angular_std_deg: 0.005
reflectivity: [[0, 0.02], [10.5, 0.05], [30, 0.1]]
