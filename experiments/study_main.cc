// lrfcal_study: the studies of the paper's method and ours, apart from the
// product (docs/ARCHITECTURE.md, "Layers, and what is public"). Built in a
// clone (with the tests, or CMake option LRFCAL_BUILD_EXPERIMENTS) and never
// installed: the studies read the clone's shipped maps and real logs by the
// absolute path of the tree they were built from, which an installed binary
// must not hold.
//
//   build/experiments/lrfcal_study --name=field --seed=13 --out=DIR
//   build/experiments/lrfcal_study --name=list
//
// Exit codes: 0 done; 2 a bad flag or unusable input, with one stderr line.

#include <gflags/gflags.h>
#include <glog/logging.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "apps/gflags_args.h"
#include "core/error.h"
#include "experiments/experiment.h"

DEFINE_string(name, "",
              "which study (table1, field, montecarlo, scaling, figures, ...; "
              "--name=list lists them).");
DEFINE_int32(trials, 0, "trials per case (0: the study's default).");
DEFINE_uint64(seed, 1, "random seed; same seed, same tables (timings aside).");
DEFINE_int32(threads, 0, "threads for the calibrations (0: every core).");
DEFINE_string(maps_dir, "",
              "folder of the shipped maps (default: data/maps of the source "
              "tree this was built from).");
DEFINE_string(out, "",
              "folder for <name>.md, <name>.csv and plots (none: only the "
              "Markdown on stdout).");

namespace lrfcal {
namespace {

constexpr int kExitOk = 0;
constexpr int kExitBadInput = 2;

[[noreturn]] void FlagError(const std::string& flag,
                            const std::string& problem) {
  throw InputError("--" + flag, 0, problem);
}

std::string ExperimentNames() {
  std::string names;
  for (const Experiment& e : Experiments()) {
    names += (names.empty() ? "" : ", ") + e.name;
  }
  return names;
}

int RunStudy() {
  if (FLAGS_name.empty()) FlagError("name", "is required");
  if (FLAGS_name == "list") {
    for (const Experiment& e : Experiments()) {
      std::printf("%-12s %s\n", e.name.c_str(), e.summary.c_str());
    }
    return kExitOk;
  }
  const Experiment* experiment = FindExperiment(FLAGS_name);
  if (experiment == nullptr) {
    FlagError("name", "'" + FLAGS_name + "' is not a study (" +
                          ExperimentNames() + ")");
  }
  if (FLAGS_trials < 0) FlagError("trials", "must be >= 0");
  if (FLAGS_threads < 0) FlagError("threads", "must be >= 0");
  ExperimentOptions options;
  options.seed = FLAGS_seed;
  options.trials = FLAGS_trials;
  options.num_threads = FLAGS_threads;
  options.out_dir = FLAGS_out;
  // Before minutes of trials, not after.
  if (!options.out_dir.empty() &&
      !std::filesystem::is_directory(options.out_dir)) {
    FlagError("out", "'" + options.out_dir + "' is not a folder");
  }
  if (!FLAGS_maps_dir.empty()) options.maps_dir = FLAGS_maps_dir;
  if (isatty(fileno(stderr))) {
    const std::string name = FLAGS_name;
    options.progress = [name](double fraction) {
      std::fprintf(stderr, "\r%s %3.0f%%%s", name.c_str(), 100.0 * fraction,
                   fraction >= 1.0 ? "\n" : "");
    };
  }
  const ExperimentReport report = RunExperiment(*experiment, options);
  std::printf("%s", report.markdown.c_str());
  for (const std::string& file : report.files) {
    std::printf("  wrote     %s\n", file.c_str());
  }
  return kExitOk;
}

}  // namespace
}  // namespace lrfcal

int main(int argc, char** argv) {
  google::InitGoogleLogging(argv[0]);
  FLAGS_logtostderr = true;
  // As the lrfcal command: only failed CHECKs (bugs) print.
  FLAGS_minloglevel = google::GLOG_FATAL;
  gflags::SetUsageMessage(
      "the studies of lrfcal (--name=list lists them)\n"
      "usage: lrfcal_study --name=NAME [--seed=N] [--trials=N] "
      "[--threads=N] [--out=DIR]");
  std::vector<std::string> args(argv + 1, argv + argc);
  for (const std::string& arg : args) {
    if (arg == "--help" || arg == "-h" || arg == "-help") {
      gflags::ShowUsageWithFlagsRestrict(argv[0], "study_main");
      return lrfcal::kExitOk;
    }
  }
  // Its own flags only: not glog's, nor another program's.
  if (!lrfcal::SetFlagsFromArgs(args, "lrfcal_study", "lrfcal_study --help",
                                [](const gflags::CommandLineFlagInfo& info) {
                                  return info.filename.find("study_main") !=
                                         std::string::npos;
                                })) {
    return lrfcal::kExitBadInput;
  }
  try {
    return lrfcal::RunStudy();
  } catch (const lrfcal::InputError& e) {
    std::fprintf(stderr, "lrfcal_study: error: %s\n", e.what());
    return lrfcal::kExitBadInput;
  }
}
