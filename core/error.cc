#include "core/error.h"

#include <cstdio>

namespace lrfcal {
namespace {

bool IsControl(char c) {
  const unsigned char byte = static_cast<unsigned char>(c);
  return byte < 0x20 || byte == 0x7f;
}

// 'text' with its control bytes escaped, C-style ("\n", "\x1b"), and, when
// 'quote', also '"' and '\': the message is one line whatever a path holds.
std::string Escaped(const std::string& text, bool quote) {
  std::string out;
  for (const char c : text) {
    if (c == '\n') {
      out += "\\n";
    } else if (c == '\r') {
      out += "\\r";
    } else if (c == '\t') {
      out += "\\t";
    } else if (IsControl(c)) {
      char hex[8];
      std::snprintf(hex, sizeof(hex), "\\x%02x", static_cast<unsigned char>(c));
      out += hex;
    } else {
      if (quote && (c == '"' || c == '\\')) out += '\\';
      out += c;
    }
  }
  return out;
}

std::string FormatMessage(const std::string& file, int line,
                          const std::string& problem) {
  bool control = false;
  for (const char c : file) control = control || IsControl(c);
  // A path with a newline (or any control byte) in quotes, escaped; any
  // other as it is, for the editor and the terminal that jump to file:line.
  std::string where = file.empty() ? std::string("<input>")
                      : control    ? "\"" + Escaped(file, true) + "\""
                                   : file;
  if (line > 0) where += ":" + std::to_string(line);
  return where + ": " + Escaped(problem, false);
}

}  // namespace

InputError::InputError(const std::string& file, int line,
                       const std::string& problem)
    : std::runtime_error(FormatMessage(file, line, problem)),
      file_(file),
      line_(line),
      problem_(problem) {}

}  // namespace lrfcal
