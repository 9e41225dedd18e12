#ifndef LRFCAL_CORE_FILE_IO_H_
#define LRFCAL_CORE_FILE_IO_H_

#include <string>

namespace lrfcal {

// Writes 'bytes' to 'path' through a temporary file renamed into place, so
// that a reader never sees half a report, table or plot, and an interrupted
// run leaves the previous file whole. Throws InputError naming 'path' when
// it cannot.
void WriteFileAtomically(const std::string& path, const std::string& bytes);

}  // namespace lrfcal

#endif  // LRFCAL_CORE_FILE_IO_H_
