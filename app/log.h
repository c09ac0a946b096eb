// How the command talks to people: one line per message on stderr, results on stdout.
#pragma once

#include <cstdio>
#include <mutex>
#include <string>

namespace spheremorph::cli {

namespace detail {
/// Guards stderr's redrawn progress line (progress.h) against the messages that end it.
inline std::mutex& terminal_mutex() {
  static std::mutex m;
  return m;
}
/// Whether a progress line is on the terminal now, the cursor at its end (guarded by the mutex).
inline bool progress_line_shown = false;
}  // namespace detail

/// Draws `line` over the progress line of the terminal on stderr (a redraw: carriage return,
/// the text, erase to the end of the line).
inline void draw_progress_line(const std::string& line) {
  const std::lock_guard<std::mutex> lock(detail::terminal_mutex());
  std::fprintf(stderr, "\r%s\x1b[K", line.c_str());
  std::fflush(stderr);
  detail::progress_line_shown = true;
}

/// Erases the progress line, if one is shown, so that the next message starts a clean line.
inline void end_progress_line() {
  const std::lock_guard<std::mutex> lock(detail::terminal_mutex());
  if (!detail::progress_line_shown) return;
  std::fputs("\r\x1b[K", stderr);
  std::fflush(stderr);
  detail::progress_line_shown = false;
}

struct Log {
  bool quiet = false;
  bool verbose = false;
  /// Notes and warnings (suppressed by --quiet).
  void info(const std::string& s) const {
    if (quiet) return;
    end_progress_line();
    std::fprintf(stderr, "%s\n", s.c_str());
  }
  /// Details shown with --verbose only.
  void detail(const std::string& s) const {
    if (!verbose || quiet) return;
    end_progress_line();
    std::fprintf(stderr, "%s\n", s.c_str());
  }
  /// Errors, always shown.
  void error(const std::string& s) const {
    end_progress_line();
    std::fprintf(stderr, "spheremorph: error: %s\n", s.c_str());
  }
};

}  // namespace spheremorph::cli
