# One line per test executable: lrfcal_add_test(<name> <libraries...>) builds
# <name>.cc, links the libraries and GoogleTest's main, and registers every
# TEST with ctest. The tests' own code is compiled at -O1 outside Debug: the
# work they time and check runs in the libraries (at the build's level), and
# -O3 on GoogleTest's expansions costs a third more compile time for
# nothing (map_test.cc: 16.5 s at -O3, 12.2 s at -O1).
function(lrfcal_add_test name)
  add_executable(${name} ${name}.cc)
  target_compile_options(${name} PRIVATE $<$<NOT:$<CONFIG:Debug>>:-O1>)
  target_link_libraries(${name} PRIVATE ${ARGN} GTest::gtest_main)
  # NO_PRETTY_VALUES: a parametrized test is named by its name generator
  # (Suite.Test/Name), without CMake 3.25's "  # GetParam() = ..." tail,
  # so that it can be named below and with ctest -R.
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 NO_PRETTY_VALUES)
endfunction()
include(GoogleTest)
lrfcal_add_test(pose2_test lrfcal_core)
lrfcal_add_test(file_io_test lrfcal_core)
# Devices, symlinks, FIFOs, hard links, NAME_MAX, BOM, CRLF PGM headers.
lrfcal_add_test(file_io_reliability_test lrfcal_core)
lrfcal_add_test(map_test lrfcal_core)
target_compile_definitions(map_test PRIVATE LRFCAL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
lrfcal_add_test(map_dxf_test lrfcal_core)
target_compile_definitions(map_dxf_test PRIVATE LRFCAL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# PNG::PNG writes the PNGs the tests read.
lrfcal_add_test(map_ros_test lrfcal_core PNG::PNG)
target_compile_definitions(map_ros_test PRIVATE LRFCAL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
lrfcal_add_test(scan_test lrfcal_core)
target_compile_definitions(scan_test PRIVATE LRFCAL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
lrfcal_add_test(carmen_log_test lrfcal_core)
target_compile_definitions(carmen_log_test PRIVATE LRFCAL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
lrfcal_add_test(laser_scan_csv_test lrfcal_core)
lrfcal_add_test(sensor_model_test lrfcal_core)
target_compile_definitions(sensor_model_test PRIVATE LRFCAL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
lrfcal_add_test(simulator_test lrfcal_core)
lrfcal_add_test(preprocess_test lrfcal_core)
lrfcal_add_test(map_index_test lrfcal_core)

# Solvers and the command line.
lrfcal_add_test(icp_test lrfcal_solvers)
lrfcal_add_test(enum_names_test lrfcal_solvers)
lrfcal_add_test(refiner_test lrfcal_solvers)
# Ceres is the oracle FitPose is checked against.
lrfcal_add_test(pose_fit_test lrfcal_solvers Ceres::ceres)
lrfcal_add_test(calibration_settings_test lrfcal_solvers)
# Has a calibrated sensor moved (issue 18)?
lrfcal_add_test(monitor_test lrfcal_solvers)
lrfcal_add_test(audit_test lrfcal_solvers)
target_compile_definitions(audit_test PRIVATE LRFCAL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The sensor's range bias and scale fitted with the pose (issue 18).
lrfcal_add_test(range_model_test lrfcal_solvers)
target_compile_definitions(range_model_test PRIVATE LRFCAL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
lrfcal_add_test(calibrate_test lrfcal_solvers)
target_compile_definitions(calibrate_test PRIVATE LRFCAL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# Legal but hostile inputs: no-number guesses, another building, an
# upside-down sensor, a glass wall's beam (issue 14).
lrfcal_add_test(calibrate_hostile_test lrfcal_solvers)
target_compile_definitions(calibrate_hostile_test PRIVATE LRFCAL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# Scenario D on occupancy grids: point-symmetric rooms.
lrfcal_add_test(calibrate_grid_test lrfcal_solvers)
# Point maps: their walls, and calibration on them.
lrfcal_add_test(map_points_test lrfcal_solvers)
target_compile_definitions(map_points_test PRIVATE LRFCAL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
lrfcal_add_test(lrfcal_cli_test nlohmann_json::nlohmann_json)
target_compile_definitions(lrfcal_cli_test PRIVATE LRFCAL_BINARY="$<TARGET_FILE:lrfcal>")
add_dependencies(lrfcal_cli_test lrfcal)
target_compile_definitions(lrfcal_cli_test PRIVATE LRFCAL_STUDY_BINARY="$<TARGET_FILE:lrfcal_study>")
add_dependencies(lrfcal_cli_test lrfcal_study)
lrfcal_add_test(io_cli_reliability_test)
target_compile_definitions(io_cli_reliability_test PRIVATE LRFCAL_BINARY="$<TARGET_FILE:lrfcal>")
add_dependencies(io_cli_reliability_test lrfcal)
lrfcal_add_test(bounds_reliability_test lrfcal_core)
target_compile_definitions(bounds_reliability_test PRIVATE LRFCAL_BINARY="$<TARGET_FILE:lrfcal>")
add_dependencies(bounds_reliability_test lrfcal)
lrfcal_add_test(voting_test lrfcal_solvers)
target_compile_definitions(voting_test PRIVATE LRFCAL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
lrfcal_add_test(parallel_test lrfcal_solvers)
lrfcal_add_test(candidates_test lrfcal_solvers)
lrfcal_add_test(distance_field_test lrfcal_core)
lrfcal_add_test(search_test lrfcal_solvers)
lrfcal_add_test(vertex_matching_test lrfcal_solvers)
target_compile_definitions(vertex_matching_test PRIVATE LRFCAL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
lrfcal_add_test(features_test lrfcal_features)
lrfcal_add_test(observability_test lrfcal_core)
lrfcal_add_test(uncertainty_test lrfcal_solvers)
lrfcal_add_test(branch_and_bound_test lrfcal_solvers)
lrfcal_add_test(network_test lrfcal_solvers)
lrfcal_add_test(network_config_test lrfcal_network_config)
# Every reader against core/internal/limits.h, on endless streams.
lrfcal_add_test(reader_limits_test lrfcal_network_config)
# Input that was dropped or guessed at silently; the command line's parsers.
lrfcal_add_test(strict_input_test lrfcal_solvers lrfcal_cli_args)
lrfcal_add_test(strict_cli_test nlohmann_json::nlohmann_json)
target_compile_definitions(strict_cli_test PRIVATE LRFCAL_BINARY="$<TARGET_FILE:lrfcal>")
add_dependencies(strict_cli_test lrfcal)

# Plots: read back with cairo to check sizes and colours.
lrfcal_add_test(plot_test lrfcal_plot PkgConfig::CAIRO)
lrfcal_add_test(calibration_plot_test lrfcal_plot PkgConfig::CAIRO)
lrfcal_add_test(network_plot_test lrfcal_plot PkgConfig::CAIRO)
# The studies' own code (experiments/, built whenever the tests are).
lrfcal_add_test(experiment_test lrfcal_experiments)
lrfcal_add_test(field_map_test lrfcal_experiments)
lrfcal_add_test(field_grid_test lrfcal_experiments)

# The public header through lrfcal::lrfcal, in this tree.
lrfcal_add_test(lrfcal_test lrfcal::lrfcal)

# make install: installs this build into a temporary prefix, builds
# examples/calibrate_one against it and runs it (about 30 s, most of it
# compiling two consumers). ctest -LE install leaves it out.
add_test(NAME install_test
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh
    ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} ${CMAKE_COMMAND}
    ${CMAKE_CXX_COMPILER})
set_tests_properties(install_test PROPERTIES LABELS install TIMEOUT 300)

# The reports and a network run's resume, as the command builds them.
lrfcal_add_test(report_test lrfcal_report)
lrfcal_add_test(network_resume_test lrfcal_report)
# Issue 14's hostile inputs to `lrfcal network`, the library's and the
# command's (the built binary).
lrfcal_add_test(network_reliability_test lrfcal_report nlohmann_json::nlohmann_json)
target_compile_definitions(network_reliability_test PRIVATE LRFCAL_BINARY="$<TARGET_FILE:lrfcal>")
add_dependencies(network_reliability_test lrfcal)

# Label heavy: tests that take half a minute or more under ASan (10-15 times
# their Release time) and run no code that lighter tests do not also run
# under ASan; make test-asan leaves them out (ctest -LE heavy) so that CI
# (tests, ASan + UBSan, fuzzing) stays well under 30 minutes on 2 cores;
# make test runs them. ASan seconds, as measured on a 2-core CI machine:
# - the outliers study (300 s): every kind, level and loss of outliers on
#   every pose set, in code calibrate_test and the other studies run;
# - the field study on point maps (133 s): WallsFromPoints on clouds of
#   200k points; map_points_test runs it on small ones, the wall-piece
#   field study the same harness;
# - 20 guesses off by the paper's magnitudes on each shipped map (49-59 s):
#   the dispatcher's fallbacks, which the scenario tests on the same maps
#   run;
# - the Monte Carlo check of the reported std (53 s): the loop
#   MonteCarloStudy runs;
# - the default loss against an unmapped box (53 s): the losses
#   RefinerTest runs on the same box, and the dispatcher's fallbacks.
# - 160,000 walls of a centimetre and another room's scans (35 s): the
#   global search's whole grid, which clutter leaves nothing to prune.
# - scans of another building on each shipped map (about 15 s in Release):
#   every fallback and the mirrored check, which the upside-down sensor and
#   the dispatcher tests run.
# The label is set once gtest_discover_tests has defined the tests: an
# include file ctest reads after theirs. ctest ignores a name there that
# matches no test, so heavy_labels_test checks that every name labels one.
set(LRFCAL_HEAVY_TESTS
  OutliersStudy.EveryKindLevelAndLossHasFiniteRowsAndSuccessCounted
  MapKinds/FieldStudyTest.TwoSweepsGiveARowPerScenarioFiniteAndRight/Points
  Maps/ShippedMapTest.GuessesOffByPaperMagnitudesConvergeOrSayTheyDidNot/asymmetric
  Maps/ShippedMapTest.GuessesOffByPaperMagnitudesConvergeOrSayTheyDidNot/iter_basement
  Uncertainty.ReportedStdMatchesMonteCarloAndTheBound
  Calibrate.DefaultLossIgnoresAThirdOfTheBeamsOnAnUnmappedBox
  BoundsCli.ManyTinyWallsWithAnotherRoomsScansFinish
  Calibrate.ScansOfAnotherBuildingAreNeverUsable)
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/heavy_labels.cmake
  "set_tests_properties(${LRFCAL_HEAVY_TESTS} PROPERTIES LABELS heavy)\n")
set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES
  ${CMAKE_CURRENT_BINARY_DIR}/heavy_labels.cmake)
list(LENGTH LRFCAL_HEAVY_TESTS LRFCAL_NUM_HEAVY_TESTS)
add_test(NAME heavy_labels_test
  COMMAND ${CMAKE_CTEST_COMMAND} -N -L heavy
  WORKING_DIRECTORY ${PROJECT_BINARY_DIR})
set_tests_properties(heavy_labels_test PROPERTIES
  PASS_REGULAR_EXPRESSION "Total Tests: ${LRFCAL_NUM_HEAVY_TESTS}\n")
