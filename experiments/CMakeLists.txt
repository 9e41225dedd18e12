add_library(lrfcal_experiments
  experiment.cc
  figures.cc
  field.cc
  field_grid.cc
  field_map.cc
  field_study.cc
  grid_sweep.cc
  living.cc
  living_audit.cc
  montecarlo.cc
  outliers.cc
  scaling.cc
  table1.cc
)
# lrfcal_plot draws the outliers study's chart.
target_link_libraries(lrfcal_experiments PUBLIC lrfcal_solvers lrfcal_plot)
# Where the shipped maps are: experiments run from a clone.
target_compile_definitions(lrfcal_experiments PRIVATE LRFCAL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# -DLRFCAL_WITH_MRPT=ON (top CMakeLists.txt): the field study runs MRPT's
# CICP from scenario A's guess too, when MRPT is found; OFF, nothing of MRPT.
# MRPT is big and optional (scripts/install_deps.sh installs it only with
# LRFCAL_WITH_MRPT=1; MRPT 2 has one CMake package per module), looked for
# only with -DLRFCAL_WITH_MRPT=ON, so that a machine where MRPT happens to be
# installed builds what a fresh one does; the peer benchmark below uses it
# too.
if(LRFCAL_WITH_MRPT)
  find_package(mrpt-slam QUIET)
  if(mrpt-slam_FOUND)
    message(STATUS "lrfcal_experiments: field study with MRPT ${mrpt-slam_VERSION} (mrpt::slam::CICP)")
    target_link_libraries(lrfcal_experiments PRIVATE mrpt::slam)
    target_compile_definitions(lrfcal_experiments PRIVATE LRFCAL_WITH_MRPT)
  else()
    message(WARNING "LRFCAL_WITH_MRPT is ON but MRPT was not found: the field study is built without its MRPT CICP row (LRFCAL_WITH_MRPT=1 scripts/install_deps.sh installs it)")
  endif()
endif()

# lrfcal_study --name=NAME: every study of experiment.cc's list.
add_executable(lrfcal_study study_main.cc)
# It reads its flags as lrfcal does (apps/gflags_args.h).
target_link_libraries(lrfcal_study PRIVATE lrfcal_experiments lrfcal_gflags_args)

if(NOT LRFCAL_BUILD_EXPERIMENTS)
  return()
endif()

add_executable(lrfcal_bench bench/calibrate_benchmark.cc)
target_link_libraries(lrfcal_bench PRIVATE lrfcal_solvers benchmark::benchmark)
target_compile_definitions(lrfcal_bench PRIVATE LRFCAL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(lrfcal_scenario_study scenario_study.cc)
target_link_libraries(lrfcal_scenario_study PRIVATE lrfcal_solvers gflags)
target_compile_definitions(lrfcal_scenario_study PRIVATE LRFCAL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(lrfcal_accuracy_study accuracy_study.cc)
target_link_libraries(lrfcal_accuracy_study PRIVATE lrfcal_solvers gflags)
target_compile_definitions(lrfcal_accuracy_study PRIVATE LRFCAL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# lrfcal against the ICP of PCL and, when found, MRPT. Only this benchmark
# links PCL's registration: that component pulls in Debian's VTK config,
# which needs MPI's targets, so MPI is looked for first.
find_package(MPI)
find_package(PCL REQUIRED COMPONENTS registration)
add_executable(lrfcal_peer_bench bench/peer_benchmark.cc)
target_link_libraries(lrfcal_peer_bench PRIVATE lrfcal_solvers benchmark::benchmark ${PCL_REGISTRATION_LIBRARIES})
target_compile_definitions(lrfcal_peer_bench PRIVATE LRFCAL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# GCC 12's false -Warray-bounds in Eigen's float umeyama, which PCL's ICP
# instantiates (GCC bug 106247, Eigen issue 2506).
target_compile_options(lrfcal_peer_bench PRIVATE $<$<CXX_COMPILER_ID:GNU>:-Wno-array-bounds>)
# MRPT's CICP beside them when it was found above.
if(mrpt-slam_FOUND)
  message(STATUS "lrfcal_peer_bench: with MRPT ${mrpt-slam_VERSION} (mrpt::slam::CICP)")
  target_link_libraries(lrfcal_peer_bench PRIVATE mrpt::slam)
  target_compile_definitions(lrfcal_peer_bench PRIVATE LRFCAL_WITH_MRPT)
else()
  message(STATUS "lrfcal_peer_bench: built without mrpt::slam::CICP (cmake -DLRFCAL_WITH_MRPT=ON after LRFCAL_WITH_MRPT=1 scripts/install_deps.sh adds it)")
endif()
add_executable(lrfcal_field_map field_map_main.cc)
target_link_libraries(lrfcal_field_map PRIVATE lrfcal_experiments gflags)
