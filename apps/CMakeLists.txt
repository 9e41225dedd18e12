# lrfcal: lrfcal_main.cc dispatches to the commands, one file each
# (commands.h), in a library of their own so that a test can run a command's
# RunX(XArgs) without the binary. Every file of it is reached from main (its
# XArgsFromFlags), so the static library keeps every flag's definition.
add_library(lrfcal_commands
  audit_command.cc
  calibrate_command.cc
  check_command.cc
  command_common.cc
  crlb_command.cc
  features_command.cc
  network_command.cc
  simulate_command.cc)
target_link_libraries(lrfcal_commands PUBLIC lrfcal_solvers lrfcal_plot gflags
  nlohmann_json::nlohmann_json)
add_executable(lrfcal lrfcal_main.cc)
target_link_libraries(lrfcal PRIVATE lrfcal_commands)
# lrfcal network: its config reader a library of its own so that its tests
# link it (yaml-cpp: it reads with core/internal/yaml_reader.h).
add_library(lrfcal_network_config network_config.cc)
target_link_libraries(lrfcal_network_config PUBLIC lrfcal_solvers PRIVATE yaml-cpp)
target_link_libraries(lrfcal_commands PUBLIC lrfcal_network_config)
# The reports (calibrate's and network's) and a network run's resume: a
# library so that tests build reports as the command does, and compare them.
add_library(lrfcal_report report.cc report_reader.cc network_report.cc
  network_resume.cc)
target_link_libraries(lrfcal_report PUBLIC lrfcal_network_config nlohmann_json::nlohmann_json)
target_compile_definitions(lrfcal_report PRIVATE LRFCAL_VERSION="${PROJECT_VERSION}")
target_link_libraries(lrfcal_commands PUBLIC lrfcal_report)
# The command line's parsers of flags and their values: a library so that
# fuzz/cli_args_fuzzer.cc fuzzes what the command runs.
add_library(lrfcal_cli_args cli_args.cc)
target_link_libraries(lrfcal_cli_args PUBLIC lrfcal_core)
if(LRFCAL_FUZZ)
  target_compile_options(lrfcal_cli_args PRIVATE -fsanitize=fuzzer-no-link)
endif()
target_link_libraries(lrfcal_commands PUBLIC lrfcal_cli_args)
# How lrfcal and lrfcal_study set their gflags from the command line.
add_library(lrfcal_gflags_args gflags_args.cc)
target_link_libraries(lrfcal_gflags_args PUBLIC lrfcal_cli_args gflags)
target_link_libraries(lrfcal PRIVATE lrfcal_gflags_args)
