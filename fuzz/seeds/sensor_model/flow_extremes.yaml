{fov_deg: 360, std_m: 1e-3, max_range_m: 1e5, min_range_m: 0, linear_resolution_m: 1, angular_resolution_deg: 360}
