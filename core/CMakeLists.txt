add_library(lrfcal_core
  carmen_log.cc
  distance_field.cc
  error.cc
  file_io.cc
  internal/text_fields.cc
  internal/wall_builder.cc
  internal/yaml_reader.cc
  laser_scan_csv.cc
  map.cc
  map_points.cc
  map_dxf.cc
  map_index.cc
  map_ros.cc
  observability.cc
  pose2.cc
  preprocess.cc
  scan.cc
  sensor_model.cc
  simulator.cc
)
# "core/map.h" from the source tree, or from include/lrfcal once installed
# (cmake/install.cmake).
target_include_directories(lrfcal_core PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:include/lrfcal>)
target_include_directories(lrfcal_core SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_link_libraries(lrfcal_core
  PUBLIC Eigen3::Eigen glog::glog
  PRIVATE ${PCL_LIBRARIES} yaml-cpp PNG::PNG)
