#include "core/internal/text_fields.h"

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>

#include "core/error.h"
#include "core/internal/limits.h"

namespace lrfcal {
namespace internal {

FieldReader::FieldReader(std::istream* in, std::string file_name)
    : in_(in), file_name_(std::move(file_name)) {}

bool FieldReader::Next() {
  while (ReadTextLine(*in_, file_name_, line_number_ + 1, &line_)) {
    ++line_number_;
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

bool ReadTextLine(std::istream& in, const std::string& file, int line_number,
                  std::string* line, bool allow_ctrl_z) {
  line->clear();
  std::streambuf* buffer = in.rdbuf();
  if (buffer == nullptr || !in.good()) return false;
  using Traits = std::char_traits<char>;
  bool any = false;
  // A UTF-8 byte-order mark, which some editors (Windows' Notepad, Excel's
  // "CSV UTF-8") put first, is no text of the file: dropped from the start
  // of its first line, for every text format at once.
  bool at_start = line_number == 1;
  for (;;) {
    const Traits::int_type c = buffer->sbumpc();
    if (Traits::eq_int_type(c, Traits::eof())) {
      in.setstate(std::ios::eofbit);
      return any;
    }
    any = true;
    const unsigned char byte = static_cast<unsigned char>(c);
    if (byte == '\n') return true;
    if (byte < 32 && byte != '\t' && byte != '\r' &&
        !(allow_ctrl_z && byte == 0x1a)) {
      throw InputError(file, line_number,
                       "not a text line (control byte " + std::to_string(byte) +
                           "): is this a binary file?");
    }
    if (line->size() >= kMaxLineBytes) {
      throw InputError(file, line_number,
                       "line longer than " +
                           std::to_string(kMaxLineBytes >> 20) +
                           " MiB: is this a text file?");
    }
    line->push_back(static_cast<char>(byte));
    if (at_start && line->size() == 3) {
      if (*line == "\xEF\xBB\xBF") line->clear();
      at_start = false;
    }
  }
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

namespace {

// True when 'text' is a decimal number as the readers' formats write one:
// an optional sign, digits with an optional point (at least one digit), and
// an optional exponent; or, signed or not, "inf", "infinity" or "nan" in any
// case. strtod alone also takes hex floats ("0x1p3" is 8), "nan(...)" and
// leading blanks: no file or flag of lrfcal writes those, so one is a
// mistake to report, not a number to guess at.
bool IsDecimalNumber(const std::string& text) {
  size_t i = 0;
  if (i < text.size() && (text[i] == '+' || text[i] == '-')) ++i;
  if (i < text.size() && std::isalpha(static_cast<unsigned char>(text[i]))) {
    std::string word = text.substr(i);
    for (char& c : word) c = static_cast<char>(std::tolower(c));
    return word == "inf" || word == "infinity" || word == "nan";
  }
  auto digits = [&text, &i] {
    const size_t start = i;
    while (i < text.size() && std::isdigit(static_cast<unsigned char>(text[i])))
      ++i;
    return i - start;
  };
  size_t mantissa = digits();
  if (i < text.size() && text[i] == '.') {
    ++i;
    mantissa += digits();
  }
  if (mantissa == 0) return false;
  if (i < text.size() && (text[i] == 'e' || text[i] == 'E')) {
    ++i;
    if (i < text.size() && (text[i] == '+' || text[i] == '-')) ++i;
    if (digits() == 0) return false;
  }
  return i == text.size();
}

}  // namespace

bool ParseDouble(const std::string& text, double* value) {
  if (!IsDecimalNumber(text)) return false;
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
