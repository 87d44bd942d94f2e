// A one-line progress bar on stderr: frame, frames per second and ETA.
// Silent for runs shorter than a second; on a terminal it redraws in place,
// elsewhere (logs, CI) it prints a line every few seconds.
#pragma once

#include <chrono>

namespace csmfrac::cli {

class ProgressBar {
 public:
  explicit ProgressBar(bool enabled);
  ~ProgressBar();  // ends the bar's line, so an error message starts on its own
  void update(int frame, int frames);
  void finish();

 private:
  bool m_enabled;
  bool m_tty;
  bool m_shown = false;
  std::chrono::steady_clock::time_point m_start;
  std::chrono::steady_clock::time_point m_lastDraw;
};

}  // namespace csmfrac::cli
