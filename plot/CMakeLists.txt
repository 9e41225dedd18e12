add_library(lrfcal_plot
  calibration_plot.cc
  network_plot.cc
  plot.cc
)
# cairo stays out of the headers (plot.h declares cairo_t only), so it is a
# private dependency.
target_link_libraries(lrfcal_plot PUBLIC lrfcal_solvers PRIVATE PkgConfig::CAIRO)
