#ifndef LRFCAL_CORE_INTERNAL_TEXT_FIELDS_H_
#define LRFCAL_CORE_INTERNAL_TEXT_FIELDS_H_

#include <istream>
#include <string>
#include <vector>

namespace lrfcal {
namespace internal {

// Reads delimited text line by line for the file readers: strips '#'
// comments and surrounding blanks, splits on commas and/or whitespace, and
// keeps the 1-based line number for error messages.
class FieldReader {
 public:
  FieldReader(std::istream* in, std::string file_name);

  // Advances to the next line that is not blank after stripping comments.
  // Returns false at the end of the input. Throws InputError on a line with
  // bytes that cannot be text (a binary file) or one longer than
  // kMaxLineBytes (ReadTextLine).
  bool Next();

  int line_number() const { return line_number_; }
  const std::vector<std::string>& fields() const { return fields_; }
  const std::string& file_name() const { return file_name_; }

  // Field 'i' as a finite double; throws InputError naming the line, the
  // column 'what' and the offending text otherwise.
  double Finite(size_t i, const std::string& what) const;

  // Throws InputError for this line with 'problem'.
  [[noreturn]] void Fail(const std::string& problem) const;

 private:
  std::istream* in_;
  std::string file_name_;
  int line_number_ = 0;
  std::string line_;
  std::vector<std::string> fields_;
};

// Reads the next line of 'in' into 'line', without its '\n'; returns false
// at the end of the input. Reads at most kMaxLineBytes and stops at the first
// byte that cannot be text (a control byte other than tab and CR; also
// Ctrl-Z when 'allow_ctrl_z'), throwing InputError for 'file' at
// 'line_number': a binary file or a 1 GB file without newlines fails at once,
// in bounded memory. Line 1 loses a UTF-8 byte-order mark it starts with.
bool ReadTextLine(std::istream& in, const std::string& file, int line_number,
                  std::string* line, bool allow_ctrl_z = false);

// Parses 'text' as a decimal double: [+-]digits[.digits][e[+-]digits], or
// [+-]inf, infinity or nan (any case). Returns false when the whole text is
// not one: hex floats ("0x1p3"), "nan(...)", blanks around it, and a
// finite number too large for a double are refused.
bool ParseDouble(const std::string& text, double* value);

}  // namespace internal
}  // namespace lrfcal

#endif  // LRFCAL_CORE_INTERNAL_TEXT_FIELDS_H_
