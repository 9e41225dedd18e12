#ifndef LRFCAL_CORE_INTERNAL_FILE_IO_H_
#define LRFCAL_CORE_INTERNAL_FILE_IO_H_

#include <fstream>
#include <string>

namespace lrfcal {

// Writes 'bytes' to 'path'. A regular file, or none yet, is written through
// a temporary file in its folder, synced and renamed into place, so that a
// reader never sees half a report, table or plot, and an interrupted run
// leaves the previous file whole; the file keeps its mode (and, for root,
// its owner). A symlink is followed: its target is written so, the link
// stays. Anything else (a device such as /dev/null, a FIFO) is written in
// place, as a shell's '>' would: renaming over it would replace it. Throws
// InputError naming 'path' when it cannot, a write error (a full disk, as
// on /dev/full) included, and for a folder.
void WriteFileAtomically(const std::string& path, const std::string& bytes);

// Opens 'path' for reading into 'in' (binary). Throws InputError naming
// 'path': "cannot open 'what'" (a CannotOpenError) when it cannot; "'what'
// is a folder, not a file" for a folder (which would otherwise read as an
// empty file); "... is a pipe, not a file" for a FIFO (whose open() would
// wait for a writer, forever if none comes), and so for a socket or a
// device: every input is read from a regular file.
void OpenForReading(const std::string& path, const std::string& what,
                    std::ifstream* in);

// Whether 'a' and 'b' name the same file. When both exist, by identity
// (device and inode), so that a hard link, a symlink or "./a" is 'a'; when
// neither does (outputs yet to be written), by their absolute normal paths,
// symlinks of the folders that exist followed; never when only one does.
bool SameFile(const std::string& a, const std::string& b);

}  // namespace lrfcal

#endif  // LRFCAL_CORE_INTERNAL_FILE_IO_H_
