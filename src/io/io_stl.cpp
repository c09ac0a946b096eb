// io_stl.cpp: the STL reader (binary and ascii), welding the triangle soup by exact position.
//
// A file is binary iff its size is exactly 84 + 50·n, where n is the uint32 at byte 80; this is
// decided before looking for "solid", since many binary headers start with that word. Otherwise a
// file that starts with "solid" and holds only text is parsed as ascii STL. STL stores every
// facet corner separately, so corners are merged into shared vertices when their three coordinates
// are exactly equal (-0.0 and 0.0 count as equal); each vertex keeps the location of the first
// corner that created it. A count that disagrees with the size is an error, unless
// ReadOptions::lenient asks to read the facets that both allow (with a warning).
#include <algorithm>
#include <array>
#include <bit>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>
#include <vector>

#include "io/readers.h"
#include "io/text.h"

namespace spheremorph::detail {
namespace {

constexpr std::size_t kHeaderBytes = 84;  ///< 80-byte header and the uint32 facet count
constexpr std::size_t kFacetBytes = 50;   ///< normal, 3 corners (float32 each), uint16 attribute

/// Facet corners before welding, with their locations.
struct Corners {
  std::vector<std::array<double, 3>> position;  ///< 3 per facet
  std::vector<std::int64_t> source;             ///< line or byte offset of each corner
  std::vector<std::int64_t> facet_source;       ///< line or byte offset of each facet
};

/// The bits of a coordinate, with -0.0 folded into 0.0.
inline std::uint64_t coordinate_bits(double v) {
  return std::bit_cast<std::uint64_t>(v == 0.0 ? 0.0 : v);
}

/// A hash of a position's bits (splitmix64 finalizer over a combination of the three words).
inline std::uint64_t position_hash(const std::array<std::uint64_t, 3>& k) {
  std::uint64_t h = k[0] * 0x9E3779B97F4A7C15ULL;
  h ^= k[1] + 0x632BE59BD9B4E019ULL + (h << 6) + (h >> 2);
  h ^= k[2] + 0x8CB92BA72F3D8DD7ULL + (h << 6) + (h >> 2);
  h ^= h >> 30;
  h *= 0xBF58476D1CE4E5B9ULL;
  h ^= h >> 27;
  h *= 0x94D049BB133111EBULL;
  h ^= h >> 31;
  return h;
}

/// Merges corners with exactly equal positions into vertices and builds the soup.
/// \throw Error(TooLarge) at the first corner that would make more than max_vertices vertices.
PolygonSoup weld(const Corners& corners, const std::string& name, SourceKind kind,
                 const ReadOptions& options) {
  PolygonSoup soup;
  soup.name = name;
  soup.source_kind = kind;
  const std::size_t n = corners.position.size();
  std::size_t capacity = 16;
  while (capacity < 2 * n) capacity *= 2;
  std::vector<std::int32_t> table(capacity, -1);  // open addressing, linear probing
  std::vector<std::array<std::uint64_t, 3>> keys;
  keys.reserve(n / 4 + 1);
  soup.positions.reserve(n / 4 + 1);
  soup.indices.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const auto& p = corners.position[i];
    const std::array<std::uint64_t, 3> key{coordinate_bits(p[0]), coordinate_bits(p[1]),
                                           coordinate_bits(p[2])};
    std::size_t slot = position_hash(key) & (capacity - 1);
    while (table[slot] >= 0 && keys[table[slot]] != key) slot = (slot + 1) & (capacity - 1);
    if (table[slot] < 0) {
      if (soup.vertex_count() >= options.max_vertices) {
        const std::int64_t at = corners.source[i];
        throw Error(ErrorCode::TooLarge,
                    "more than " + std::to_string(options.max_vertices) +
                        " distinct vertices after welding (the configured limit), at facet " +
                        std::to_string(i / 3),
                    kind == SourceKind::Line ? Location{name, at, -1} : Location{name, -1, at});
      }
      table[slot] = static_cast<std::int32_t>(soup.positions.size());
      keys.push_back(key);
      soup.positions.push_back(p);
      soup.vertex_source.push_back(corners.source[i]);
    }
    soup.indices[i] = table[slot];
  }
  const std::size_t faces = n / 3;
  soup.offsets.resize(faces + 1);
  for (std::size_t f = 0; f <= faces; ++f) soup.offsets[f] = static_cast<std::int64_t>(3 * f);
  soup.face_source = corners.facet_source;
  soup.warnings.push_back("welded " + std::to_string(n) + " STL corners into " +
                          std::to_string(soup.positions.size()) + " vertices");
  return soup;
}

/// Checks a facet count against ReadOptions (max_faces; max_corners for 3 corners a facet)
/// before anything is allocated for them.
void check_facet_count(std::uint64_t facets, const ReadOptions& options, Location where) {
  if (facets > static_cast<std::uint64_t>(std::max<std::int64_t>(0, options.max_faces))) {
    throw Error(ErrorCode::TooLarge,
                std::to_string(facets) + " facets are over the limit of " +
                    std::to_string(options.max_faces) + " faces",
                std::move(where));
  }
  if (facets > 0 && options.max_face_corners < 3) {
    throw Error(ErrorCode::TooLarge,
                "STL facets have 3 corners, over the limit of " +
                    std::to_string(options.max_face_corners) + " for one polygon",
                where);
  }
  if (3 * facets > static_cast<std::uint64_t>(std::max<std::int64_t>(0, options.max_corners))) {
    throw Error(ErrorCode::TooLarge,
                std::to_string(facets) + " facets have " + std::to_string(3 * facets) +
                    " corners, over the limit of " + std::to_string(options.max_corners),
                std::move(where));
  }
}

/// Reads a little-endian float32 from possibly unaligned bytes.
inline float load_float_le(const unsigned char* p) {
  std::uint32_t u;
  std::memcpy(&u, p, 4);
  if constexpr (std::endian::native == std::endian::big) {
    u = (u >> 24) | ((u >> 8) & 0xff00U) | ((u << 8) & 0xff0000U) | (u << 24);
  }
  return std::bit_cast<float>(u);
}

/// Reads the facet count at byte 80 (the caller checked that the file has 84 bytes).
std::uint32_t facet_count(std::string_view bytes) {
  const auto* p = reinterpret_cast<const unsigned char*>(bytes.data()) + 80;
  return static_cast<std::uint32_t>(p[0]) | static_cast<std::uint32_t>(p[1]) << 8 |
         static_cast<std::uint32_t>(p[2]) << 16 | static_cast<std::uint32_t>(p[3]) << 24;
}

/// Parses the first n facets of a binary STL (the caller checked that the bytes hold them: the
/// size is exactly 84 + 50·n, or larger under ReadOptions::lenient).
PolygonSoup parse_binary(std::string_view bytes, std::uint32_t n, const std::string& name,
                         const ReadOptions& options) {
  if (n == 0) {
    throw Error(ErrorCode::Empty, "the binary STL has no facets (its count at byte 80 is 0)",
                Location{name, -1, 80});
  }
  check_facet_count(n, options, Location{name, -1, 80});
  Corners corners;
  corners.position.resize(3 * static_cast<std::size_t>(n));
  corners.source.resize(3 * static_cast<std::size_t>(n));
  corners.facet_source.resize(n);
  const auto* data = reinterpret_cast<const unsigned char*>(bytes.data());
  for (std::size_t f = 0; f < n; ++f) {
    const std::size_t base = kHeaderBytes + kFacetBytes * f;
    corners.facet_source[f] = static_cast<std::int64_t>(base);
    for (std::size_t j = 0; j < 3; ++j) {
      const std::size_t at = base + 12 + 12 * j;
      corners.position[3 * f + j] = {load_float_le(data + at), load_float_le(data + at + 4),
                                     load_float_le(data + at + 8)};
      corners.source[3 * f + j] = static_cast<std::int64_t>(at);
    }
  }
  return weld(corners, name, SourceKind::ByteOffset, options);
}

/// Parses a binary STL whose count `n` at byte 80 disagrees with its size (ReadOptions::lenient):
/// the facets that both the count and the size allow, and one warning that names both counts and
/// the bytes left unread. The caller checked that at least one facet is read.
PolygonSoup parse_lenient(std::string_view bytes, std::uint32_t n, const std::string& name,
                          const ReadOptions& options) {
  const std::uint64_t size = bytes.size();
  const std::uint64_t whole = (size - kHeaderBytes) / kFacetBytes;
  const auto read = static_cast<std::uint32_t>(std::min<std::uint64_t>(n, whole));
  const std::uint64_t end = kHeaderBytes + kFacetBytes * static_cast<std::uint64_t>(read);
  // parse_binary reads the first `read` facets only; the bytes after them stay unread.
  PolygonSoup soup = parse_binary(bytes, read, name, options);
  std::string w = "the binary STL declares " + std::to_string(n) + " facets at byte 80 but its " +
                  std::to_string(size) + " bytes hold " + std::to_string(whole);
  if (kHeaderBytes + kFacetBytes * whole < size) {
    w += " and " + std::to_string(size - kHeaderBytes - kFacetBytes * whole) + " bytes more";
  }
  w += "; read " + std::to_string(read) + " facets";
  if (end < size) w += " and ignored the bytes from byte " + std::to_string(end);
  soup.warnings.push_back(w + " (--lenient)");
  return soup;
}

/// True when `a` equals the lower-case keyword `k`, ignoring ASCII case.
bool keyword_is(std::string_view a, std::string_view k) {
  if (a.size() != k.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    char c = a[i];
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c + 32);
    if (c != k[i]) return false;
  }
  return true;
}

