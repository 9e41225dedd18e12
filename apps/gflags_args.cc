#include "apps/gflags_args.h"

#include <cstdio>

#include "apps/cli_args.h"

namespace lrfcal {

bool SetFlagsFromArgs(
    const std::vector<std::string>& args, const std::string& program,
    const std::string& help,
    const std::function<bool(const gflags::CommandLineFlagInfo&)>& known) {
  const char* name = program.c_str();
  const cli::ParsedFlags parsed =
      cli::ParseFlagArgs(args, [&known](const std::string& flag) {
        gflags::CommandLineFlagInfo info;
        return gflags::GetCommandLineFlagInfo(flag.c_str(), &info) &&
               known(info) && info.type == "bool";
      });
  if (!parsed.error.empty()) {
    std::fprintf(stderr, "%s: error: %s\n", name, parsed.error.c_str());
    return false;
  }
  for (const cli::FlagArg& f : parsed.flags) {
    const char* flag = f.name.c_str();
    gflags::CommandLineFlagInfo info;
    if (!gflags::GetCommandLineFlagInfo(flag, &info) || !known(info)) {
      std::fprintf(stderr, "%s: error: unknown flag --%s (try %s)\n", name,
                   flag, help.c_str());
      return false;
    }
    const std::string problem = cli::FlagValueProblem(info.type, f.value);
    if (!problem.empty()) {
      std::fprintf(stderr, "%s: error: --%s: %s\n", name, flag,
                   problem.c_str());
      return false;
    }
    if (gflags::SetCommandLineOption(flag, f.value.c_str()).empty()) {
      std::fprintf(stderr, "%s: error: --%s: '%s' is not a valid %s\n", name,
                   flag, f.value.c_str(), info.type.c_str());
      return false;
    }
  }
  for (const std::string& w : parsed.warnings) {
    std::fprintf(stderr, "%s: warning: %s\n", name, w.c_str());
  }
  return true;
}

}  // namespace lrfcal
