// The sphere-map flags (--init, --objective, --max-iterations) as library options, and how a map
// names its initial map; shared by map and morph.
#pragma once

#include <string>

#include "log.h"
#include "spheremorph/sphere/sphere_map.h"

namespace spheremorph::cli {

/// Fills `options` from the flags' values; false (after logging why) for an unknown name.
inline bool parse_map_options(const std::string& init, const std::string& objective,
                              int max_iterations, const Log& log, SphereMapOptions& options) {
  const auto i = parse_sphere_init(init);
  const auto o = parse_sphere_objective(objective);
  if (!i || !o) {
    log.error(!i ? "unknown --init " + init + " (use " + kSphereInitNames.list() + ")"
                 : "unknown --objective " + objective + " (use " + kSphereObjectiveNames.list() +
                       ")");
    return false;
  }
  options.init = *i;
  options.objective = *o;
  options.optimise.max_iterations = max_iterations;
  return true;
}

/// The initial map that served: "progressive", or "tutte (auto, after progressive failed)".
inline std::string init_served(const SphereMapStats& s) {
  std::string name = sphere_init_name(s.init_used);
  if (s.init_failures.empty()) return name;
  std::string failed;
  for (const SphereInitFailure& f : s.init_failures) {
    failed += (failed.empty() ? "" : ", ") + std::string(sphere_init_name(f.init));
  }
  return name + " (auto, after " + failed + " failed)";
}

/// A note per attempt of --init auto that failed before one served ("" or "A " as `label`).
inline void note_init_failures(const std::string& label, const SphereMapStats& s, const Log& log) {
  for (const SphereInitFailure& f : s.init_failures) {
    log.info("  note: " + label + "init " + sphere_init_name(f.init) + " failed, " +
             sphere_init_name(s.init_used) + " served: " + error_code_name(f.code) + ": " +
             f.message);
  }
}

}  // namespace spheremorph::cli
