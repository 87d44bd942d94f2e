// The replay half of the fuzz targets: a main() for the normal build (gcc,
// no libFuzzer) that feeds every file of the folders it is given to the
// target's LLVMFuzzerTestOneInput, as libFuzzer does when it runs a corpus.
// ctest runs it over fuzz/corpus/<target> and fuzz/regressions/<target>, so
// an input that once crashed a reader keeps being tried in `make test`.
//
// It fails the way the fuzzer would: a target aborts (a message that is not
// one line, a broken promise) or lets an exception escape (std::terminate),
// and the process dies of SIGABRT; the handler below first names the input.
// A folder that is missing or holds no file fails too, so that a test with
// a mistyped path cannot pass by replaying nothing.
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace {

namespace fs = std::filesystem;

// The input being replayed, for the signal handler (which may only write).
char g_current[4096] = "";

void nameInputAndDie(int signal) {
  const char prefix[] = "fuzz replay: crashed on input ";
  [[maybe_unused]] ssize_t ignored = ::write(STDERR_FILENO, prefix, sizeof prefix - 1);
  ignored = ::write(STDERR_FILENO, g_current, std::strlen(g_current));
  ignored = ::write(STDERR_FILENO, "\n", 1);
  ::signal(signal, SIG_DFL);
  ::raise(signal);
}

std::vector<fs::path> inputsIn(const fs::path& dir) {
  std::vector<fs::path> files;
  std::error_code ec;
  for (const fs::directory_entry& entry : fs::recursive_directory_iterator(dir, ec)) {
    if (entry.is_regular_file()) files.push_back(entry.path());
  }
  if (ec) files.clear();
  std::sort(files.begin(), files.end());  // the same order on every run
  return files;
}

void replay(const fs::path& file) {
  std::snprintf(g_current, sizeof g_current, "%s", file.c_str());
  std::ifstream in(file, std::ios::binary);
  const std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s DIR... (replays every file in each DIR)\n", argv[0]);
    return 2;
  }
  for (int sig : {SIGABRT, SIGSEGV, SIGBUS, SIGFPE, SIGILL}) ::signal(sig, nameInputAndDie);
  for (int i = 1; i < argc; ++i) {
    const std::vector<fs::path> files = inputsIn(argv[i]);
    if (files.empty()) {
      std::fprintf(stderr, "fuzz replay: no inputs in %s (missing or empty folder)\n", argv[i]);
      return 1;
    }
    for (const fs::path& file : files) replay(file);
    std::printf("fuzz replay: %zu inputs from %s, none crashed\n", files.size(), argv[i]);
  }
  return 0;
}
