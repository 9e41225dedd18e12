add_library(lrfcal_solvers
  angle_sweep.cc
  branch_and_bound.cc
  calibrate.cc
  candidates.cc
  grid_search.cc
  icp.cc
  network.cc
  parallel.cc
  pose_fit.cc
  refiner.cc
  vertex_matching.cc
  voting.cc
)
target_link_libraries(lrfcal_solvers PUBLIC lrfcal_core lrfcal_features Threads::Threads)
