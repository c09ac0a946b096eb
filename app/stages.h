// The stage a command is in: what the --timeout and out-of-memory messages name, and what the
// morph report's memory figures are given per.
#pragma once

#include <string>
#include <vector>

#include "spheremorph/report/json.h"

namespace spheremorph::cli {

/// Records that the command now runs `stage` (a name as the progress lines give it: "read",
/// "map A", "optimise"), `note` its latest detail. A name other than the current one ends the
/// current stage, sampling the peak resident memory at the boundary; the same name again only
/// updates the note. Thread-safe: the library reports progress from worker threads.
void enter_stage(const std::string& stage, const std::string& note = {});

/// The stage running now.
struct StageNow {
  std::string stage, note;   ///< "" before the first stage
  double stage_seconds = 0;  ///< since the stage began
  double total_seconds = 0;  ///< since the first stage began
};
/// The stage running now. Thread-safe.
StageNow current_stage();

/// "'map A' (optimise)" (the stage quoted, its note in brackets), or "startup" before the first
/// stage: how the --timeout and out-of-memory messages name where the run was.
std::string stage_text(const StageNow& now);

/// The memory figures of the stages `names`, in that order, each keyed by its name in lower case
/// with '_' for spaces ("map A": "map_a"): {"peak_bytes": the process's peak resident memory at
/// the end of the stage (now, for the stage running), "growth_bytes": how much the stage raised
/// that peak}, or null for a stage that did not run; then "total": the peak so far, in bytes.
/// A stage entered more than once (stages that take turns: the two maps side by side) has the
/// peak at its last end and the rise of the peak during its turns, so that the growths of all
/// stages add up to the rise over the run.
Json stage_memory_json(const std::vector<std::string>& names);

}  // namespace spheremorph::cli
