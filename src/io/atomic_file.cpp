// Atomic file replacement: write next to the target, then rename over it.
// rename() within one directory is atomic on POSIX file systems.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>

#include "csmfrac/error.hpp"
#include "csmfrac/export.hpp"

namespace csmfrac {

void writeFileAtomic(const std::string& path, const std::string& content) {
  // The process id keeps two runs writing into one folder off each other's
  // temporary files.
  const std::string tmp = path + ".tmp" + std::to_string(::getpid());
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw Error(ErrorKind::Io, path + ": cannot open for writing");
    out.write(content.data(), std::streamsize(content.size()));
    out.close();
    if (out.fail()) {
      std::remove(tmp.c_str());
      throw Error(ErrorKind::Io, path + ": write failed (disk full?)");
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::remove(tmp.c_str());
    throw Error(ErrorKind::Io, path + ": cannot replace file: " + ec.message());
  }
}

}  // namespace csmfrac
