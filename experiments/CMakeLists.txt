add_library(lrfcal_experiments
  experiment.cc
  montecarlo.cc
  outliers.cc
  scaling.cc
  table1.cc
)
# lrfcal_plot draws the outliers study's chart.
target_link_libraries(lrfcal_experiments PUBLIC lrfcal_solvers lrfcal_plot)
# Where the shipped maps are: experiments run from a clone.
target_compile_definitions(lrfcal_experiments PRIVATE LRFCAL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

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
