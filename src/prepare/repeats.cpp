// repeats.cpp: the lossless fix for faces that repeat an index (see repeats.h).
#include "prepare/repeats.h"

#include <algorithm>

#include "prepare/soup_edit.h"

namespace spheremorph::detail {

RepeatCounts fix_repeats(PolygonSoup& s, std::vector<std::int32_t>* carry) {
  RepeatCounts counts;
  const std::int64_t nf = s.face_count();
  std::vector<std::int64_t> ring;  // corners kept, increasing
  std::vector<std::int32_t> values, sorted;
  FaceCompaction out{s};
  std::int64_t e = 0;  // offsets[f + 1] as read, before the compaction overwrites it
  for (std::int64_t f = 0; f < nf; ++f) {
    const std::int64_t b = e;
    e = s.offsets[f + 1];
    ring.clear();
    for (std::int64_t c = b; c < e; ++c) {
      if (ring.empty() || s.indices[ring.back()] != s.indices[c]) ring.push_back(c);
    }
    while (ring.size() > 1 && s.indices[ring.back()] == s.indices[ring.front()]) ring.pop_back();
    values.clear();
    for (const std::int64_t c : ring) values.push_back(s.indices[c]);
    bool keep = values.size() >= 3;
    if (keep && values.size() <= 16) {
      for (std::size_t i = 0; i < values.size() && keep; ++i) {
        for (std::size_t j = i + 1; j < values.size() && keep; ++j) keep = values[i] != values[j];
      }
    } else if (keep) {
      sorted = values;
      std::sort(sorted.begin(), sorted.end());
      keep = std::adjacent_find(sorted.begin(), sorted.end()) == sorted.end();
    }
    if (!keep) {
      ++counts.dropped;
      continue;
    }
    if (static_cast<std::int64_t>(values.size()) != e - b) ++counts.collapsed;
    if (carry) {  // the kept corners' values move down to where their corners go
      for (std::size_t k = 0; k < ring.size(); ++k)
        (*carry)[out.out_corner + k] = (*carry)[ring[k]];
    }
    out.emit(f, values.begin(), values.end());
  }
  out.finish();
  if (carry) carry->resize(s.indices.size());
  return counts;
}

}  // namespace spheremorph::detail