/// True when the text starts with the word "solid" (after white space) and holds no control
/// bytes other than white space: the signs of an ascii STL.
bool looks_ascii(std::string_view bytes) {
  std::size_t i = bytes.substr(0, 3) == "\xEF\xBB\xBF" ? 3 : 0;  // a UTF-8 byte order mark
  while (i < bytes.size() && (is_space(bytes[i]) || bytes[i] == '\n')) ++i;
  if (bytes.size() - i < 5 || !keyword_is(bytes.substr(i, 5), "solid")) return false;
  if (bytes.size() - i > 5 && !is_space(bytes[i + 5]) && bytes[i + 5] != '\n') return false;
  for (const char ch : bytes) {
    const auto c = static_cast<unsigned char>(ch);
    if ((c < 0x20 && !is_space(ch) && ch != '\n') || c == 0x7f) return false;
  }
  return true;
}

/// Tokens of an ascii STL: line ends separate them like blanks.
constexpr TokenRules kRules{.cross_lines = true};

/// Parses an ascii STL (one or more solids).
PolygonSoup parse_ascii(std::string_view bytes, const std::string& name,
                        const ReadOptions& options) {
  TextCursor c(bytes, name);
  skip_byte_order_mark(c, bytes);
  Corners corners;
  bool missing_endsolid = false;

  // Reads the next token, which must be the keyword `k`.
  auto expect = [&](std::string_view k, std::int64_t facet_line) {
    const std::string_view t = c.next_token(kRules);
    if (t.empty()) {
      c.fail(ErrorCode::Truncated, "the file ends inside the facet that starts at line " +
                                       std::to_string(facet_line) + " (expected '" +
                                       std::string(k) + "')");
    }
    if (!keyword_is(t, k)) {
      c.fail(ErrorCode::BadHeader, "expected '" + std::string(k) + "' in the facet at line " +
                                       std::to_string(facet_line) + ", found " + quote_token(t));
    }
  };
  // Reads three numbers of a 'normal' or 'vertex' item.
  auto numbers = [&](const char* what, std::int64_t facet_line) {
    std::array<double, 3> v{};
    static constexpr const char* kAxis[] = {"x", "y", "z"};
    for (int i = 0; i < 3; ++i) {
      const std::string_view t = c.next_token(kRules);
      if (t.empty()) {
        c.fail(ErrorCode::Truncated,
               "the file ends inside the facet that starts at line " + std::to_string(facet_line));
      }
      if (!parse_double(t, v[i])) {
        c.fail(ErrorCode::BadNumber, std::string("bad ") + what + " " + kAxis[i] + " value " +
                                         quote_token(t) + " in the facet at line " +
                                         std::to_string(facet_line));
      }
    }
    return v;
  };

  std::string_view tok = c.next_token(kRules);
  while (!tok.empty()) {
    if (!keyword_is(tok, "solid")) {
      c.fail(ErrorCode::BadHeader, "expected 'solid', found " + quote_token(tok));
    }
    c.next_line();  // the rest of the line is the solid's name
    while (true) {
      tok = c.next_token(kRules);
      const std::int64_t facet_line = c.line();
      if (tok.empty()) {
        missing_endsolid = true;
        break;
      }
      if (keyword_is(tok, "endsolid")) {
        c.next_line();  // the name again
        tok = c.next_token(kRules);
        break;
      }
      if (!keyword_is(tok, "facet")) {
        c.fail(ErrorCode::BadHeader, "expected 'facet' or 'endsolid', found " + quote_token(tok));
      }
      check_facet_count(corners.facet_source.size() + 1, options, Location{name, facet_line, -1});
      tok = c.next_token(kRules);
      if (keyword_is(tok, "normal")) {
        numbers("normal", facet_line);
        tok = c.next_token(kRules);
      }
      if (tok.empty()) {
        c.fail(ErrorCode::Truncated,
               "the file ends inside the facet that starts at line " + std::to_string(facet_line));
      }
      if (!keyword_is(tok, "outer")) {
        c.fail(ErrorCode::BadHeader, "expected 'outer loop' in the facet at line " +
                                         std::to_string(facet_line) + ", found " +
                                         quote_token(tok));
      }
      expect("loop", facet_line);
      int count = 0;
      while (true) {
        tok = c.next_token(kRules);
        if (!keyword_is(tok, "vertex")) break;
        const std::int64_t vertex_line = c.line();
        const auto p = numbers("vertex", facet_line);
        if (count < 3) {
          corners.position.push_back(p);
          corners.source.push_back(vertex_line);
        }
        ++count;
      }
      // The end of the file inside the vertex list is a truncation, whatever the count.
      if (tok.empty()) {
        c.fail(ErrorCode::Truncated,
               "the file ends inside the facet that starts at line " + std::to_string(facet_line));
      }
      if (count < 3) {
        throw Error(ErrorCode::FewIndices,
                    "the facet at line " + std::to_string(facet_line) + " has " +
                        std::to_string(count) + " vertices; an STL facet needs 3",
                    Location{name, facet_line, -1});
      }
      if (count > 3) {
        throw Error(ErrorCode::BadHeader,
                    "the facet at line " + std::to_string(facet_line) + " has " +
                        std::to_string(count) + " vertices; STL facets are triangles",
                    Location{name, facet_line, -1});
      }
      if (!keyword_is(tok, "endloop")) {
        c.fail(ErrorCode::BadHeader, "expected 'endloop' in the facet at line " +
                                         std::to_string(facet_line) + ", found " +
                                         quote_token(tok));
      }
      expect("endfacet", facet_line);
      corners.facet_source.push_back(facet_line);
    }
    if (missing_endsolid) break;
  }
  if (corners.facet_source.empty()) {
    throw Error(ErrorCode::Empty, "the ascii STL has no facets", Location{name, c.line(), -1});
  }
  PolygonSoup soup = weld(corners, name, SourceKind::Line, options);
  if (missing_endsolid) {
    soup.warnings.push_back("the file ends without 'endsolid' (line " + std::to_string(c.line()) +
                            ")");
  }
  return soup;
}

}  // namespace

