// io_obj.cpp: the Wavefront OBJ reader (positions and polygon faces; other records are counted
// and ignored with one warning per keyword, vertex colours with one warning).
//
// The reader is a single pass over the buffer with a TextCursor: no per-line allocation, every
// number parsed with a range check, every index resolved against the vertex count at its line.
#include <algorithm>
#include <array>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "io/readers.h"
#include "io/text.h"

namespace spheremorph::detail {
namespace {

/// The largest index magnitude a face may use (indices are stored as int32).
constexpr std::int64_t kMaxIndex = std::numeric_limits<std::int32_t>::max();

/// How many distinct ignored keywords get their own warning; the rest are summed in one line.
constexpr std::size_t kMaxIgnoredKinds = 16;

/// Tokens of a keyword: '#' starts a comment, even when it touches the token.
constexpr TokenRules kKeyRules{.hash_comments = true};
/// Tokens of a 'v' or 'f' record, which a trailing backslash continues on the next line.
constexpr TokenRules kRecordRules{.hash_comments = true, .continuation = true};

/// Counts the lines that start with "v " and "f " (a cheap guess for reserving).
void count_records(std::string_view text, std::int64_t& vertices, std::int64_t& faces) {
  vertices = 0;
  faces = 0;
  const char* p = text.data();
  const char* const end = text.data() + text.size();
  while (p < end) {
    if (end - p >= 2 && (p[1] == ' ' || p[1] == '\t')) {
      if (p[0] == 'v') ++vertices;
      if (p[0] == 'f') ++faces;
    }
    const void* nl = std::memchr(p, '\n', static_cast<std::size_t>(end - p));
    if (nl == nullptr) break;
    p = static_cast<const char*>(nl) + 1;
  }
}

/// What an ignored keyword holds, for the warning ("" when unknown).
const char* keyword_meaning(std::string_view key) {
  if (key == "vt") return "texture coordinates";
  if (key == "vn") return "normals";
  if (key == "vp") return "parameter-space vertices";
  if (key == "l") return "polylines";
  if (key == "p") return "points";
  if (key == "o") return "object names";
  if (key == "g") return "group names";
  if (key == "s") return "smoothing groups";
  if (key == "usemtl" || key == "mtllib") return "materials";
  return "";
}

/// Per-keyword counts of the lines the reader skipped, reported once each at the end.
class IgnoredLines {
 public:
  /// Counts one line with keyword `key`.
  void note(std::string_view key) {
    key = key.substr(0, 32);
    for (auto& kind : kinds_) {
      if (kind.key == key) {
        ++kind.count;
        return;
      }
    }
    if (kinds_.size() < kMaxIgnoredKinds) {
      kinds_.push_back({std::string(key), 1});
    } else {
      ++others_;
    }
  }

  /// Lines counted for `key` so far.
  std::int64_t count(std::string_view key) const {
    for (const auto& kind : kinds_) {
      if (kind.key == key) return kind.count;
    }
    return 0;
  }

  /// Appends one warning per keyword, in order of first appearance.
  void report(std::vector<std::string>& warnings) const {
    for (const auto& kind : kinds_) {
      std::string w = "ignored " + std::to_string(kind.count) + " " + quote_token(kind.key) +
                      (kind.count == 1 ? " line" : " lines");
      const char* meaning = keyword_meaning(kind.key);
      w += *meaning ? std::string(" (") + meaning + ")" : std::string(" (unknown keyword)");
      warnings.push_back(std::move(w));
    }
    if (others_ > 0) {
      warnings.push_back("ignored " + std::to_string(others_) +
                         " more lines with other unknown keywords");
    }
  }

 private:
  struct Kind {
    std::string key;
    std::int64_t count;
  };
  std::vector<Kind> kinds_;
  std::int64_t others_ = 0;
};

/// The reader's state over one buffer.
class ObjReader {
 public:
  ObjReader(std::string_view text, const std::string& name, const ReadOptions& options)
      : text_(text), cur_(text, name, /*cr_line_ends=*/true), options_(options) {
    soup_.name = name;
    soup_.source_kind = SourceKind::Line;
  }

  /// Reads the whole buffer into the soup, or throws the first Error.
  PolygonSoup run() {
    skip_byte_order_mark(cur_, text_);
    reserve();
    while (!cur_.at_end()) {
      const std::string_view key = cur_.next_token(kKeyRules);
      if (key == "v") {
        read_vertex();
      } else if (key == "f") {
        read_face();
      } else if (!key.empty()) {
        ignored_.note(key);
      }
      cur_.next_line();
    }
    finish();
    return std::move(soup_);
  }

