# The SICK LMS 200 of the ACES (UT Austin) log (aces_field.log) as its FLASER
# lines record it: 180 readings a sweep at -90 + i * 1 deg (laser frame,
# counter-clockwise), like sick_lms200.yaml, but no echo is written as
# 50.00 m, not 81.83 m: beyond 50 m this laser reports nothing, and a model
# with a longer range would count far walls as seen in the Cramer-Rao bound.
# Centimetre steps; std_m as in sick_lms200.yaml (SICK's systematic +-15 mm
# plus statistical 5 mm).
name: sick_lms200_aces
fov_deg: 180
std_m: 0.02
max_range_m: 50
min_range_m: 0
linear_resolution_m: 0.01
angular_resolution_deg: 1
