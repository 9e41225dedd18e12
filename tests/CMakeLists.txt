# One line per test executable: lrfcal_add_test(<name> <libraries...>) builds
# <name>.cc, links the libraries and GoogleTest's main, and registers every
# TEST with ctest.
function(lrfcal_add_test name)
  add_executable(${name} ${name}.cc)
  target_link_libraries(${name} PRIVATE ${ARGN} GTest::gtest_main)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()
include(GoogleTest)
lrfcal_add_test(pose2_test lrfcal_core)
lrfcal_add_test(map_test lrfcal_core)
lrfcal_add_test(scan_test lrfcal_core)
lrfcal_add_test(sensor_model_test lrfcal_core)
lrfcal_add_test(simulator_test lrfcal_core)
lrfcal_add_test(preprocess_test lrfcal_core)
lrfcal_add_test(map_index_test lrfcal_core)

# Solvers and the command line.
lrfcal_add_test(icp_test lrfcal_solvers)
lrfcal_add_test(refiner_test lrfcal_solvers)
lrfcal_add_test(calibrate_test lrfcal_solvers)
target_compile_definitions(calibrate_test PRIVATE LRFCAL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
lrfcal_add_test(lrfcal_cli_test nlohmann_json::nlohmann_json)
target_compile_definitions(lrfcal_cli_test PRIVATE LRFCAL_BINARY="$<TARGET_FILE:lrfcal>")
add_dependencies(lrfcal_cli_test lrfcal)
lrfcal_add_test(voting_test lrfcal_solvers)
target_compile_definitions(voting_test PRIVATE LRFCAL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
