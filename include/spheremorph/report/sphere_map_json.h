// sphere_map_json.h: the sphere-map report as a JSON value (the map part of
// `spheremorph map --report`, and `map_a` / `map_b` of the morph report).
#pragma once

#include <cstdint>

#include "spheremorph/core/errors.h"
#include "spheremorph/report/json.h"
#include "spheremorph/sphere/sphere_map.h"

namespace spheremorph {

/// The keys docs/sphere_map.md documents, in its order: counts (`vertices`, `faces`,
/// `constraints` = #V + 3 #F), `init` (as asked: `auto` or one name), `init_used` (the one that
/// served), `objective`, `max_iterations`, iterations, `converged`,
/// `seconds` {normalise, init, optimise, certify}, the certificate (`certified`,
/// `flipped_faces`, `area_sum_over_4pi`, `min_face_area_ratio`, `max_norm_error`, ...),
/// objectives, `area_error_max` (null unless the objective is area), `distortion`, `frame`
/// {centre, scale}, `init_detail`, `folded_at_start`, `init_failures` (the attempts of `auto`
/// that failed before `init_used` served: [{init, failure_code, failure, seconds}], empty when
/// none), and `failure`, `failure_code` (null for a certified map). Non-finite numbers are null.
/// \pre `options` are those map_to_sphere made `map` with.
/// Never throws.
Json sphere_map_json(const SphereMap& map, const SphereMapOptions& options);

/// The same keys for a map that could not be made (map_to_sphere threw `e`, or the mesh was not
/// usable): the counts given (a negative count is null), `init`, `objective` and
/// `max_iterations` from the options, `certified` false, `failure` the message and
/// `failure_code` its code name, and null for every figure of the map, `init_used` and
/// `init_failures` included (when every attempt of `auto` failed, `failure` lists them all).
/// Never throws.
Json sphere_map_failure_json(std::int64_t vertices, std::int64_t faces,
                             const SphereMapOptions& options, const Error& e);

}  // namespace spheremorph
