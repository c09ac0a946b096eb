// progress.h: the one progress type of the library.
#pragma once

#include <functional>
#include <string>
#include <utility>

namespace spheremorph {

/// Progress of long work: `stage` names what runs ("init", "optimise", "walk A", "map B", ...),
/// `fraction` is the part of that stage done, in [0, 1], or -1 when unknown, and `note` a short
/// detail ("" when none). Callbacks may be called from worker threads (never two at once from
/// one stage's workers, but a caller that runs stages in parallel must expect concurrent calls)
/// and must not throw. An empty function means nobody listens.
using ProgressFn =
    std::function<void(const std::string& stage, double fraction, const std::string& note)>;

/// Calls `progress` when it is set. Never throws (a callback must not throw).
inline void report_progress(const ProgressFn& progress, const std::string& stage, double fraction,
                            const std::string& note = {}) {
  if (progress) progress(stage, fraction, note);
}

/// `outer` seen from inside one of its stages: a callee's (stage, fraction, note) reaches `outer`
/// as (`outer_stage`, fraction, "stage: note"), or "stage" alone when the note is empty. Empty
/// when `outer` is.
/// \pre `outer` outlives the result (the result refers to it).
/// Never throws.
inline ProgressFn nested_progress(const ProgressFn& outer, std::string outer_stage) {
  if (!outer) return {};
  return [&outer, outer_stage = std::move(outer_stage)](const std::string& stage, double fraction,
                                                        const std::string& note) {
    outer(outer_stage, fraction, note.empty() ? stage : stage + ": " + note);
  };
}

}  // namespace spheremorph
