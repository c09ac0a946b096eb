// features_json.h: the feature report as a JSON value (`spheremorph features --json`, and the
// features of each mesh in the morph report).
#pragma once

#include "spheremorph/features/feature_map.h"
#include "spheremorph/features/features.h"
#include "spheremorph/report/json.h"

namespace spheremorph {

/// The keys docs/features.md documents, in its order: `vertices`, `faces`, `area`, `options`
/// (every FeatureOptions field), `hull` {vertices, facets}, `concavity` {max, mean,
/// max_over_root_area}, `regions` [{id, vertices, area_share, centroid [x, y, z], centroid_vertex,
/// concave, max_intensity, degree}], `graph` {edges [{a, b, geodesic, kept}], kept}, `points`
/// [{vertex, region, kind ("concave" | "convex"), intensity}], `seconds` {hull, concavity, regions,
/// graph, points}. Non-finite numbers are null. Never throws.
Json features_json(const Features& features, const FeatureOptions& options, std::int64_t faces);

/// The feature stage of a morph (`feature_stage` of the morph report, docs/features.md):
/// `regions_a`, `regions_b` (counts), `points_a`, `points_b`, `top_a`, `top_b`, `similarity`
/// {scale, rotation (3 rows), translation} (from the top nodes), `refined_similarity` (the same
/// after the registration of `auto`), `alignment` {residual, score, candidates, by_moments},
/// `region_pairs` [{a, b, cost, top}], `pairs` [{a, b, weight, angle_rotated_deg,
/// angle_final_deg}] (the sparse pairs: feature points, then landmarks), `fit`, `refined`,
/// `refine_pairs`,
/// `mismatch` (before any remap, then after each remap), `remap` {rotation, iterations,
/// angle_max_deg}, `seconds` {features, match, remap, refine}. Never throws.
Json feature_map_json(const FeatureMapResult& result);

}  // namespace spheremorph
