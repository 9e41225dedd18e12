# The library as a CMake package (issue 7). `cmake --install build` puts the
# static libraries in lib/, the headers in include/lrfcal/ (folder layout
# kept: include/lrfcal/core/map.h), the command in bin/ and the package in
# lib/cmake/lrfcal/, so that a consumer writes
#   find_package(lrfcal REQUIRED)
#   target_link_libraries(app PRIVATE lrfcal::lrfcal)
# and includes <lrfcal/lrfcal.h>. Included from the top CMakeLists.txt once
# the library folders are added.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# The public headers use std::optional: callers compile as C++17 too.
target_compile_features(lrfcal_core PUBLIC cxx_std_17)

# lrfcal::lrfcal: what a caller of <lrfcal/lrfcal.h> links, in this tree and
# installed. The target is lrfcal_library because lrfcal is the command.
add_library(lrfcal_library INTERFACE)
set_target_properties(lrfcal_library PROPERTIES EXPORT_NAME lrfcal)
target_include_directories(lrfcal_library INTERFACE
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(lrfcal_library INTERFACE lrfcal_solvers)
add_library(lrfcal::lrfcal ALIAS lrfcal_library)

set(LRFCAL_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/lrfcal)

# lrfcal_plot is installed too, as a component of its own (COMPONENTS plot):
# the calibration plot is useful to callers, but it links cairo, and static
# libraries hand their link dependencies to the consumer; apart, the
# default package does not make every consumer find cairo.
install(TARGETS lrfcal_core lrfcal_features lrfcal_solvers lrfcal_library
  EXPORT lrfcalTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS lrfcal_plot
  EXPORT lrfcalPlotTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS lrfcal RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# The public headers alone (docs/ARCHITECTURE.md, "Layers, and what is public"): what
# <lrfcal/lrfcal.h> and the plot component declare. Everything under an
# internal/ folder is the implementation's and is not installed; a public
# header never includes one. Folder layout kept: include/lrfcal/core/map.h.
set(LRFCAL_PUBLIC_HEADERS
  core/error.h
  core/fit_types.h
  core/map.h
  core/observability.h
  core/pose2.h
  core/scan.h
  core/sensor_model.h
  core/simulator.h
  solvers/calibrate.h
  solvers/monitor.h
  solvers/network.h
  plot/calibration_plot.h
  plot/network_plot.h
  plot/plot.h)
foreach(header ${LRFCAL_PUBLIC_HEADERS})
  get_filename_component(folder ${header} DIRECTORY)
  install(FILES ${PROJECT_SOURCE_DIR}/${header}
    DESTINATION include/lrfcal/${folder})
endforeach()
install(FILES ${PROJECT_SOURCE_DIR}/include/lrfcal/lrfcal.h
  DESTINATION include/lrfcal)

install(EXPORT lrfcalTargets
  NAMESPACE lrfcal::
  DESTINATION ${LRFCAL_CMAKE_DIR})
install(EXPORT lrfcalPlotTargets
  NAMESPACE lrfcal::
  DESTINATION ${LRFCAL_CMAKE_DIR})
configure_package_config_file(
  ${CMAKE_CURRENT_LIST_DIR}/lrfcalConfig.cmake.in
  ${PROJECT_BINARY_DIR}/lrfcalConfig.cmake
  INSTALL_DESTINATION ${LRFCAL_CMAKE_DIR})
# 0.x: a minor version may break the interface.
write_basic_package_version_file(
  ${PROJECT_BINARY_DIR}/lrfcalConfigVersion.cmake
  VERSION ${PROJECT_VERSION}
  COMPATIBILITY SameMinorVersion)
install(FILES
  ${PROJECT_BINARY_DIR}/lrfcalConfig.cmake
  ${PROJECT_BINARY_DIR}/lrfcalConfigVersion.cmake
  DESTINATION ${LRFCAL_CMAKE_DIR})