PolygonSoup parse_stl(std::string_view bytes, const std::string& name, const ReadOptions& options) {
  const std::uint64_t size = bytes.size();
  if (size >= kHeaderBytes) {
    const std::uint32_t n = facet_count(bytes);
    if (kHeaderBytes + kFacetBytes * static_cast<std::uint64_t>(n) == size) {
      return parse_binary(bytes, n, name, options);
    }
  }
  {
    // Text in UTF-16 or UTF-32 is refused by name rather than taken for a broken binary file.
    TextCursor start(bytes, name);
    skip_byte_order_mark(start, bytes);
  }
  if (looks_ascii(bytes)) return parse_ascii(bytes, name, options);
  if (size < kHeaderBytes) {
    throw Error(ErrorCode::Truncated,
                "the file has " + std::to_string(size) +
                    " bytes: not ascii STL, and too short for a binary STL (80-byte header and "
                    "a 4-byte facet count)",
                Location{name, -1, 0});
  }
  const std::uint32_t n = facet_count(bytes);
  const std::uint64_t expected = kHeaderBytes + kFacetBytes * static_cast<std::uint64_t>(n);
  const std::uint64_t whole = (size - kHeaderBytes) / kFacetBytes;
  // --lenient reads what both the count and the size allow; with no such facet it cannot help,
  // and the error below stays.
  if (options.lenient && std::min<std::uint64_t>(n, whole) > 0) {
    return parse_lenient(bytes, n, name, options);
  }
  if (size < expected) {
    const std::uint64_t at = kHeaderBytes + kFacetBytes * whole;
    throw Error(ErrorCode::Truncated,
                "the binary STL declares " + std::to_string(n) + " facets (84 + 50*" +
                    std::to_string(n) + " = " + std::to_string(expected) +
                    " bytes) but the file has " + std::to_string(size) +
                    " bytes: the data ends inside facet " + std::to_string(whole) +
                    ", which starts at byte " + std::to_string(at),
                Location{name, -1, static_cast<std::int64_t>(at)});
  }
  throw Error(ErrorCode::BadHeader,
              "the binary STL declares " + std::to_string(n) + " facets at byte 80 (84 + 50*" +
                  std::to_string(n) + " = " + std::to_string(expected) +
                  " bytes) but the file has " + std::to_string(size) +
                  " bytes: unexpected data from byte " + std::to_string(expected),
              Location{name, -1, static_cast<std::int64_t>(expected)});
}

}  // namespace spheremorph::detail
