# The SICK LMS 200 of the classic CARMEN logs (Intel Research Lab, ACES,
# FR079) as their FLASER lines record it: 180 readings a sweep at
# -90 + i * 1 deg (laser frame, counter-clockwise), ranges in centimetre mode
# (1 cm steps, no echo written as 81.83 m in the Intel log; the driver's cm
# mode reaches 81.92 m, Player sicklms200 driver documentation).
# std_m: SICK's typical systematic error of the LMS 200, +-15 mm, plus its
# statistical error, 5 mm (1 sigma), as the LMS 200 technical description
# gives them (mm mode, 1-8 m); SICK counts the sum as a single measurement's
# maximum error. The paper likewise takes its URG's datasheet accuracy as its
# STD (section 5.1). Against a map made from other sweeps, their SLAM poses
# add 2-4 cm (experiments/data/README.md).
name: sick_lms200
fov_deg: 180
std_m: 0.02
max_range_m: 81.83
min_range_m: 0
linear_resolution_m: 0.01
angular_resolution_deg: 1
