# The SICK LMS 200 of the Freiburg building 079 log (fr079_field.log) as its
# FLASER lines record it: 360 readings a sweep at -90 + i * 0.5 deg (laser
# frame, counter-clockwise), not the 180 at 1 deg of the Intel and ACES logs,
# so a model of its own: the model's beams are the ones the Cramer-Rao bound
# and the observability are computed over, and the study checks that each
# log's beam step is its model's. Centimetre steps; no echo is written as
# 81.91 m (the log's PARAM robot_front_laser_max says 80.99). std_m as in
# sick_lms200.yaml (SICK's systematic +-15 mm plus statistical 5 mm).
name: sick_lms200_half_deg
fov_deg: 180
std_m: 0.02
max_range_m: 81.91
min_range_m: 0
linear_resolution_m: 0.01
angular_resolution_deg: 0.5
