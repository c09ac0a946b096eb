#include "timeout.h"

#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <mutex>
#include <thread>

#include "exit_codes.h"
#include "log.h"
#include "numbers.h"
#include "stages.h"

namespace spheremorph::cli {
namespace {

struct Watchdog {
  std::mutex mutex;
  std::condition_variable wake;
  bool committed = false;  ///< the command writes its outputs: the timeout no longer fires
};

/// The run's watchdog, or null without --timeout. Never freed: the watchdog thread may still
/// wait on it while the process exits.
Watchdog* watchdog = nullptr;

}  // namespace

void start_timeout(double seconds, const std::string& command) {
  if (watchdog != nullptr) return;
  watchdog = new Watchdog;
  const auto deadline = std::chrono::steady_clock::now() +
                        std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                            std::chrono::duration<double>(seconds));
  std::thread([w = watchdog, deadline, seconds, command] {
    std::unique_lock<std::mutex> lock(w->mutex);
    if (w->wake.wait_until(lock, deadline, [w] { return w->committed; })) return;
    // Still holding the mutex: commit_outputs() blocks, so no output is begun from here on.
    const StageNow now = current_stage();
    end_progress_line();
    std::fprintf(stderr,
                 "spheremorph: error: TIMEOUT: %s ran past --timeout %s s during stage %s, which "
                 "had run %s s (%s s in all); stopped, nothing written\n",
                 command.c_str(), general(seconds).c_str(), stage_text(now).c_str(),
                 fixed(now.stage_seconds, 2).c_str(), fixed(now.total_seconds, 2).c_str());
    std::fflush(stderr);
    // No destructors and no atexit handlers: other threads are still computing, and nothing of
    // theirs needs saving (no output was begun).
    std::_Exit(kTimeout);
  }).detach();
}

void commit_outputs() {
  if (watchdog == nullptr) return;
  const std::lock_guard<std::mutex> lock(watchdog->mutex);
  watchdog->committed = true;
  watchdog->wake.notify_all();
}

TimeoutHold::TimeoutHold() {
  if (watchdog != nullptr) lock_ = std::unique_lock<std::mutex>(watchdog->mutex);
}

}  // namespace spheremorph::cli
