# The library as a CMake package (issue 7): lrfcal::lrfcal and
# <lrfcal/lrfcal.h>. Included from the top CMakeLists.txt once the library
# folders are added.
include(GNUInstallDirs)

# The public headers use std::optional: callers compile as C++17 too.
target_compile_features(lrfcal_core PUBLIC cxx_std_17)

# lrfcal::lrfcal: what a caller of <lrfcal/lrfcal.h> links, in this tree and
# installed. The target is lrfcal_library because lrfcal is the command.
add_library(lrfcal_library INTERFACE)
set_target_properties(lrfcal_library PROPERTIES EXPORT_NAME lrfcal)
target_include_directories(lrfcal_library INTERFACE
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(lrfcal_library INTERFACE lrfcal_solvers)
add_library(lrfcal::lrfcal ALIAS lrfcal_library)
