#ifndef LRFCAL_CORE_ERROR_H_
#define LRFCAL_CORE_ERROR_H_

#include <stdexcept>
#include <string>

namespace lrfcal {

// A user's input is unusable: a malformed file, a value out of range, a scan
// with no valid returns. Not a bug, so not a CHECK: the command line turns it
// into one stderr line "file:line: problem" and exit code 2.
class InputError : public std::runtime_error {
 public:
  // 'line' is 1-based; 0 when the problem is not tied to one line.
  InputError(const std::string& file, int line, const std::string& problem);

  const std::string& file() const { return file_; }
  int line() const { return line_; }
  const std::string& problem() const { return problem_; }

 private:
  std::string file_;
  int line_;
  std::string problem_;
};

// A file could not be opened (missing, not permitted, a mount gone): a
// state of the file system, maybe for a moment, not a verdict on the file's
// contents. lrfcal network never keeps such a failure for --resume.
class CannotOpenError : public InputError {
 public:
  using InputError::InputError;
};

}  // namespace lrfcal

#endif  // LRFCAL_CORE_ERROR_H_
