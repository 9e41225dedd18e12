# ROS map_server map of plan.csv: cell centres fall on the walls.
image: plan.pgm
resolution: 0.25
origin: [-0.125, -0.125, 0.0]
negate: 0
occupied_thresh: 0.65
free_thresh: 0.196
