#include "stages.h"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cstdint>
#include <mutex>

#include "resources.h"

namespace spheremorph::cli {
namespace {

using Clock = std::chrono::steady_clock;

/// One stage as it ran: its name, latest note, start, and the peak memory when it began.
struct StageRecord {
  std::string name, note;
  Clock::time_point start;
  std::int64_t peak_before = -1;
};

struct StageLog {
  std::mutex mutex;
  std::vector<StageRecord> stages;  ///< in the order they began
};

StageLog& stage_log() {
  static StageLog log;
  return log;
}

double seconds_between(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

std::string json_key(const std::string& name) {
  std::string key = name;
  for (char& c : key) {
    c = c == ' ' ? '_' : static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  }
  return key;
}

}  // namespace

void enter_stage(const std::string& stage, const std::string& note) {
  StageLog& log = stage_log();
  const std::lock_guard<std::mutex> lock(log.mutex);
  if (!log.stages.empty() && log.stages.back().name == stage) {
    log.stages.back().note = note;
    return;
  }
  log.stages.push_back(StageRecord{stage, note, Clock::now(), peak_resident_bytes()});
}

StageNow current_stage() {
  StageLog& log = stage_log();
  const std::lock_guard<std::mutex> lock(log.mutex);
  StageNow now;
  if (log.stages.empty()) return now;
  const Clock::time_point t = Clock::now();
  now.stage = log.stages.back().name;
  now.note = log.stages.back().note;
  now.stage_seconds = seconds_between(log.stages.back().start, t);
  now.total_seconds = seconds_between(log.stages.front().start, t);
  return now;
}

Json stage_memory_json(const std::vector<std::string>& names) {
  StageLog& log = stage_log();
  const std::lock_guard<std::mutex> lock(log.mutex);
  const std::int64_t peak_now = peak_resident_bytes();
  Json j = Json::object();
  for (const std::string& name : names) {
    // Its spans (from each entry to the next stage's): the peak at the end of the last, and how
    // much the peak rose during them. Stages that take turns (the maps side by side) split the
    // rise between them, so the growths of all stages add up to the rise of the whole run.
    std::int64_t growth = 0, after = -1;
    for (std::size_t i = 0; i < log.stages.size(); ++i) {
      if (log.stages[i].name != name) continue;
      after = i + 1 < log.stages.size() ? log.stages[i + 1].peak_before : peak_now;
      growth += std::max<std::int64_t>(0, after - log.stages[i].peak_before);
    }
    j[json_key(name)] =
        after < 0 ? Json(nullptr) : Json{{"peak_bytes", after}, {"growth_bytes", growth}};
  }
  j["total"] = json_count(peak_now);
  return j;
}

std::string stage_text(const StageNow& now) {
  if (now.stage.empty()) return "startup";
  return "'" + now.stage + "'" + (now.note.empty() ? std::string() : " (" + now.note + ")");
}

}  // namespace spheremorph::cli
