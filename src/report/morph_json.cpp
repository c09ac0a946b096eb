// morph_json.cpp: the library's part of the morph report (`spheremorph morph --report`): both
// sphere maps, the overlay's counts and seconds, predicted against actual merged size, and every
// invariant check (docs/morph.md lists the keys).
#include "spheremorph/report/morph_json.h"

#include <string>

#include "spheremorph/report/features_json.h"
#include "spheremorph/report/sphere_map_json.h"

namespace spheremorph {
namespace {

using json = Json;

json size_json(const OverlaySize& s) {
  return json{{"crossings", s.crossings}, {"vertices", s.vertices}, {"faces", s.faces}};
}

/// actual / predicted, null when nothing was predicted (an empty input).
json ratio(std::int64_t actual, std::int64_t predicted) {
  return predicted > 0 ? json_number(static_cast<double>(actual) / static_cast<double>(predicted))
                       : json(nullptr);
}

json overlay_json(const OverlayStats& s, const OverlayOptions& options) {
  json j;
  j["max_faces"] = options.max_faces > 0 ? json(options.max_faces) : json(nullptr);
  j["predicted"] = size_json(s.predicted);
  j["actual"] = size_json(s.actual);
  j["crossings_over_predicted"] = ratio(s.actual.crossings, s.predicted.crossings);
  j["faces_over_predicted"] = ratio(s.actual.faces, s.predicted.faces);
  j["coincident_vertices"] = s.coincident_vertices;
  j["b_on_a_edges"] = s.b_on_a_edges;
  j["a_on_b_edges"] = s.a_on_b_edges;
  j["overlapping_pieces"] = s.overlapping_pieces;
  j["cells"] = s.cells;
  j["max_cell_corners"] = s.max_cell_corners;
  j["sliver_faces"] = s.sliver_faces;
  j["sliver_share"] =
      s.actual.faces > 0
          ? json_number(static_cast<double>(s.sliver_faces) / static_cast<double>(s.actual.faces))
          : json(nullptr);
  j["seconds"] = json{{"walk_a", json_number(s.seconds_walk_a)},
                      {"walk_b", json_number(s.seconds_walk_b)},
                      {"cells", json_number(s.seconds_cells)},
                      {"attributes", json_number(s.seconds_attributes)}};
  return j;
}

/// The merged mesh's own counts, with how many vertices came from where.
json merged_json(const MergedMesh& m) {
  std::int64_t by_origin[4] = {0, 0, 0, 0};
  for (const MergedOrigin o : m.origin) {
    const int i = static_cast<int>(o);
    if (i >= 0 && i < 4) ++by_origin[i];
  }
  json origins;
  for (const MergedOrigin o : {MergedOrigin::VertexA, MergedOrigin::VertexB, MergedOrigin::VertexAB,
                               MergedOrigin::Crossing}) {
    origins[merged_origin_name(o)] = by_origin[static_cast<int>(o)];
  }
  return json{{"vertices", m.vertex_count()}, {"faces", m.face_count()}, {"origins", origins}};
}

json invariants_json(const MergedInvariants& v) {
  json j;
  j["ok"] = v.ok;
  j["failure"] = v.failure.empty() ? json(nullptr) : json(v.failure);
  j["closed"] = v.closed;
  j["manifold"] = v.manifold;
  j["oriented"] = v.oriented;
  j["connected"] = v.connected;
  j["euler"] = v.euler;
  j["genus0"] = v.genus0;
  j["bary_min_a"] = json_number(v.bary_min_a);
  j["bary_min_b"] = json_number(v.bary_min_b);
  j["bary_sum_error"] = json_number(v.bary_sum_error);
  j["surface_distance_a"] = json_number(v.surface_distance_a);
  j["surface_distance_b"] = json_number(v.surface_distance_b);
  j["sphere_area_sum_over_4pi"] = json_number(v.sphere_area_sum_over_4pi);
  j["negative_sphere_faces"] = v.negative_sphere_faces;
  j["inexact_input_vertices"] = v.inexact_input_vertices;
  return j;
}

}  // namespace

Json morph_json(const MorphResult& result, const MorphOptions& options) {
  json j;
  j["features"] = feature_mode_name(options.features);
  j["map_a"] = sphere_map_json(result.map_a, options.map);
  j["map_b"] = sphere_map_json(result.map_b, options.map);
  const bool feature_stage =
      options.features != FeatureMode::Off || !options.feature_map.landmarks.empty();
  j["feature_stage"] = feature_stage ? feature_map_json(result.features) : json(nullptr);
  if (feature_stage && options.features == FeatureMode::Auto) {
    // What the refinement was allowed (the mismatch says how many remaps it ran): the limit that
    // applied (the option, or what its 0 chose; 0 when there was no refinement).
    j["feature_stage"]["refine_rounds"] = result.features.refine_rounds;
    j["feature_stage"]["refine_weight"] = json_number(options.feature_map.refine_weight);
  }
  j["overlay"] = overlay_json(result.overlay.stats, options.overlay);
  j["merged"] = merged_json(result.overlay.merged);
  j["invariants"] = invariants_json(result.invariants);
  j["seconds"] = json{{"map_a", json_number(result.seconds.map_a)},
                      {"map_b", json_number(result.seconds.map_b)},
                      {"features", json_number(result.seconds.features)},
                      {"overlay", json_number(result.seconds.overlay)},
                      {"check", json_number(result.seconds.check)}};
  return j;
}

}  // namespace spheremorph
