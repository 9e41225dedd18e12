add_executable(lrfcal lrfcal_main.cc report.cc)
target_link_libraries(lrfcal PRIVATE lrfcal_solvers gflags nlohmann_json::nlohmann_json)
target_link_libraries(lrfcal PRIVATE lrfcal_plot lrfcal_experiments)
# lrfcal network: its report and table in the command, its config reader a
# library of its own so that its tests link it (yaml-cpp: it reads with
# core/internal/yaml_reader.h).
target_sources(lrfcal PRIVATE network_report.cc)
add_library(lrfcal_network_config network_config.cc)
target_link_libraries(lrfcal_network_config PUBLIC lrfcal_solvers PRIVATE yaml-cpp)
target_link_libraries(lrfcal PRIVATE lrfcal_network_config)