 private:
  // Reserves from a cheap count of "v " and "f " lines (capped at the limits).
  void reserve() {
    std::int64_t nv = 0;
    std::int64_t nf = 0;
    count_records(text_, nv, nf);
    nv = std::clamp<std::int64_t>(nv, 0, std::max<std::int64_t>(0, options_.max_vertices));
    nf = std::clamp<std::int64_t>(nf, 0, std::max<std::int64_t>(0, options_.max_faces));
    const std::int64_t corners = std::min(3 * nf, std::max<std::int64_t>(0, options_.max_corners));
    soup_.positions.reserve(static_cast<std::size_t>(nv));
    soup_.vertex_source.reserve(static_cast<std::size_t>(nv));
    soup_.offsets.reserve(static_cast<std::size_t>(nf) + 1);
    soup_.face_source.reserve(static_cast<std::size_t>(nf));
    soup_.indices.reserve(static_cast<std::size_t>(corners));
  }

  // "v x y z [w | r g b ...]": the first three numbers; the rest of the line is ignored. One value
  // after x y z is the homogeneous weight w, ignored as it always was; two or more are colours
  // (or other per-vertex values), counted for one warning.
  void read_vertex() {
    const std::int64_t line = cur_.line();
    std::array<double, 3> p;
    static constexpr const char* kAxis[] = {"x", "y", "z"};
    for (int k = 0; k < 3; ++k) {
      const std::string_view tok = cur_.next_token(kRecordRules);
      if (tok.empty()) {
        cur_.fail(ErrorCode::BadNumber,
                  std::string("missing ") + kAxis[k] + " coordinate: a 'v' line needs 3 numbers");
      }
      if (!parse_double(tok, p[k])) {
        cur_.fail(ErrorCode::BadNumber, std::string("bad ") + kAxis[k] + " coordinate " +
                                            quote_token(tok) + ": not a number, or out of range");
      }
    }
    if (soup_.vertex_count() >= options_.max_vertices) {
      cur_.fail(ErrorCode::TooLarge, "more than " + std::to_string(options_.max_vertices) +
                                         " vertices (the configured limit)");
    }
    soup_.positions.push_back(p);
    soup_.vertex_source.push_back(line);
    // A continued 'v' line may still hold values on later lines: skip to its logical end.
    std::int64_t extra = 0;
    while (!cur_.next_token(kRecordRules).empty()) ++extra;
    if (extra >= 2 && coloured_vertices_++ == 0) first_coloured_line_ = line;
  }

  // "f a a/b a//c a/b/c ...": the vertex index of each corner, 1-based or negative (relative).
  // The texture and normal parts must be empty or integers; their values are not checked, since
  // 'vt' and 'vn' lines are ignored.
  void read_face() {
    const std::int64_t line = cur_.line();
    const std::int64_t nv = soup_.vertex_count();
    if (soup_.face_count() >= options_.max_faces) {
      cur_.fail(ErrorCode::TooLarge, "more than " + std::to_string(options_.max_faces) +
                                         " faces (the configured limit)");
    }
    const std::size_t first = soup_.indices.size();
    for (;;) {
      const std::string_view tok = cur_.next_token(kRecordRules);
      if (tok.empty()) break;
      const std::int64_t v = corner_vertex(tok, nv);
      const auto n = static_cast<std::int64_t>(soup_.indices.size() - first);
      if (n >= options_.max_face_corners) {
        cur_.fail(ErrorCode::TooLarge, "a face with more than " +
                                           std::to_string(options_.max_face_corners) +
                                           " corners (the configured limit for one polygon)");
      }
      if (static_cast<std::int64_t>(soup_.indices.size()) >= options_.max_corners) {
        cur_.fail(ErrorCode::TooLarge, "more than " + std::to_string(options_.max_corners) +
                                           " face corners in all (the configured limit)");
      }
      soup_.indices.push_back(static_cast<std::int32_t>(v));
    }
    const std::size_t n = soup_.indices.size() - first;
    if (n < 3) {
      cur_.fail(ErrorCode::FewIndices,
                "a face needs at least 3 corners; this one has " + std::to_string(n));
    }
    soup_.offsets.push_back(static_cast<std::int64_t>(soup_.indices.size()));
    soup_.face_source.push_back(line);
  }

