# Fuzz targets, one per reader (and one for the command line's parsers):
# <name>_fuzzer.cc defines LLVMFuzzerTestOneInput and checks the contract
# (fuzz_checks.h).
#
# With LRFCAL_FUZZ (clang, with the sanitizers, in build-asan: make fuzz,
# make test-asan) each target links libFuzzer, and seeds/<name>/ in the
# build dir gets the project's example files of its format; fuzz/run.sh
# fuzzes from those and fuzz/seeds/<name>/ (handwritten seeds, and every
# input that once crashed the target), and with the tests ctest runs the
# target over the same folders once (<name>_fuzzer_seeds). Otherwise, in
# the normal build with the tests, each target is linked with
# fuzz_replay_main.cc instead, and <name>_fuzzer_seeds runs it once over
# the same files: the targets build and pass their seeds.

set(LRFCAL_FUZZERS
  map_csv map_dxf map_ros_yaml map_ros_pgm
  scans_csv laser_scan_csv carmen_log sensor_model cli_args network_config)

# The library each target fuzzes: the readers', the command line's parsers
# (apps/cli_args.h) for cli_args, and for the network config and its resume
# files (apps/) lrfcal_report, whose libraries get libFuzzer's coverage too.
set(library_cli_args lrfcal_cli_args)
set(library_network_config lrfcal_report)
if(LRFCAL_FUZZ)
  target_compile_options(lrfcal_network_config PRIVATE -fsanitize=fuzzer-no-link)
  target_compile_options(lrfcal_report PRIVATE -fsanitize=fuzzer-no-link)
endif()

# Example files, by target (relative to the source tree).
set(examples_map_csv data/maps/asymmetric.csv
  data/maps/iter_basement.csv tests/data/plan.csv)
set(examples_map_dxf tests/data/plan.dxf tests/data/plan_dxflib.dxf)
set(examples_map_ros_yaml tests/data/plan.yaml
  tests/data/realfiles/ros/testmap2.yaml tests/data/realfiles/ros/depot.yaml)
set(examples_map_ros_pgm tests/data/plan.pgm
  tests/data/realfiles/ros/testmap.png tests/data/realfiles/ros/testmap2.png)
set(examples_scans_csv)
set(examples_laser_scan_csv)
set(examples_carmen_log experiments/data/intel_excerpt.log)
set(examples_sensor_model data/sensors/sim180.yaml
  data/sensors/urg04lx.yaml)
set(examples_cli_args)
set(examples_network_config data/network/network.yaml)

if(LRFCAL_FUZZ)
  add_custom_target(lrfcal_fuzzers)
endif()
foreach(name IN LISTS LRFCAL_FUZZERS)
  set(examples ${examples_${name}})
  set(library lrfcal_core)
  if(library_${name})
    set(library ${library_${name}})
  endif()
  list(TRANSFORM examples PREPEND ${PROJECT_SOURCE_DIR}/)
  if(LRFCAL_FUZZ)
    add_executable(${name}_fuzzer ${name}_fuzzer.cc)
    target_link_libraries(${name}_fuzzer PRIVATE ${library})
    target_link_options(${name}_fuzzer PRIVATE -fsanitize=fuzzer)
    add_dependencies(lrfcal_fuzzers ${name}_fuzzer)
    file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/seeds/${name})
    if(examples)
      file(COPY ${examples} DESTINATION ${CMAKE_CURRENT_BINARY_DIR}/seeds/${name})
    endif()
    if(LRFCAL_BUILD_TESTS)
      # The same replay as below, by libFuzzer itself: -runs=0 runs every
      # input of the folders once and stops.
      add_test(NAME ${name}_fuzzer_seeds
        COMMAND ${name}_fuzzer -runs=0 ${CMAKE_CURRENT_BINARY_DIR}/seeds/${name}
          ${CMAKE_CURRENT_SOURCE_DIR}/seeds/${name})
    endif()
  elseif(LRFCAL_BUILD_TESTS)
    add_executable(${name}_fuzzer_replay ${name}_fuzzer.cc fuzz_replay_main.cc)
    target_link_libraries(${name}_fuzzer_replay PRIVATE ${library})
    add_test(NAME ${name}_fuzzer_seeds
      COMMAND ${name}_fuzzer_replay ${examples}
        ${CMAKE_CURRENT_SOURCE_DIR}/seeds/${name})
  endif()
endforeach()
