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

void requireWritableFile(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (fs::exists(status) && !fs::is_regular_file(status))
    throw Error(ErrorKind::Io, locate(path, 0, "cannot write: it exists and is not a regular file"));
  const fs::path parent = fs::path(path).parent_path();
  const std::string folder = parent.empty() ? "." : parent.string();
  if (!fs::is_directory(folder, ec))
    throw Error(ErrorKind::Io, locate(path, 0, "cannot write: its folder " + folder + " does not exist"));
  if (::access(folder.c_str(), W_OK) != 0)
    throw Error(ErrorKind::Io, locate(path, 0, "cannot write: its folder " + folder + " is not writable"));
}

void requireWritableFolder(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::path at = path.empty() ? fs::path(".") : fs::path(path);
  // The folder itself, or the nearest parent that exists (which the run
  // would create the rest in).
  while (!fs::exists(fs::symlink_status(at, ec)) && at.has_relative_path() && at.has_parent_path() &&
         at.parent_path() != at)
    at = at.parent_path();
  if (!fs::exists(at, ec)) at = ".";
  const bool itself = fs::absolute(at, ec) == fs::absolute(path, ec);
  const std::string which = itself ? "" : " (its parent " + at.string() + ")";
  if (!fs::is_directory(at, ec))
    throw Error(ErrorKind::Io, path + ": cannot write output there: " + (itself ? "it" : "its parent " + at.string()) +
                                   " exists and is not a folder");
  if (::access(at.c_str(), W_OK | X_OK) != 0)
    throw Error(ErrorKind::Io, path + ": cannot write output there: the folder" + which + " is not writable");
}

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
