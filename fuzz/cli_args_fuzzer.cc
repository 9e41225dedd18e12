// Fuzzes the command line's parsers (apps/cli_args.h): the bytes are the
// arguments after the command, one a line. They are split into flags, and
// every value is given to each value parser the command uses: a pose, a
// --guess_std, a number of sweeps, and the check of gflags' numbers. Each
// either returns what its header promises or throws InputError.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "apps/cli_args.h"
#include "core/internal/text_fields.h"
#include "core/internal/wall_builder.h"
#include "fuzz/fuzz_checks.h"

namespace {

namespace cli = lrfcal::cli;

void CheckValue(const std::string& value) {
  lrfcal::fuzz::RunReader([&] {
    const lrfcal::Pose2 pose = cli::ParsePose("pose", value);
    LRFCAL_FUZZ_EXPECT(
        pose.translation().allFinite() && std::isfinite(pose.theta()),
        "a pose that is not finite");
    LRFCAL_FUZZ_EXPECT(pose.translation().cwiseAbs().maxCoeff() <=
                           lrfcal::internal::kMaxCoordinateM,
                       "a pose beyond the maps' coordinate limit");
  });
  lrfcal::fuzz::RunReader([&] {
    const cli::GuessStd std = cli::ParseGuessStd(value);
    LRFCAL_FUZZ_EXPECT(std::isfinite(std.position_m) && std.position_m > 0.0 &&
                           std::isfinite(std.heading_rad) &&
                           std.heading_rad > 0.0,
                       "a guess std that is not positive and finite");
  });
  lrfcal::fuzz::RunReader([&] {
    const int n = cli::ParseSweepCount("scans", value, "simulate");
    LRFCAL_FUZZ_EXPECT(n >= 1 && n <= cli::kMaxSweeps,
                       "a sweep count outside [1, kMaxSweeps]");
  });
  lrfcal::fuzz::RunReader([&] {
    if (cli::FlagValueProblem("double", value).empty()) {
      double v = 0.0;
      LRFCAL_FUZZ_EXPECT(
          lrfcal::internal::ParseDouble(value, &v) && std::isfinite(v),
          "a double flag value passed that is no finite number");
    }
    if (cli::FlagValueProblem("int32", value).empty()) {
      LRFCAL_FUZZ_EXPECT(
          !value.empty() &&
              value.find_first_not_of("-0123456789") == std::string::npos,
          "an integer flag value passed that is not decimal digits");
    }
  });
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  std::vector<std::string> args(1);
  for (char c : bytes) {
    if (c == '\n') {
      args.emplace_back();
    } else {
      args.back().push_back(c);
    }
  }
  return lrfcal::fuzz::RunReader([&] {
    const cli::ParsedFlags parsed = cli::ParseFlagArgs(
        args, [](const std::string& name) { return name == "resume"; });
    LRFCAL_FUZZ_EXPECT(parsed.flags.size() <= args.size(),
                       "more flags than arguments");
    LRFCAL_FUZZ_EXPECT(parsed.warnings.size() <= parsed.flags.size(),
                       "more warnings than flags");
    for (const cli::FlagArg& f : parsed.flags) {
      LRFCAL_FUZZ_EXPECT(
          !f.name.empty() && f.name.find('=') == std::string::npos,
          "a flag name that is empty or holds '='");
      CheckValue(f.value);
    }
    // A value alone too, as --pose's text reaches its parser.
    for (const std::string& arg : args) CheckValue(arg);
  });
}
