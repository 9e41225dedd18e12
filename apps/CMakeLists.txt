add_executable(lrfcal lrfcal_main.cc report.cc)
target_link_libraries(lrfcal PRIVATE lrfcal_solvers gflags nlohmann_json::nlohmann_json)
target_link_libraries(lrfcal PRIVATE lrfcal_plot lrfcal_experiments)
