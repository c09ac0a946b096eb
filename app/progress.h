// Progress on stderr for the long-running commands (map, morph, features, render): a redrawn
// line when stderr is a terminal, plain lines otherwise, nothing with --quiet.
#pragma once

#include <sys/ioctl.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <string>
#include <utility>

#include "log.h"
#include "stages.h"

namespace spheremorph::cli {

using Clock = std::chrono::steady_clock;

inline double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

/// Whether stderr is a terminal that can redraw a line (not TERM=dumb).
inline bool stderr_is_terminal() {
  const char* term = std::getenv("TERM");
  return ::isatty(STDERR_FILENO) == 1 && !(term != nullptr && std::strcmp(term, "dumb") == 0);
}

/// The width of the terminal on stderr in columns (80 when it does not say).
inline int terminal_columns() {
  winsize ws{};
  if (::ioctl(STDERR_FILENO, TIOCGWINSZ, &ws) == 0 && ws.ws_col > 0) return ws.ws_col;
  return 80;
}

/// Progress of one command run: every call names the stage for --timeout and the memory figures
/// (stages.h); what is shown waits half a second (quick runs stay silent). On a terminal, one
/// line redrawn at most ten times a second: "  morph: map A [#######      ]  42% (optimise),
/// 1.5 s", cut to the terminal's width, erased when a stage completes or a message follows.
/// Elsewhere (a file, a pipe), plain lines at most one every half second. The library may call
/// from worker threads, so a call that finds another one printing is dropped rather than waited
/// for.
class ProgressPrinter {
 public:
  ProgressPrinter(bool enabled, std::string command)
      : enabled_(enabled),
        terminal_(enabled && stderr_is_terminal()),
        command_(std::move(command)),
        start_(Clock::now()) {}
  ~ProgressPrinter() {
    if (terminal_) end_progress_line();
  }
  ProgressPrinter(const ProgressPrinter&) = delete;
  ProgressPrinter& operator=(const ProgressPrinter&) = delete;

  void operator()(const std::string& stage, double fraction, const std::string& note) {
    enter_stage(stage, note);
    if (!enabled_) return;
    std::unique_lock<std::mutex> lock(mutex_, std::try_to_lock);
    if (!lock.owns_lock()) return;
    const Clock::time_point now = Clock::now();
    if (terminal_ && fraction >= 1) {
      end_progress_line();  // the stage is done: its bar goes, the next stage draws its own
      return;
    }
    const auto interval = terminal_ ? kRedraw : kInterval;
    if (now - start_ < kInterval || (printed_ && now - last_ < interval)) return;
    printed_ = true;
    last_ = now;
    std::string line = "  " + command_ + ": " + stage;
    if (fraction >= 0) {
      const double f = std::min(fraction, 1.0);
      if (terminal_) {
        const int filled = static_cast<int>(f * kBarWidth);
        line += " [" + std::string(filled, '#') + std::string(kBarWidth - filled, ' ') + "]";
      }
      char pct[32];
      std::snprintf(pct, sizeof pct, " %3.0f%%", 100.0 * f);
      line += pct;
    }
    char t[48];
    std::snprintf(t, sizeof t, ", %.1f s", std::chrono::duration<double>(now - start_).count());
    std::string detail = note;
    if (terminal_) {
      // A line longer than the terminal would wrap, and the redraw would leave the wrapped part:
      // the note gives way, the stage, percent and time stay.
      const std::size_t width = static_cast<std::size_t>(std::max(terminal_columns() - 1, 20));
      const std::size_t fixed_part = line.size() + std::strlen(t) + 3;  // " (" and ")"
      const std::size_t room = width > fixed_part ? width - fixed_part : 0;
      if (detail.size() > room) detail = room > 3 ? detail.substr(0, room - 3) + "..." : "";
    }
    if (!detail.empty()) line += " (" + detail + ")";
    line += t;
    if (terminal_) {
      draw_progress_line(line);
    } else {
      std::fprintf(stderr, "%s\n", line.c_str());
    }
  }

 private:
  static constexpr std::chrono::milliseconds kInterval{500};
  static constexpr std::chrono::milliseconds kRedraw{100};
  static constexpr int kBarWidth = 20;
  bool enabled_, terminal_;
  std::string command_;
  Clock::time_point start_, last_;
  bool printed_ = false;
  std::mutex mutex_;
};

}  // namespace spheremorph::cli
