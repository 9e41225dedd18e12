#ifndef LRFCAL_CORE_FILE_IO_H_
#define LRFCAL_CORE_FILE_IO_H_

#include <fstream>
#include <string>

namespace lrfcal {

// Writes 'bytes' to 'path' through a temporary file renamed into place, so
// that a reader never sees half a report, table or plot, and an interrupted
// run leaves the previous file whole. Throws InputError naming 'path' when
// it cannot.
void WriteFileAtomically(const std::string& path, const std::string& bytes);

// Opens 'path' for reading into 'in' (binary). Throws InputError naming
// 'path': "cannot open 'what'" (a CannotOpenError) when it cannot, "... is a
// folder, not a file" for a folder (which would otherwise read as an empty
// file).
void OpenForReading(const std::string& path, const std::string& what,
                    std::ifstream* in);

}  // namespace lrfcal

#endif  // LRFCAL_CORE_FILE_IO_H_
