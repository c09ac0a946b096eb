// The sphere-map flags (--init, --objective, --max-iterations) as library options, shared by
// map and morph.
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

}  // namespace spheremorph::cli
