add_library(lrfcal_core
  error.cc
  internal/carmen_log.cc
  internal/distance_field.cc
  internal/file_io.cc
  internal/laser_scan_csv.cc
  internal/map_dxf.cc
  internal/map_index.cc
  internal/map_points.cc
  internal/map_ros.cc
  internal/preprocess.cc
  internal/text_fields.cc
  internal/wall_builder.cc
  internal/yaml_reader.cc
  map.cc
  observability.cc
  pose2.cc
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
