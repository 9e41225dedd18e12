add_library(lrfcal_solvers calibrate.cc icp.cc refiner.cc)
    target_link_libraries(lrfcal_solvers PUBLIC lrfcal_core Ceres::ceres)
