#include "core/file_io.h"

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "core/error.h"

namespace lrfcal {

void OpenForReading(const std::string& path, const std::string& what,
                    std::ifstream* in) {
  std::error_code error;
  if (std::filesystem::is_directory(path, error)) {
    throw InputError(path, 0, what + " is a folder, not a file");
  }
  in->open(path, std::ios::binary);
  if (!*in) throw CannotOpenError(path, 0, "cannot open " + what);
}

void WriteFileAtomically(const std::string& path, const std::string& bytes) {
  const std::string temporary = path + ".tmp";
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    if (!out) throw InputError(path, 0, "cannot write (is the folder there?)");
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    out.close();
    if (!out) {
      std::remove(temporary.c_str());
      throw InputError(path, 0, "write failed");
    }
  }
  if (std::rename(temporary.c_str(), path.c_str()) != 0) {
    std::remove(temporary.c_str());
    throw InputError(path, 0, "cannot rename the temporary file into place");
  }
}

}  // namespace lrfcal