  // The 0-based vertex of one face corner "a", "a/b", "a//c" or "a/b/c", with `nv` vertices
  // defined so far.
  std::int64_t corner_vertex(std::string_view tok, std::int64_t nv) const {
    const std::size_t slash = tok.find('/');
    const std::string_view digits = tok.substr(0, slash);
    std::int64_t idx = 0;
    bool overflow = false;
    if (!parse_int64(digits, idx, overflow)) {
      if (overflow) {
        cur_.fail(ErrorCode::IndexOverflow,
                  "index " + quote_token(digits) + " does not fit in a 64-bit integer");
      }
      bad_corner(tok);
    }
    if (slash != std::string_view::npos) {
      // At most two more parts, each empty or an integer (an overflowing one is still ignored).
      std::string_view rest = tok.substr(slash + 1);
      for (int part = 0; part < 2; ++part) {
        const std::size_t next = rest.find('/');
        const std::string_view value = rest.substr(0, next);
        std::int64_t ignored = 0;
        if (!value.empty() && !parse_int64(value, ignored, overflow) && !overflow) {
          bad_corner(tok);
        }
        if (next == std::string_view::npos) break;
        if (part == 1) bad_corner(tok);  // a fourth part
        rest = rest.substr(next + 1);
      }
    }
    if (idx == 0) {
      cur_.fail(ErrorCode::BadIndex, "index 0 is not allowed; OBJ indices start at 1");
    }
    if (idx > kMaxIndex || idx < -kMaxIndex) {
      cur_.fail(ErrorCode::IndexOverflow, "index " + std::to_string(idx) +
                                              " is over the limit of " + std::to_string(kMaxIndex));
    }
    if (idx > 0) {
      if (idx > nv) {
        cur_.fail(ErrorCode::BadIndex,
                  "index " + std::to_string(idx) + " is out of range: " + std::to_string(nv) +
                      " vertices are defined before this line (forward references are not "
                      "allowed)");
      }
      return idx - 1;
    }
    if (-idx > nv) {
      cur_.fail(ErrorCode::BadIndex, "relative index " + std::to_string(idx) +
                                         " points before the first vertex: " + std::to_string(nv) +
                                         " vertices are defined before this line");
    }
    return nv + idx;
  }

  [[noreturn]] void bad_corner(std::string_view tok) const {
    cur_.fail(ErrorCode::BadNumber, "bad face corner " + quote_token(tok) +
                                        " (expected a, a/b, a//c or a/b/c with integers)");
  }

  // Rejects a file without vertices or faces, and reports the ignored lines.
  void finish() {
    const Location where{soup_.name, -1, -1};
    if (soup_.vertex_count() == 0) {
      throw Error(ErrorCode::Empty, "no vertices: the file has no 'v' lines", where);
    }
    if (soup_.face_count() == 0) {
      std::string hint;
      const std::int64_t lines = ignored_.count("l");
      const std::int64_t points = ignored_.count("p");
      if (lines > 0) hint += "; it has " + std::to_string(lines) + " 'l' lines (polylines)";
      if (points > 0) hint += "; it has " + std::to_string(points) + " 'p' lines (points)";
      throw Error(ErrorCode::Empty,
                  "no faces: the file has " + std::to_string(soup_.vertex_count()) +
                      " vertices but no 'f' lines" + hint,
                  where);
    }
    ignored_.report(soup_.warnings);
    if (coloured_vertices_ > 0) {
      soup_.warnings.push_back("ignored the colours (values after x y z) of " +
                               std::to_string(coloured_vertices_) + " 'v' " +
                               (coloured_vertices_ == 1 ? "line" : "lines") +
                               ", the first at line " + std::to_string(first_coloured_line_));
    }
  }

  std::string_view text_;
  TextCursor cur_;
  const ReadOptions& options_;
  PolygonSoup soup_;
  IgnoredLines ignored_;
  std::int64_t coloured_vertices_ = 0;  ///< 'v' lines with two or more values after x y z
  std::int64_t first_coloured_line_ = 0;
};

}  // namespace

PolygonSoup parse_obj(std::string_view bytes, const std::string& name, const ReadOptions& options) {
  return ObjReader(bytes, name, options).run();
}

}  // namespace spheremorph::detail
