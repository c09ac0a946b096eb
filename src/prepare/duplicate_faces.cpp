// duplicate_faces.cpp: dropping duplicate and back-to-back faces (see duplicate_faces.h).
#include "prepare/duplicate_faces.h"

#include <algorithm>

#include "prepare/soup_edit.h"

namespace spheremorph::detail {

namespace {

// +1 when face g runs the way of face f (the same cycle from f's smallest vertex, or another order
// of the same vertices), -1 when it runs the other way.
int same_way(const PolygonSoup& s, std::int64_t f, std::int64_t g) {
  const std::int32_t* a = s.face_begin(f);
  const std::int32_t* b = s.face_begin(g);
  const std::int64_t n = s.face_size(f);
  const std::int64_t ia = std::min_element(a, a + n) - a;
  const std::int64_t ib = std::min_element(b, b + n) - b;
  bool forward = true, backward = true;
  for (std::int64_t k = 0; k < n; ++k) {
    const std::int32_t x = a[(ia + k) % n];
    forward = forward && b[(ib + k) % n] == x;
    backward = backward && b[(ib - k + n) % n] == x;
  }
  return forward || !backward ? 1 : -1;
}

}  // namespace

DuplicateCounts remove_duplicate_faces(PolygonSoup& s) {
  DuplicateCounts counts;
  const std::int64_t nf = s.face_count();
  std::vector<std::int32_t> sorted = s.indices;  // each face's vertices in increasing order
  for (std::int64_t f = 0; f < nf; ++f) {
    std::sort(sorted.begin() + s.offsets[f], sorted.begin() + s.offsets[f + 1]);
  }
  std::vector<std::int64_t> order(static_cast<std::size_t>(nf));
  for (std::int64_t f = 0; f < nf; ++f) order[f] = f;
  const auto key_less = [&](std::int64_t f, std::int64_t g) {
    const auto fb = sorted.begin() + s.offsets[f], fe = sorted.begin() + s.offsets[f + 1];
    const auto gb = sorted.begin() + s.offsets[g], ge = sorted.begin() + s.offsets[g + 1];
    if (fe - fb != ge - gb) return fe - fb < ge - gb;
    return std::lexicographical_compare(fb, fe, gb, ge);
  };
  std::sort(order.begin(), order.end(), [&](std::int64_t f, std::int64_t g) {
    return key_less(f, g) || (!key_less(g, f) && f < g);
  });
  std::vector<std::uint8_t> keep(static_cast<std::size_t>(nf), 1);
  std::vector<std::int64_t> ways[2];
  for (std::size_t i = 0; i < order.size();) {
    std::size_t j = i + 1;
    while (j < order.size() && !key_less(order[i], order[j])) ++j;
    if (j - i > 1) {
      ways[0].clear();
      ways[1].clear();
      for (std::size_t k = i; k < j; ++k) {
        ways[same_way(s, order[i], order[k]) > 0 ? 0 : 1].push_back(order[k]);
      }
      const std::size_t pairs = std::min(ways[0].size(), ways[1].size());
      const int more = ways[0].size() > ways[1].size() ? 0 : 1;
      for (int w = 0; w < 2; ++w) {
        for (std::size_t k = 0; k < ways[w].size(); ++k) {
          // ways[more][0], the first face of the majority way, stays when the ways differ.
          if (w == more && k == 0 && ways[0].size() != ways[1].size()) continue;
          keep[ways[w][k]] = 0;
        }
      }
      counts.back_to_back += static_cast<std::int64_t>(2 * pairs);
      if (ways[0].size() != ways[1].size()) {
        counts.copies += static_cast<std::int64_t>(ways[more].size() - pairs - 1);
      }
    }
    i = j;
  }
  if (counts.copies + counts.back_to_back == 0) return counts;
  FaceCompaction out{s};
  std::int64_t e = 0;
  for (std::int64_t f = 0; f < nf; ++f) {
    const std::int64_t b = e;
    e = s.offsets[f + 1];
    if (keep[f]) {
      out.emit(f, s.indices.begin() + b, s.indices.begin() + e);
    } else if (counts.first_dropped.size() < 10) {
      counts.first_dropped.push_back(s.original_face(f));
    }
  }
  out.finish();
  return counts;
}

}  // namespace spheremorph::detail
