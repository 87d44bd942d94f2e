#include "progress_bar.hpp"

#include <unistd.h>

#include <cstdio>
#include <string>

namespace csmfrac::cli {

ProgressBar::ProgressBar(bool enabled)
    : m_enabled(enabled), m_tty(isatty(fileno(stderr)) != 0), m_start(std::chrono::steady_clock::now()),
      m_lastDraw(m_start) {}

ProgressBar::~ProgressBar() { finish(); }

void ProgressBar::update(int frame, int frames) {
  if (!m_enabled) return;
  auto now = std::chrono::steady_clock::now();
  double elapsed = std::chrono::duration<double>(now - m_start).count();
  double sinceDraw = std::chrono::duration<double>(now - m_lastDraw).count();
  if (elapsed < 1.0) return;
  if (frame < frames && sinceDraw < (m_tty ? 0.1 : 5.0)) return;
  m_lastDraw = now;
  double fps = frame / elapsed;
  double eta = fps > 0 ? (frames - frame) / fps : 0.0;
  const int width = 30;
  int filled = frames > 0 ? int(double(width) * frame / frames) : width;
  std::string bar(std::size_t(filled), '=');
  if (filled < width) bar += '>';
  bar.resize(std::size_t(width), ' ');
  std::fprintf(stderr, "%s[%s] frame %d/%d  %.1f fps  ETA %.1fs%s", m_tty ? "\r" : "", bar.c_str(), frame, frames,
               fps, eta, m_tty ? "   " : "\n");
  std::fflush(stderr);
  m_shown = true;
}

void ProgressBar::finish() {
  if (m_shown && m_tty) std::fputc('\n', stderr);
  m_shown = false;
}

}  // namespace csmfrac::cli
