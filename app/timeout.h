// --timeout SECONDS: a watchdog thread that ends a run which takes too long, having written
// nothing (docs/limits.md says why a watchdog and not a cancellation flag).
#pragma once

#include <mutex>
#include <string>

namespace spheremorph::cli {

/// Starts the watchdog of this run of `command`. When `seconds` pass before the command begins
/// to write its outputs (commit_outputs), it prints a TIMEOUT error naming the stage that was
/// running (stages.h) and how long it and the command had run, and ends the process with exit
/// kTimeout: no output has been written then, so none is left. Call once, before the work.
void start_timeout(double seconds, const std::string& command);

/// Says that the command now writes its outputs (or is done): from here the run finishes on its
/// own, whatever the timeout. When the watchdog is ending the process at this moment, this never
/// returns, so no output is begun. Call it before the first file is written, and again freely;
/// without a timeout it does nothing. Thread-safe.
void commit_outputs();

/// Holds the watchdog off for its lifetime: a timeout that falls due meanwhile ends the run
/// only once the hold is released. For the short steps that create and remove a file of their
/// own before any output (the probes of check_output_file), so that none is left behind.
/// Without a timeout it does nothing. Never call commit_outputs while holding one.
class TimeoutHold {
 public:
  TimeoutHold();
  TimeoutHold(const TimeoutHold&) = delete;
  TimeoutHold& operator=(const TimeoutHold&) = delete;

 private:
  std::unique_lock<std::mutex> lock_;
};

}  // namespace spheremorph::cli
