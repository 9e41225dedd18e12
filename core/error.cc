#include "core/error.h"

namespace lrfcal {
namespace {

std::string FormatMessage(const std::string& file, int line,
                          const std::string& problem) {
  std::string where = file.empty() ? std::string("<input>") : file;
  if (line > 0) where += ":" + std::to_string(line);
  return where + ": " + problem;
}

}  // namespace

InputError::InputError(const std::string& file, int line,
                       const std::string& problem)
    : std::runtime_error(FormatMessage(file, line, problem)),
      file_(file),
      line_(line),
      problem_(problem) {}

}  // namespace lrfcal
