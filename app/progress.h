// Progress lines on stderr for the long-running commands (map, morph).
#pragma once

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <mutex>
#include <string>
#include <utility>

namespace spheremorph::cli {

using Clock = std::chrono::steady_clock;

inline double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

/// Progress lines on stderr ("  <command>: <stage> 42% (note), 1.5 s"): none in the first half
/// second (quick runs stay silent), then at most one every half second. The library may call
/// from worker threads, so a call that finds another one printing is dropped rather than waited
/// for.
class ProgressPrinter {
 public:
  ProgressPrinter(bool enabled, std::string command)
      : enabled_(enabled), command_(std::move(command)), start_(Clock::now()) {}

  void operator()(const std::string& stage, double fraction, const std::string& note) {
    if (!enabled_) return;
    std::unique_lock<std::mutex> lock(mutex_, std::try_to_lock);
    if (!lock.owns_lock()) return;
    const Clock::time_point now = Clock::now();
    if (now - start_ < kInterval || (printed_ && now - last_ < kInterval)) return;
    printed_ = true;
    last_ = now;
    std::string line = "  " + command_ + ": " + stage;
    if (fraction >= 0) {
      char pct[32];
      std::snprintf(pct, sizeof pct, " %3.0f%%", 100.0 * std::min(fraction, 1.0));
      line += pct;
    }
    if (!note.empty()) line += " (" + note + ")";
    char t[48];
    std::snprintf(t, sizeof t, ", %.1f s", std::chrono::duration<double>(now - start_).count());
    line += t;
    std::fprintf(stderr, "%s\n", line.c_str());
  }

 private:
  static constexpr std::chrono::milliseconds kInterval{500};
  bool enabled_;
  std::string command_;
  Clock::time_point start_, last_;
  bool printed_ = false;
  std::mutex mutex_;
};

}  // namespace spheremorph::cli
