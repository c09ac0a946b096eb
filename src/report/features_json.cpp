// features_json.cpp: the feature report (features_json.h).
#include "spheremorph/report/features_json.h"

#include <cmath>
#include <numbers>

namespace spheremorph {
namespace {

Json number(double x) { return std::isfinite(x) ? Json(x) : Json(nullptr); }

Json point3(const Eigen::Vector3d& p) {
  return Json::array({number(p.x()), number(p.y()), number(p.z())});
}

}  // namespace

Json features_json(const Features& f, const FeatureOptions& options, std::int64_t faces) {
  Json r;
  const Eigen::VectorXd& I = f.concavity.intensity;
  r["vertices"] = I.size();
  r["faces"] = faces;
  r["area"] = number(f.area);
  r["options"] = Json{{"concavity_threshold", number(options.concavity_threshold)},
                      {"crease_angle_deg", number(options.crease_angle_deg)},
                      {"min_region_share", number(options.min_region_share)},
                      {"reduce_length", number(options.reduce_length)},
                      {"extremum_radius", number(options.extremum_radius)},
                      {"max_points_per_region", options.max_points_per_region}};
  r["hull"] = Json{{"vertices", f.concavity.hull_vertices}, {"facets", f.concavity.hull_facets}};
  const double max_i = I.size() > 0 ? I.maxCoeff() : 0.0;
  r["concavity"] = Json{{"max", number(max_i)},
                        {"mean", number(I.size() > 0 ? I.mean() : 0.0)},
                        {"max_over_root_area", number(max_i / std::sqrt(f.area))}};
  Json regions = Json::array();
  for (std::size_t i = 0; i < f.regions.size(); ++i) {
    const FeatureRegion& g = f.regions[i];
    regions.push_back(Json{{"id", i},
                           {"vertices", g.vertex_count},
                           {"area_share", number(g.area_share)},
                           {"centroid", point3(g.centroid)},
                           {"centroid_vertex", g.centroid_vertex},
                           {"concave", g.concave},
                           {"max_intensity", number(g.max_intensity)},
                           {"degree", g.degree}});
  }
  r["regions"] = std::move(regions);
  Json edges = Json::array();
  std::int64_t kept = 0;
  for (const RegionEdge& e : f.edges) {
    edges.push_back(
        Json{{"a", e.a}, {"b", e.b}, {"geodesic", number(e.geodesic)}, {"kept", e.kept}});
    kept += e.kept ? 1 : 0;
  }
  r["graph"] = Json{{"edges", std::move(edges)}, {"kept", kept}};
  Json points = Json::array();
  for (const FeaturePoint& p : f.points) {
    points.push_back(Json{{"vertex", p.vertex},
                          {"region", p.region},
                          {"kind", p.maximum ? "concave" : "convex"},
                          {"intensity", number(p.intensity)}});
  }
  r["points"] = std::move(points);
  r["seconds"] = Json{{"hull", number(f.concavity.seconds_hull)},
                      {"concavity", number(f.concavity.seconds_distance)},
                      {"regions", number(f.seconds_regions)},
                      {"graph", number(f.seconds_graph)},
                      {"points", number(f.seconds_points)}};
  return r;
}

namespace {

Json matrix3(const Eigen::Matrix3d& m) {
  Json rows = Json::array();
  for (int i = 0; i < 3; ++i) rows.push_back(point3(m.row(i).transpose()));
  return rows;
}

double degrees(double radians) { return radians * 180 / std::numbers::pi; }

}  // namespace

Json feature_map_json(const FeatureMapResult& r) {
  Json j;
  const Correspondence& c = r.correspondence;
  j["regions_a"] = r.a.regions.size();
  j["regions_b"] = r.b.regions.size();
  j["points_a"] = r.a.points.size();
  j["points_b"] = r.b.points.size();
  j["top_a"] = c.top_a;
  j["top_b"] = c.top_b;
  j["similarity"] = Json{{"scale", number(c.b_to_a.scale)},
                         {"rotation", matrix3(c.b_to_a.rotation)},
                         {"translation", point3(c.b_to_a.translation)}};
  j["refined_similarity"] = Json{{"scale", number(r.refined_b_to_a.scale)},
                                 {"rotation", matrix3(r.refined_b_to_a.rotation)},
                                 {"translation", point3(r.refined_b_to_a.translation)}};
  j["alignment"] = Json{{"residual", number(c.residual)},
                        {"score", number(c.score)},
                        {"candidates", c.candidates},
                        {"by_moments", c.by_moments}};
  Json regions = Json::array();
  for (const RegionPair& p : c.regions) {
    regions.push_back(Json{{"a", p.a}, {"b", p.b}, {"cost", number(p.cost)}, {"top", p.top}});
  }
  j["region_pairs"] = std::move(regions);
  Json pairs = Json::array();
  double worst = 0;
  for (std::size_t k = 0; k < r.pairs.size(); ++k) {
    const double before = k < r.remap.angle_rotated.size() ? r.remap.angle_rotated[k] : NAN;
    const double after = k < r.remap.angle_final.size() ? r.remap.angle_final[k] : NAN;
    if (std::isfinite(after)) worst = std::max(worst, after);
    pairs.push_back(Json{{"a", r.pairs[k].a},
                         {"b", r.pairs[k].b},
                         {"weight", number(r.pairs[k].weight)},
                         {"angle_rotated_deg", number(degrees(before))},
                         {"angle_final_deg", number(degrees(after))}});
  }
  j["pairs"] = std::move(pairs);
  j["fit"] = number(r.fit);
  j["refined"] = r.refined;
  j["refine_pairs"] = r.refine_pairs;
  j["posed"] = r.posed;
  j["pose_fit"] = number(r.pose_fit);
  j["pose_bent"] = r.pose_bent;
  j["pose_ambiguity"] = number(r.pose_ambiguity);
  j["pose_from_landmarks"] = r.pose_from_landmarks;
  j["pose_evaluations"] = r.pose_evaluations;
  j["spectral"] = r.spectral;
  j["spectral_pairs"] = r.spectral_pairs;
  Json shift = Json::array();
  for (const double x : r.spectral_shift) shift.push_back(number(x));
  j["spectral_shift"] = std::move(shift);
  j["polished"] = r.polished;
  Json mismatch = Json::array();
  for (const double m : r.mismatch) mismatch.push_back(number(m));
  j["mismatch"] = std::move(mismatch);
  j["remap"] = Json{{"rotation", matrix3(r.remap.rotation)},
                    {"iterations", r.remap.map.stats.iterations},
                    {"angle_max_deg", number(degrees(worst))},
                    {"coarse_to_fine", r.remap.coarse_to_fine}};
  j["seconds"] =
      Json{{"features", number(r.seconds_features)}, {"match", number(r.seconds_match)},
           {"remap", number(r.seconds_remap)},       {"refine", number(r.seconds_refine)},
           {"pose", number(r.seconds_pose)},         {"spectral", number(r.seconds_spectral)}};
  return j;
}

}  // namespace spheremorph
