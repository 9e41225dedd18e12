#include "core/internal/text_fields.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>

#include "core/error.h"

namespace lrfcal {
namespace internal {

FieldReader::FieldReader(std::istream* in, std::string file_name)
    : in_(in), file_name_(std::move(file_name)) {}

bool FieldReader::Next() {
  while (std::getline(*in_, line_)) {
    ++line_number_;
    for (unsigned char c : line_) {
      if (c == 0 || (c < 32 && c != '\t' && c != '\r')) {
        Fail("not a text line (control byte " + std::to_string(c) +
             "): is this a binary file?");
      }
    }
    const size_t hash = line_.find('#');
    if (hash != std::string::npos) line_.resize(hash);
    fields_.clear();
    // With a comma on the line, fields are comma separated (so "1,,2" has an
    // empty middle field) and trimmed; without one, blank separated.
    const bool commas = line_.find(',') != std::string::npos;
    std::string field;
    auto flush = [this, &field](bool keep_empty) {
      const size_t first = field.find_first_not_of(" \t\r");
      const size_t last = field.find_last_not_of(" \t\r");
      std::string trimmed = first == std::string::npos
                                ? std::string()
                                : field.substr(first, last - first + 1);
      if (keep_empty || !trimmed.empty()) fields_.push_back(trimmed);
      field.clear();
    };
    for (char c : line_) {
      const bool separator =
          commas ? c == ',' : (c == ' ' || c == '\t' || c == '\r');
      if (separator) {
        flush(commas);
      } else {
        field.push_back(c);
      }
    }
    flush(commas);
    if (!fields_.empty()) return true;
  }
  return false;
}

double FieldReader::Finite(size_t i, const std::string& what) const {
  if (i >= fields_.size()) Fail("missing " + what);
  double value = 0.0;
  if (!ParseDouble(fields_[i], &value)) {
    Fail(what + " '" + fields_[i] + "' is not a number");
  }
  if (!std::isfinite(value)) Fail(what + " is " + fields_[i]);
  return value;
}

void FieldReader::Fail(const std::string& problem) const {
  throw InputError(file_name_, line_number_, problem);
}

bool ParseDouble(const std::string& text, double* value) {
  if (text.empty()) return false;
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (end != text.c_str() + text.size()) return false;
  // strtod sets ERANGE on overflow (returns inf) and on underflow (returns a
  // tiny value); the first is not a usable coordinate, the second is ~0.
  if (errno == ERANGE && std::isinf(v)) return false;
  *value = v;
  return true;
}

}  // namespace internal
}  // namespace lrfcal
