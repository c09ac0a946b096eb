// landmarks.cpp: the --landmarks file (landmarks.h).
#include "landmarks.h"

#include <charconv>
#include <set>
#include <sstream>

#include "spheremorph/core/errors.h"
#include "spheremorph/io/io.h"

namespace spheremorph::cli {
namespace {

/// The next white-space separated token of `s` from `pos`, or "" at the end.
std::string_view token(std::string_view s, std::size_t& pos) {
  while (pos < s.size() && (s[pos] == ' ' || s[pos] == '\t' || s[pos] == '\r')) ++pos;
  const std::size_t start = pos;
  while (pos < s.size() && s[pos] != ' ' && s[pos] != '\t' && s[pos] != '\r') ++pos;
  return s.substr(start, pos - start);
}

bool parse_id(std::string_view t, std::int64_t& v) {
  const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
  return ec == std::errc() && end == t.data() + t.size() && v >= 0;
}

}  // namespace

bool read_landmarks(const std::string& path, const Log& log, std::vector<LandmarkLine>& out) {
  std::string text;
  try {
    text = read_file(path, std::uint64_t{1} << 26);
  } catch (const Error& e) {
    log.error(std::string("--landmarks: ") + e.what());
    return false;
  }
  std::set<std::int64_t> seen_a, seen_b;
  std::int64_t line = 0;
  std::size_t start = 0;
  while (start <= text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    ++line;
    std::string_view s(text.data() + start, end - start);
    if (const std::size_t hash = s.find('#'); hash != std::string_view::npos) s = s.substr(0, hash);
    std::size_t pos = 0;
    const std::string_view ta = token(s, pos), tb = token(s, pos), extra = token(s, pos);
    const std::string where = path + ":" + std::to_string(line) + ": ";
    if (!ta.empty()) {
      LandmarkLine l;
      l.line = line;
      if (tb.empty() || !extra.empty() || !parse_id(ta, l.a) || !parse_id(tb, l.b)) {
        log.error(where +
                  "expected two vertex ids 'iA iB' (0-based, non-negative integers), got '" +
                  std::string(s) + "'");
        return false;
      }
      if (!seen_a.insert(l.a).second) {
        log.error(where + "vertex " + std::to_string(l.a) + " of A has a landmark already");
        return false;
      }
      if (!seen_b.insert(l.b).second) {
        log.error(where + "vertex " + std::to_string(l.b) + " of B has a landmark already");
        return false;
      }
      out.push_back(l);
    }
    if (end == text.size()) break;
    start = end + 1;
  }
  return true;
}

bool landmark_pairs(const std::string& path, const std::vector<LandmarkLine>& lines,
                    const PolygonSoup& prepared_a, const PolygonSoup& prepared_b,
                    std::int64_t file_vertices_a, std::int64_t file_vertices_b, const Log& log,
                    std::vector<VertexPair>& out) {
  // File id -> prepared id (-1: merged away or dropped by a fix).
  auto inverse = [](const PolygonSoup& soup, std::int64_t file_count) {
    std::vector<std::int64_t> to(static_cast<std::size_t>(file_count), -1);
    for (std::int64_t v = 0; v < soup.vertex_count(); ++v) {
      const std::int64_t o = soup.original_vertex(v);
      if (o >= 0 && o < file_count) to[static_cast<std::size_t>(o)] = v;
    }
    return to;
  };
  const std::vector<std::int64_t> to_a = inverse(prepared_a, file_vertices_a),
                                  to_b = inverse(prepared_b, file_vertices_b);
  for (const LandmarkLine& l : lines) {
    const std::string where = path + ":" + std::to_string(l.line) + ": ";
    for (const auto& [id, count, to, side] : {std::tuple{l.a, file_vertices_a, &to_a, "A"},
                                              std::tuple{l.b, file_vertices_b, &to_b, "B"}}) {
      if (id >= count) {
        log.error(where + "vertex " + std::to_string(id) + " is not a vertex of " + side +
                  " (0 .. " + std::to_string(count - 1) + ")");
        return false;
      }
      if ((*to)[static_cast<std::size_t>(id)] < 0) {
        log.error(
            where + "vertex " + std::to_string(id) + " of " + side +
            " was merged into another or dropped by a lossless fix (see 'spheremorph check')");
        return false;
      }
    }
    out.push_back({static_cast<std::int32_t>(to_a[static_cast<std::size_t>(l.a)]),
                   static_cast<std::int32_t>(to_b[static_cast<std::size_t>(l.b)]), 1.0});
  }
  return true;
}

}  // namespace spheremorph::cli
