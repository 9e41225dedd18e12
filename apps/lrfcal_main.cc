// lrfcal: the command line. Subcommand first, gflags after:
//   lrfcal <command> --flag=value ...
// This file dispatches: each command reads its flags into plain values and
// runs in a file of its own (apps/commands.h). A user's bad input ends with
// one stderr line and exit code 2.

#include <gflags/gflags.h>
#include <glog/logging.h>

#include <cstdio>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "apps/commands.h"
#include "apps/gflags_args.h"
#include "core/error.h"

namespace lrfcal {
namespace {

// A command: its name, one line of help, the flags it owns (a flag of
// another command given to it is bad input) and how it runs.
struct Command {
  const char* name;
  const char* summary;
  std::vector<const char*> flags;
  std::function<int()> run;
  // What the error for another command's flag adds, by flag: where a flag
  // this command once took went.
  std::vector<std::pair<const char*, const char*>> moved_flags = {};
};

// simulate and crlb counted sweeps with --scans until --scans meant a file
// everywhere (0.1).
constexpr const char* kSweepsMoved = "the number of sweeps is --sweeps";

const std::vector<Command>& Commands() {
  static const std::vector<Command> commands = {
      {"audit",
       "which walls of the map disagree with calibrated sensors' beams",
       {"map", "map_units", "dxf_layers", "scans", "sensor", "calibration",
        "network", "level", "max_offset_m", "threads", "out", "plot"},
       [] { return RunAudit(AuditArgsFromFlags()); }},
      {"calibrate",
       "find a sensor's pose from its scans and the map",
       {"map",        "map_units",
        "dxf_layers", "scans",
        "sensor",     "x",
        "y",          "theta_deg",
        "guess_std",  "map_std_m",
        "mirrored",   "estimate",
        "loss",       "correspondence",
        "icp",        "points_per_metre",
        "method",     "threads",
        "truth",      "out",
        "plot"},
       [] { return RunCalibrate(CalibrateArgsFromFlags()); }},
      {"check",
       "has a calibrated sensor moved? its fresh scans against its report",
       {"map", "map_units", "dxf_layers", "scans", "sensor", "calibration",
        "level", "guess_std", "threads", "out"},
       [] { return RunCheck(CheckArgsFromFlags()); }},
      {"crlb",
       "the Cramer-Rao bound of a sensor placement (Censi 2007)",
       {"map", "map_units", "dxf_layers", "pose", "sensor", "sweeps"},
       [] { return RunCrlb(CrlbArgsFromFlags()); },
       {{"scans", kSweepsMoved}}},
      {"features",
       "extract the line segments and corners of a scan (paper section 3.5.1)",
       {"scans", "sensor", "preset", "cluster_m", "split_m", "slope_deg",
        "proximity_m", "out"},
       [] { return RunFeatures(FeaturesArgsFromFlags()); }},
      {"network",
       "calibrate every sensor of a network (a YAML config), in parallel",
       {"config", "out", "plot_dir", "threads", "resume", "check", "level"},
       [] { return RunNetwork(NetworkArgsFromFlags()); }},
      {"simulate",
       "simulate sweeps of a sensor at a pose (paper section 4.1)",
       {"map", "map_units", "dxf_layers", "pose", "sensor", "sweeps", "seed",
        "wall_reflectivity", "out"},
       [] { return RunSimulate(SimulateArgsFromFlags()); },
       {{"scans", kSweepsMoved}}},
  };
  return commands;
}

void PrintUsage() {
  std::printf(
      "lrfcal: calibrate fixed 2D laser range finders against a wall map.\n\n"
      "usage: lrfcal <command> [--flag=value ...]\n\ncommands:\n");
  for (const Command& c : Commands())
    std::printf("  %-10s %s\n", c.name, c.summary);
  std::printf(
      "\n'lrfcal <command> --help' lists a command's flags.\n"
      "exit codes: 0 a pose to use (status ok); 1 ran, but the pose is not "
      "to be used as it is (status ambiguous, degenerate, bad_fit or "
      "not_converged, said on stderr); 2 bad input (no walls in view too). "
      "check, audit: 0 whatever they answer (moved yes, no or cannot_tell; "
      "suspect walls or none), 2 bad input. network: 0 once every sensor ran "
      "(each "
      "has its status), 2 when its config or map is unusable (or --resume "
      "meets another network's report), 130 when SIGINT or SIGTERM stopped "
      "it (the report has what finished).\n");
}

void PrintCommandHelp(const Command& command) {
  std::printf("usage: lrfcal %s [flags]\n%s\n\nflags:\n", command.name,
              command.summary);
  for (const char* name : command.flags) {
    const gflags::CommandLineFlagInfo info =
        gflags::GetCommandLineFlagInfoOrDie(name);
    std::printf("  --%s (%s, default '%s')\n      %s\n", name,
                info.type.c_str(), info.default_value.c_str(),
                info.description.c_str());
  }
}

// A flag that another command owns is a mistake worth saying: false once
// said.
bool OwnsEveryFlagGiven(const Command& command) {
  for (const Command& other : Commands()) {
    for (const char* flag : other.flags) {
      bool known = false;
      for (const char* f : command.flags)
        known = known || std::string(f) == flag;
      if (!known && FlagGiven(flag)) {
        std::string hint;
        for (const auto& [moved, where] : command.moved_flags) {
          if (std::string(moved) == flag)
            hint = std::string(" (") + where + ")";
        }
        std::fprintf(stderr, "lrfcal: error: --%s is not a flag of '%s'%s\n",
                     flag, command.name, hint.c_str());
        return false;
      }
    }
  }
  return true;
}

int Main(int argc, char** argv) {
  if (argc < 2 || std::string(argv[1]) == "--help" ||
      std::string(argv[1]) == "-h" || std::string(argv[1]) == "help") {
    PrintUsage();
    return argc < 2 ? kExitBadInput : kExitOk;
  }
  const std::string name = argv[1];
  const Command* command = nullptr;
  for (const Command& c : Commands()) {
    if (name == c.name) command = &c;
  }
  if (command == nullptr) {
    std::fprintf(stderr,
                 "lrfcal: error: unknown command '%s' (try lrfcal --help)\n",
                 name.c_str());
    return kExitBadInput;
  }
  for (int i = 2; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--help" || arg == "-h" || arg == "-help") {
      PrintCommandHelp(*command);
      return kExitOk;
    }
  }
  // Any registered flag is read here; OwnsEveryFlagGiven then refuses
  // another command's.
  if (!SetFlagsFromArgs(
          std::vector<std::string>(argv + 2, argv + argc), "lrfcal",
          std::string("lrfcal ") + command->name + " --help",
          [](const gflags::CommandLineFlagInfo&) { return true; }) ||
      !OwnsEveryFlagGiven(*command)) {
    return kExitBadInput;
  }
  try {
    return command->run();
  } catch (const InputError& e) {
    std::fprintf(stderr, "lrfcal: error: %s\n", e.what());
    return kExitBadInput;
  }
}

}  // namespace
}  // namespace lrfcal

int main(int argc, char** argv) {
  google::InitGoogleLogging(argv[0]);
  FLAGS_logtostderr = true;
  // Only failed CHECKs (bugs) print: Ceres logs an ERROR when a covariance
  // is rank deficient, which lrfcal reports itself as 'degenerate', and the
  // user's errors have their own one-line messages.
  FLAGS_minloglevel = google::GLOG_FATAL;
  return lrfcal::Main(argc, argv);
}
