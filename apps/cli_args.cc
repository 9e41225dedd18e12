#include "apps/cli_args.h"

#include <cmath>
#include <cstdio>
#include <map>

#include "core/error.h"
#include "core/internal/text_fields.h"
#include "core/internal/wall_builder.h"

namespace lrfcal {
namespace cli {
namespace {

[[noreturn]] void FlagError(const std::string& flag,
                            const std::string& problem) {
  throw InputError("--" + flag, 0, problem);
}

// 'text' split at every comma, empty parts kept: "1,2," is three parts, the
// last empty, not two.
std::vector<std::string> SplitCommas(const std::string& text) {
  std::vector<std::string> parts(1);
  for (char c : text) {
    if (c == ',') {
      parts.emplace_back();
    } else {
      parts.back().push_back(c);
    }
  }
  return parts;
}

// 'text' with at most 40 characters of it, for a message.
std::string Shown(const std::string& text) {
  return text.size() <= 40 ? text : text.substr(0, 40) + "...";
}

}  // namespace

ParsedFlags ParseFlagArgs(
    const std::vector<std::string>& args,
    const std::function<bool(const std::string&)>& is_bool) {
  ParsedFlags parsed;
  for (std::string arg : args) {
    const bool dashes = arg.rfind("--", 0) == 0;
    if (dashes && arg.find('=') == std::string::npos && is_bool(arg.substr(2)))
      arg += "=true";
    const size_t equals = arg.find('=');
    if (!dashes || equals == std::string::npos || equals == 2) {
      parsed.error =
          "unexpected argument '" + Shown(arg) + "' (flags are --name=value)";
      return parsed;
    }
    parsed.flags.push_back({arg.substr(2, equals - 2), arg.substr(equals + 1)});
  }
  std::map<std::string, int> times;
  for (const FlagArg& f : parsed.flags) ++times[f.name];
  for (const auto& [name, count] : times) {
    if (count < 2) continue;
    std::string last;
    for (const FlagArg& f : parsed.flags) {
      if (f.name == name) last = f.value;
    }
    parsed.warnings.push_back(
        "--" + name + " given " +
        (count == 2 ? std::string("twice") : std::to_string(count) + " times") +
        "; the last value '" + Shown(last) + "' is used");
  }
  return parsed;
}

std::string FlagValueProblem(const std::string& type,
                             const std::string& value) {
  if (type == "double") {
    double v = 0.0;
    if (!internal::ParseDouble(value, &v) || !std::isfinite(v)) {
      return "'" + Shown(value) + "' is not a finite decimal number";
    }
  } else if (type == "int32" || type == "int64" || type == "uint32" ||
             type == "uint64") {
    const bool is_signed = type[0] == 'i';
    const size_t digits = is_signed && value.rfind('-', 0) == 0 ? 1 : 0;
    if (value.size() == digits ||
        value.find_first_not_of("0123456789", digits) != std::string::npos) {
      return "'" + Shown(value) + "' is not a whole number";
    }
  }
  return "";
}

double HeadingRad(const std::string& flag, double degrees) {
  if (!(std::abs(degrees) <= kMaxHeadingDeg)) {
    char text[160];
    std::snprintf(text, sizeof(text),
                  "heading %g deg is beyond +-%g deg: not an angle anyone "
                  "means (degrees wanted)",
                  degrees, kMaxHeadingDeg);
    FlagError(flag, text);
  }
  return DegToRad(degrees);
}

Pose2 ParsePose(const std::string& flag, const std::string& text) {
  const std::vector<std::string> parts = SplitCommas(text);
  if (parts.size() != 3) {
    FlagError(flag, "want X,Y,THETA_DEG, got '" + Shown(text) + "'");
  }
  double v[3];
  for (int i = 0; i < 3; ++i) {
    if (!internal::ParseDouble(parts[i], &v[i]) || !std::isfinite(v[i])) {
      FlagError(flag, "'" + Shown(parts[i]) +
                          "' is not a finite number (want X,Y,THETA_DEG)");
    }
  }
  for (int i = 0; i < 2; ++i) {
    if (std::abs(v[i]) > internal::kMaxCoordinateM) {
      char problem[160];
      std::snprintf(problem, sizeof(problem),
                    "%s = %g m is beyond the maps' +-%.0f m (another unit?)",
                    i == 0 ? "X" : "Y", v[i], internal::kMaxCoordinateM);
      FlagError(flag, problem);
    }
  }
  return Pose2(v[0], v[1], HeadingRad(flag, v[2]));
}

GuessStd ParseGuessStd(const std::string& text) {
  const std::vector<std::string> parts = SplitCommas(text);
  if (parts.size() != 2) {
    FlagError("guess_std", "want two positive numbers POS_M,THETA_DEG, got '" +
                               Shown(text) + "'");
  }
  double v[2];
  for (int i = 0; i < 2; ++i) {
    if (!internal::ParseDouble(parts[i], &v[i]) || !std::isfinite(v[i]) ||
        !(v[i] > 0.0)) {
      FlagError("guess_std", "'" + Shown(parts[i]) +
                                 "' is not a positive number (want "
                                 "POS_M,THETA_DEG)");
    }
  }
  // Below a micrometre or a millionth of a degree a std claims a guess a
  // thousand times finer than any LRF measures, and its inverse square
  // overflows (1e-300 m was "inf stds from the guess", 1e-320 deg a zero
  // std in radians); beyond the maps' extent, or kMaxHeadingDeg, it says no
  // more than leaving the guess out (1e308 deg overflowed to an infinite
  // std).
  constexpr double kMinStd = 1e-6;
  if (!(v[0] >= kMinStd && v[0] <= internal::kMaxExtentM && v[1] >= kMinStd &&
        v[1] <= kMaxHeadingDeg)) {
    char problem[200];
    std::snprintf(problem, sizeof(problem),
                  "'%s' is outside [%g, %.0f] m, [%g, %.0f] deg",
                  Shown(text).c_str(), kMinStd, internal::kMaxExtentM, kMinStd,
                  kMaxHeadingDeg);
    FlagError("guess_std", problem);
  }
  return {v[0], DegToRad(v[1])};
}

int ParseSweepCount(const std::string& flag, const std::string& text,
                    const std::string& command) {
  double n = 0.0;
  if (!internal::ParseDouble(text, &n) || !(n >= 1.0 && n <= kMaxSweeps) ||
      n != std::floor(n)) {
    FlagError(flag, command + " wants a whole number of sweeps from 1 to " +
                        std::to_string(static_cast<int>(kMaxSweeps)) +
                        ", got '" + Shown(text) + "'");
  }
  return static_cast<int>(n);
}

}  // namespace cli
}  // namespace lrfcal
