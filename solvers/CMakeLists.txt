add_library(lrfcal_solvers
  calibrate.cc
  candidates.cc
  icp.cc
  parallel.cc
  refiner.cc
  voting.cc
)
target_link_libraries(lrfcal_solvers PUBLIC lrfcal_core Ceres::ceres Threads::Threads)
