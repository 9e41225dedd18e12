add_library(lrfcal_solvers
  calibrate.cc
  internal/angle_sweep.cc
  internal/branch_and_bound.cc
  internal/candidates.cc
  internal/grid_search.cc
  internal/icp.cc
  internal/parallel.cc
  internal/pose_fit.cc
  internal/range_model.cc
  internal/refiner.cc
  internal/vertex_matching.cc
  internal/voting.cc
  audit.cc
  monitor.cc
  network.cc
)
target_link_libraries(lrfcal_solvers PUBLIC lrfcal_core lrfcal_features Threads::Threads)
