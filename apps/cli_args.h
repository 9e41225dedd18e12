#ifndef LRFCAL_APPS_CLI_ARGS_H_
#define LRFCAL_APPS_CLI_ARGS_H_

// The command line's text, parsed without gflags' globals, so that
// fuzz/cli_args_fuzzer.cc reaches every parser the lrfcal command uses on
// the user's words. A bad value throws InputError("--<flag>", 0, problem),
// which the command prints as "--flag: problem" with exit code 2.

#include <functional>
#include <string>
#include <vector>

#include "core/pose2.h"

namespace lrfcal {
namespace cli {

// The most sweeps simulate and crlb take: a million, four orders beyond the
// paper's 100 sweeps a calibration, and well within an int.
constexpr double kMaxSweeps = 1e6;

// One "--name=value" of the command line.
struct FlagArg {
  std::string name;
  std::string value;
};

struct ParsedFlags {
  std::vector<FlagArg> flags;  // in the order given
  // One line for each flag given more than once: the last value is used, as
  // in a shell script that sets a variable twice, and the user is told.
  std::vector<std::string> warnings;
  // Not empty when an argument is not a flag (the message, without
  // "lrfcal: error: "); 'flags' then holds those before it.
  std::string error;
};

// Splits the arguments after the command into flags: "--name=value", or
// "--name" alone for a flag that 'is_bool' says is a bool (then "true").
ParsedFlags ParseFlagArgs(
    const std::vector<std::string>& args,
    const std::function<bool(const std::string&)>& is_bool);

// Why 'value' is no value for a gflags flag of 'type' ("double", "int32",
// ...), or "" when it may be given to gflags. gflags' own parsers take more
// than lrfcal's files do: hex ("0x1p3", "0x10"), "nan" and "inf" for
// numbers that are distances, angles and counts; those are refused here.
std::string FlagValueProblem(const std::string& type, const std::string& value);

// "X,Y,THETA_DEG" (m, m, degrees) of flag 'flag': finite, the position
// within the maps' coordinate limit (internal::kMaxCoordinateM), the
// heading within kMaxHeadingDeg.
Pose2 ParsePose(const std::string& flag, const std::string& text);

// A heading in degrees given by flag 'flag' (calibrate's --theta_deg),
// checked as ParsePose checks one; returned in radians.
double HeadingRad(const std::string& flag, double degrees);

// --guess_std's "POS_M,THETA_DEG": two positive numbers, within [1e-6 m,
// the maps' coordinate limit] and [1e-6 deg, kMaxHeadingDeg].
struct GuessStd {
  double position_m = 0.0;
  double heading_rad = 0.0;
};
GuessStd ParseGuessStd(const std::string& text);

// A number of sweeps (simulate, crlb: --sweeps): whole, 1 to kMaxSweeps;
// 'command' names who wants it.
int ParseSweepCount(const std::string& flag, const std::string& text,
                    const std::string& command);

}  // namespace cli
}  // namespace lrfcal

#endif  // LRFCAL_APPS_CLI_ARGS_H_
