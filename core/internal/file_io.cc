#include "core/internal/file_io.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <climits>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "core/error.h"

namespace lrfcal {
namespace {

namespace fs = std::filesystem;

// Linux's limit on one name in a folder (NAME_MAX, 255 bytes on every file
// system it mounts): a temporary name must fit it even when the target's
// name already does exactly.
constexpr size_t kMaxNameBytes = NAME_MAX;
// Symlinks followed before giving up on a loop: Linux's own limit
// (MAXSYMLINKS, 40).
constexpr int kMaxSymlinks = 40;

std::string ErrnoText() { return std::strerror(errno); }

// What a file that is not a regular file is, for a message.
std::string KindOf(mode_t mode) {
  if (S_ISDIR(mode)) return "a folder";
  if (S_ISFIFO(mode)) return "a pipe";
  if (S_ISSOCK(mode)) return "a socket";
  return "a device";
}

// 'path' with its symlinks followed to the file they end at, which need not
// exist (a dangling link's target is where the file is to be written).
fs::path FollowSymlinks(const std::string& path) {
  fs::path p = path;
  for (int links = 0;; ++links) {
    std::error_code error;
    if (!fs::is_symlink(fs::symlink_status(p, error))) return p;
    if (links == kMaxSymlinks) {
      throw InputError(path, 0, "cannot write: a loop of symbolic links");
    }
    const fs::path target = fs::read_symlink(p, error);
    if (error) throw InputError(path, 0, "cannot write: " + error.message());
    p = target.is_absolute() ? target : p.parent_path() / target;
  }
}

// A name for the temporary file beside 'target', unique to this process
// and call: the target's name cut to fit NAME_MAX with the suffix, and cut
// between UTF-8 characters, not inside one.
fs::path TemporaryBeside(const fs::path& target) {
  static std::atomic<unsigned> counter{0};
  const std::string suffix =
      "." + std::to_string(getpid()) + "." + std::to_string(counter++) + ".tmp";
  std::string name = target.filename().string();
  if (name.size() + suffix.size() > kMaxNameBytes) {
    name.resize(kMaxNameBytes - suffix.size());
    size_t start = name.size();  // of the last character
    while (start > 0 && (name[start - 1] & 0xC0) == 0x80) --start;
    if (start > 0) {
      const unsigned char lead = static_cast<unsigned char>(name[start - 1]);
      const size_t length = lead < 0x80   ? 1
                            : lead < 0xE0 ? 2
                            : lead < 0xF0 ? 3
                                          : 4;
      if (start - 1 + length > name.size()) name.resize(start - 1);
    }
  }
  return target.parent_path() / (name + suffix);
}

// Writes all of 'bytes' to 'fd' and closes it (after an fsync, when
// 'sync'), throwing InputError for 'path' at the first error: a full disk
// may only tell at the fsync or the close.
void WriteAndClose(int fd, const std::string& bytes, bool sync,
                   const std::string& path) {
  size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const std::string why = n < 0 ? ErrnoText() : "nothing written";
      close(fd);
      throw InputError(path, 0, "write failed: " + why);
    }
    done += static_cast<size_t>(n);
  }
  if (sync && fsync(fd) != 0) {
    const std::string why = ErrnoText();
    close(fd);
    throw InputError(path, 0, "write failed: " + why);
  }
  if (close(fd) != 0) throw InputError(path, 0, "write failed: " + ErrnoText());
}

}  // namespace

void OpenForReading(const std::string& path, const std::string& what,
                    std::ifstream* in) {
  // stat first: open() on a FIFO blocks until a writer comes.
  struct stat status;
  if (stat(path.c_str(), &status) == 0 && !S_ISREG(status.st_mode)) {
    throw InputError(path, 0,
                     what + " is " + KindOf(status.st_mode) + ", not a file");
  }
  in->open(path, std::ios::binary);
  if (!*in) throw CannotOpenError(path, 0, "cannot open " + what);
}

void WriteFileAtomically(const std::string& path, const std::string& bytes) {
  const fs::path target = FollowSymlinks(path);
  struct stat status;
  const bool exists = stat(target.c_str(), &status) == 0;
  if (exists && S_ISDIR(status.st_mode)) {
    throw InputError(path, 0, "cannot write: it is a folder, not a file");
  }
  if (exists && !S_ISREG(status.st_mode)) {
    // A device or a FIFO: written in place, as a shell's '>' writes it.
    const int fd = open(target.c_str(), O_WRONLY | O_TRUNC | O_CLOEXEC);
    if (fd < 0) throw InputError(path, 0, "cannot write: " + ErrnoText());
    WriteAndClose(fd, bytes, /*sync=*/false, path);
    return;
  }
  const fs::path temporary = TemporaryBeside(target);
  const int fd =
      open(temporary.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
  if (fd < 0) {
    if (errno == ENOENT) {
      throw InputError(path, 0, "cannot write: its folder is not there");
    }
    throw InputError(path, 0, "cannot write: " + ErrnoText());
  }
  try {
    if (exists) {
      if (fchmod(fd, status.st_mode & 07777) != 0) {
        throw InputError(path, 0, "cannot keep its mode: " + ErrnoText());
      }
      if (fchown(fd, status.st_uid, status.st_gid) != 0) {
        // Only root may give a file away; anyone else's file is theirs
        // anyway, or becomes the writer's, as any file it writes.
      }
    }
    WriteAndClose(fd, bytes, /*sync=*/true, path);
  } catch (const InputError&) {
    unlink(temporary.c_str());
    throw;
  }
  if (rename(temporary.c_str(), target.c_str()) != 0) {
    const std::string why = ErrnoText();
    unlink(temporary.c_str());
    throw InputError(path, 0,
                     "cannot rename the temporary file into place: " + why);
  }
}

bool SameFile(const std::string& a, const std::string& b) {
  struct stat status_a, status_b;
  const bool has_a = stat(a.c_str(), &status_a) == 0;
  const bool has_b = stat(b.c_str(), &status_b) == 0;
  if (has_a && has_b) {
    return status_a.st_dev == status_b.st_dev &&
           status_a.st_ino == status_b.st_ino;
  }
  if (has_a || has_b) return false;
  auto normal = [](const std::string& path, fs::path* out) {
    std::error_code error;
    const fs::path absolute = fs::absolute(path, error);
    if (!error) *out = fs::weakly_canonical(absolute, error);
    return !error;
  };
  fs::path path_a, path_b;
  if (!normal(a, &path_a) || !normal(b, &path_b)) return a == b;
  return path_a == path_b;
}

}  // namespace lrfcal
