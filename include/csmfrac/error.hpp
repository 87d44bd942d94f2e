// The one error type the library throws. Its message already names the file,
// line, key or element at fault, so the CLI prints it as one line.
#pragma once

#include <stdexcept>
#include <string>

namespace csmfrac {

enum class ErrorKind {
  Io,        // a file could not be opened, read or written
  Parse,     // malformed file contents (mesh, surface, scene syntax)
  Mesh,      // a mesh that parses but is unusable (degenerate tets, empty, ...)
  Scene,     // scene validation: unknown key, wrong type, out-of-range value
  Usage,     // wrong use of the API or CLI
  Simulation,  // the simulation itself failed (diverged)
  Graphics,    // no OpenGL context or window could be made (rendering, viewer)
  Interrupted,  // stopped by interruptRequested() (SIGINT or SIGTERM in the CLI)
  Gpu,          // the GPU backend: no Vulkan, no such device, device lost, out of GPU memory
};

// `text` as one clean line for a terminal: newline, carriage return and tab
// as \n, \r and \t, every other control byte (and DEL, and the C1 controls
// U+0080 to U+009F in UTF-8) as \xNN. A message
// that quotes a file, a scene string or an argument can then neither break
// the line, move the cursor, nor end early at a NUL byte.
std::string oneLine(const std::string& text);

// Its message is one line (oneLine), whatever the input it quotes.
class Error : public std::runtime_error {
 public:
  Error(ErrorKind kind, const std::string& message) : std::runtime_error(oneLine(message)), m_kind(kind) {}
  ErrorKind kind() const { return m_kind; }

 private:
  ErrorKind m_kind;
};

// A stop asked for from outside, e.g. by a signal handler (both calls are
// async-signal-safe). A run stops at its next frame boundary and marks its
// summary interrupted; a TetGen child is killed and the call throws
// Error(Interrupted). clearInterrupt() is for tests and embedding programs.
void requestInterrupt() noexcept;
bool interruptRequested() noexcept;
void clearInterrupt() noexcept;

// "file:line: message" (line omitted when 0).
std::string locate(const std::string& file, std::size_t line, const std::string& message);

}  // namespace csmfrac
