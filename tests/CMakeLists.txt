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
