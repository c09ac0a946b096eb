// io_ply.cpp: the PLY 1.0 reader (ascii, binary little-endian, binary big-endian).
//
// The header is parsed into a list of elements first. Every count is then checked against the
// bytes that follow the header (and against ReadOptions) before anything is allocated. Records are
// read in file order: `vertex` gives positions, `face` gives polygons, `tristrips` gives triangle
// strips, and every other element is skipped record by record (its lists included). Vertex
// properties other than x, y, z are skipped with one warning. Binary loads go
// through memcpy (no unaligned access), with a byte swap when the file's byte order is not the
// machine's, and with fast paths for the common layouts (fixed-size vertices, `list uchar int`).
#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "io/readers.h"
#include "io/text.h"

namespace spheremorph::detail {
namespace {

/// The most indices one tristrips list may have (faces have ReadOptions::max_face_corners).
constexpr std::int64_t kMaxStripListCount = 1000000;

/// The scalar types of PLY 1.0.
enum class Scalar : std::uint8_t { I8, U8, I16, U16, I32, U32, F32, F64 };

/// Bytes of one value of type `t`.
std::size_t scalar_size(Scalar t) {
  switch (t) {
    case Scalar::I8:
    case Scalar::U8:
      return 1;
    case Scalar::I16:
    case Scalar::U16:
      return 2;
    case Scalar::I32:
    case Scalar::U32:
    case Scalar::F32:
      return 4;
    case Scalar::F64:
      return 8;
  }
  return 1;
}

/// True for the integer types.
bool is_integer(Scalar t) { return t != Scalar::F32 && t != Scalar::F64; }

/// The largest value of an integer type (the largest list count an ascii file may write for it).
std::int64_t integer_max(Scalar t) {
  switch (t) {
    case Scalar::I8:
      return 0x7f;
    case Scalar::U8:
      return 0xff;
    case Scalar::I16:
      return 0x7fff;
    case Scalar::U16:
      return 0xffff;
    case Scalar::I32:
      return 0x7fffffffLL;
    case Scalar::U32:
      return 0xffffffffLL;
    default:
      return std::numeric_limits<std::int64_t>::max();
  }
}

/// The largest value of an unsigned type (used as the strip separator -1 written unsigned), or -1.
std::int64_t unsigned_max(Scalar t) {
  const bool is_unsigned = t == Scalar::U8 || t == Scalar::U16 || t == Scalar::U32;
  return is_unsigned ? integer_max(t) : -1;
}

/// Parses a PLY type name (both the classic and the sized spellings).
bool scalar_from_name(std::string_view s, Scalar& t) {
  struct Named {
    std::string_view name;
    Scalar type;
  };
  static constexpr Named kNames[] = {
      {"char", Scalar::I8},     {"int8", Scalar::I8},     {"uchar", Scalar::U8},
      {"uint8", Scalar::U8},    {"short", Scalar::I16},   {"int16", Scalar::I16},
      {"ushort", Scalar::U16},  {"uint16", Scalar::U16},  {"int", Scalar::I32},
      {"int32", Scalar::I32},   {"uint", Scalar::U32},    {"uint32", Scalar::U32},
      {"float", Scalar::F32},   {"float32", Scalar::F32}, {"double", Scalar::F64},
      {"float64", Scalar::F64},
  };
  for (const auto& n : kNames) {
    if (n.name == s) {
      t = n.type;
      return true;
    }
  }
  return false;
}

/// Loads a T from possibly unaligned bytes, reversing the bytes when `Swap`.
template <bool Swap, class T>
inline T load(const unsigned char* p) {
  T v;
  if constexpr (Swap) {
    unsigned char b[sizeof(T)];
    for (std::size_t i = 0; i < sizeof(T); ++i) b[i] = p[sizeof(T) - 1 - i];
    std::memcpy(&v, b, sizeof(T));
  } else {
    std::memcpy(&v, p, sizeof(T));
  }
  return v;
}

/// Loads a value of type `t` as a double.
template <bool Swap>
inline double load_double(const unsigned char* p, Scalar t) {
  switch (t) {
    case Scalar::I8:
      return load<Swap, std::int8_t>(p);
    case Scalar::U8:
      return load<Swap, std::uint8_t>(p);
    case Scalar::I16:
      return load<Swap, std::int16_t>(p);
    case Scalar::U16:
      return load<Swap, std::uint16_t>(p);
    case Scalar::I32:
      return load<Swap, std::int32_t>(p);
    case Scalar::U32:
      return load<Swap, std::uint32_t>(p);
    case Scalar::F32:
      return load<Swap, float>(p);
    case Scalar::F64:
      return load<Swap, double>(p);
  }
  return 0.0;
}

/// Converts a double to an integer when it is one exactly (float-typed index lists).
bool integral_value(double d, std::int64_t& out) {
  if (!(d >= -9.0e18 && d <= 9.0e18) || d != std::trunc(d)) return false;
  out = static_cast<std::int64_t>(d);
  return true;
}

/// Loads a value of type `t` as an integer; false for a float value that is not an integer.
template <bool Swap>
inline bool load_integer(const unsigned char* p, Scalar t, std::int64_t& out) {
  switch (t) {
    case Scalar::I8:
      out = load<Swap, std::int8_t>(p);
      return true;
    case Scalar::U8:
      out = load<Swap, std::uint8_t>(p);
      return true;
    case Scalar::I16:
      out = load<Swap, std::int16_t>(p);
      return true;
    case Scalar::U16:
      out = load<Swap, std::uint16_t>(p);
      return true;
    case Scalar::I32:
      out = load<Swap, std::int32_t>(p);
      return true;
    case Scalar::U32:
      out = load<Swap, std::uint32_t>(p);
      return true;
    case Scalar::F32:
      return integral_value(load<Swap, float>(p), out);
    case Scalar::F64:
      return integral_value(load<Swap, double>(p), out);
  }
  return false;
}

/// `v` (a value of integer type T) with its bytes reversed.
template <class T>
std::int64_t swapped_as(std::int64_t v) {
  const T x = static_cast<T>(v);
  unsigned char b[sizeof(T)];
  std::memcpy(b, &x, sizeof(T));
  return static_cast<std::int64_t>(load<true, T>(b));
}

/// An integer of type `t` read with the other byte order (for endianness hints).
std::int64_t byte_swapped(std::int64_t v, Scalar t) {
  switch (t) {
    case Scalar::I16:
      return swapped_as<std::int16_t>(v);
    case Scalar::U16:
      return swapped_as<std::uint16_t>(v);
    case Scalar::I32:
      return swapped_as<std::int32_t>(v);
    case Scalar::U32:
      return swapped_as<std::uint32_t>(v);
    default:
      return v;
  }
}

enum class Encoding { Ascii, BinaryLittle, BinaryBig };

/// One `property` line.
struct Property {
  std::string name;
  bool is_list = false;
  Scalar count_type = Scalar::U8;  ///< lists only
  std::string count_name;          ///< lists only: the count type as the header spells it
  Scalar type = Scalar::F32;       ///< the value type, or the item type of a list
};

/// What the reader does with the records of an element.
enum class Role { Skip, Vertex, Face, Strips };

/// One `element` line and its properties.
struct Element {
  std::string name;
  std::int64_t count = 0;
  std::int64_t line = 0;
  std::vector<Property> props;
  Role role = Role::Skip;
  int x = -1, y = -1, z = -1;  ///< property numbers of the coordinates (vertex)
  int list = -1;               ///< property number of the index list (face, tristrips)

  /// True when no property is a list, so every record has the same size.
  bool fixed_size() const {
    for (const auto& p : props) {
      if (p.is_list) return false;
    }
    return true;
  }
  /// The smallest possible binary record: lists with no items, except the index list of a face,
  /// which needs at least 3.
  std::size_t min_bytes() const {
    std::size_t n = 0;
    for (std::size_t k = 0; k < props.size(); ++k) {
      const Property& p = props[k];
      n += scalar_size(p.is_list ? p.count_type : p.type);
      if (role == Role::Face && static_cast<int>(k) == list) n += 3 * scalar_size(p.type);
    }
    return n;
  }
  /// The smallest possible ascii record: one character and a separator per value, with the 3
  /// indices of a face.
  std::size_t min_text_bytes() const { return 2 * (props.size() + (role == Role::Face ? 3 : 0)); }
};

/// The parsed header.
struct Header {
  Encoding encoding = Encoding::Ascii;
  std::int64_t format_line = 0;
  std::vector<Element> elements;
  std::size_t data_begin = 0;  ///< byte offset of the first data byte
  std::int64_t unknown_lines = 0;
  std::int64_t first_unknown_line = 0;
};

/// Throws BadHeader at a header line.
[[noreturn]] void header_error(const std::string& name, std::int64_t line, const std::string& msg) {
  throw Error(ErrorCode::BadHeader, msg, Location{name, line, -1});
}

/// Parses a property type name or throws BadHeader naming it.
Scalar header_type(std::string_view tok, const std::string& name, std::int64_t line) {
  Scalar t;
  if (tok.empty()) header_error(name, line, "a property line ends before its type");
  if (!scalar_from_name(tok, t)) {
    header_error(name, line,
                 "unknown property type " + quote_token(tok) +
                     " (known: char, uchar, short, ushort, int, uint, float, double, int8, uint8, "
                     "int16, uint16, int32, uint32, float32, float64)");
  }
  return t;
}

/// Finds a scalar property by name, or -1; a list of that name is a header error.
int find_scalar(const Element& e, std::string_view prop, const std::string& name) {
  for (std::size_t i = 0; i < e.props.size(); ++i) {
    if (e.props[i].name == prop) {
      if (e.props[i].is_list) {
        header_error(name, e.line,
                     "property " + quote_token(prop) + " of element " + quote_token(e.name) +
                         " is a list; it must be a scalar");
      }
      return static_cast<int>(i);
    }
  }
  return -1;
}

/// Finds the index list (vertex_indices or vertex_index) of a face or strip element.
int find_index_list(const Element& e, const std::string& name) {
  for (std::size_t i = 0; i < e.props.size(); ++i) {
    const auto& p = e.props[i];
    if (p.name == "vertex_indices" || p.name == "vertex_index") {
      if (!p.is_list) {
        header_error(name, e.line,
                     "property " + quote_token(p.name) + " of element " + quote_token(e.name) +
                         " is a scalar; it must be a list");
      }
      return static_cast<int>(i);
    }
  }
  header_error(name, e.line,
               "element " + quote_token(e.name) +
                   " has no list property 'vertex_indices' (or 'vertex_index')");
}

/// Reads the header lines up to and including end_header, leaving `c` at the first data line.
Header parse_header(TextCursor& c, std::string_view bytes, const std::string& name) {
  Header h;
  skip_byte_order_mark(c, bytes);
  if (c.token() != "ply" || !c.at_line_end()) {
    header_error(name, 1, "the file does not start with the PLY magic line 'ply'");
  }
  c.next_line();
  bool have_format = false;
  std::int64_t end_line = 0;
  while (true) {
    if (c.at_end()) header_error(name, c.line(), "the header has no 'end_header' line");
    const std::int64_t line = c.line();
    const std::string_view key = c.token();
    if (key == "end_header") {
      end_line = line;
      c.next_line();
      h.data_begin = c.pos();
      break;
    }
    if (key == "format") {
      if (have_format) header_error(name, line, "a second 'format' line");
      const std::string_view enc = c.token();
      if (enc == "ascii") {
        h.encoding = Encoding::Ascii;
      } else if (enc == "binary_little_endian") {
        h.encoding = Encoding::BinaryLittle;
      } else if (enc == "binary_big_endian") {
        h.encoding = Encoding::BinaryBig;
      } else {
        header_error(name, line,
                     "bad format " + quote_token(enc) +
                         " (expected ascii, binary_little_endian or binary_big_endian)");
      }
      const std::string_view version = c.token();
      double v = 0;
      if (!parse_double(version, v) || v != 1.0) {
        header_error(name, line,
                     "unsupported PLY version " + quote_token(version) + " (only 1.0 is known)");
      }
      have_format = true;
      h.format_line = line;
    } else if (key == "element") {
      Element e;
      e.line = line;
      e.name = std::string(c.token());
      const std::string_view count = c.token();
      if (e.name.empty() || count.empty()) {
        header_error(name, line, "an element line needs a name and a count");
      }
      bool overflow = false;
      if (!parse_int64(count, e.count, overflow) || e.count < 0) {
        if (overflow) {
          throw Error(ErrorCode::TooLarge,
                      "element " + quote_token(e.name) +
                          " has a count too large for any file: " + quote_token(count),
                      Location{name, line, -1});
        }
        header_error(name, line,
                     "bad count " + quote_token(count) + " of element " + quote_token(e.name));
      }
      for (const auto& other : h.elements) {
        if (other.name == e.name) {
          header_error(name, line,
                       "a second element " + quote_token(e.name) + " (the first is at line " +
                           std::to_string(other.line) + ")");
        }
      }
      h.elements.push_back(std::move(e));
    } else if (key == "property") {
      if (h.elements.empty()) header_error(name, line, "a property line before any element line");
      Property p;
      std::string_view tok = c.token();
      if (tok == "list") {
        p.is_list = true;
        const std::string_view count_tok = c.token();
        p.count_type = header_type(count_tok, name, line);
        p.count_name = std::string(count_tok);
        if (!is_integer(p.count_type)) {
          header_error(name, line, "the count type of a list must be an integer type");
        }
        tok = c.token();
      }
      p.type = header_type(tok, name, line);
      p.name = std::string(c.token());
      if (p.name.empty()) header_error(name, line, "a property line without a property name");
      h.elements.back().props.push_back(std::move(p));
    } else if (key == "comment" || key == "obj_info" || key.empty()) {
      // Comments, object information and blank lines carry nothing for geometry.
    } else {
      if (h.unknown_lines++ == 0) h.first_unknown_line = line;
    }
    c.next_line();
  }
  if (!have_format) header_error(name, end_line, "the header has no 'format' line");
  return h;
}

/// State shared by the ascii and binary record readers.
struct Ctx {
  const std::string& name;
  const ReadOptions& options;
  const Header& header;
  PolygonSoup& soup;
  bool binary = false;
  std::int64_t vertex_count = 0;
  std::vector<std::int64_t> items;  ///< scratch: the index list of the current record

  /// Where an element is: a line (ascii) or a byte offset (binary).
  Location at(std::int64_t where) const {
    return binary ? Location{name, -1, where} : Location{name, where, -1};
  }
  [[noreturn]] void fail(ErrorCode code, const std::string& msg, std::int64_t where) const {
    throw Error(code, msg, at(where));
  }

  /// "face 12", "tristrips record 3", "vertex 7", or "'edge' record 5".
  static std::string record_name(const Element& e, std::int64_t id) {
    switch (e.role) {
      case Role::Vertex:
        return "vertex " + std::to_string(id);
      case Role::Face:
        return "face " + std::to_string(id);
      case Role::Strips:
        return "tristrips record " + std::to_string(id);
      case Role::Skip:
        break;
    }
    return quote_token(e.name) + " record " + std::to_string(id);
  }

  /// A hint for an out-of-range binary index that would be in range with the other byte order.
  std::string endian_hint(std::int64_t value, Scalar type) const {
    if (!binary || scalar_size(type) < 2 || !is_integer(type)) return "";
    const std::int64_t s = byte_swapped(value, type);
    if (s < 0 || s >= vertex_count) return "";
    return "; read with the other byte order it would be " + std::to_string(s) +
           ", which is in range: is the byte order on the 'format' line (line " +
           std::to_string(header.format_line) + ") wrong?";
  }

  /// Checks the totals before one more face of `n` corners is added.
  void check_totals(std::int64_t n, const char* kind, std::int64_t id, std::int64_t where) const {
    if (soup.face_count() >= options.max_faces) {
      fail(ErrorCode::TooLarge,
           std::string("at ") + kind + " " + std::to_string(id) +
               " the faces exceed the limit of " + std::to_string(options.max_faces),
           where);
    }
    if (static_cast<std::int64_t>(soup.indices.size()) + n > options.max_corners) {
      too_many_corners(kind, id, where);
    }
  }
  [[noreturn]] void too_many_corners(const char* kind, std::int64_t id, std::int64_t where) const {
    fail(ErrorCode::TooLarge,
         std::string("at ") + kind + " " + std::to_string(id) +
             " the face corners exceed the limit of " + std::to_string(options.max_corners),
         where);
  }

  /// Checks a list count against the limit of one polygon (faces: max_face_corners) or of one
  /// strip list, before the items are read.
  void check_list_count(std::int64_t n, Scalar count_type, const Element& e, std::int64_t r,
                        std::int64_t where) const {
    const std::int64_t limit = e.role == Role::Face ? options.max_face_corners : kMaxStripListCount;
    if (n >= 0 && n <= limit) return;
    const std::string what = record_name(e, r);
    if (n < 0) {
      fail(ErrorCode::BadNumber, what + " has a negative list count " + std::to_string(n), where);
    }
    std::string hint;
    if (binary && scalar_size(count_type) >= 2) {
      const std::int64_t s = byte_swapped(n, count_type);
      if (s >= 0 && s <= 64) {
        hint = "; read with the other byte order it would be " + std::to_string(s) +
               ": is the byte order on the 'format' line (line " +
               std::to_string(header.format_line) + ") wrong?";
      }
    }
    fail(ErrorCode::TooLarge,
         what + " has " + std::to_string(n) + " indices, over the limit of " +
             std::to_string(limit) + hint,
         where);
  }

  /// Checks that an ascii list count `n` (checked not negative) fits the list's count type, as a
  /// binary file's would: a count the type cannot hold means the header or the record is wrong.
  void check_count_fits(std::int64_t n, const Property& p, const Element& e, std::int64_t r,
                        std::int64_t where) const {
    const std::int64_t most = integer_max(p.count_type);
    if (n <= most) return;
    fail(ErrorCode::BadNumber,
         record_name(e, r) + " has a list count of " + std::to_string(n) + " for property " +
             quote_token(p.name) + ", more than its count type " + quote_token(p.count_name) +
             " holds (at most " + std::to_string(most) + ")",
         where);
  }

  /// Validates `items` as one polygon and appends it.
  void add_face(std::int64_t id, Scalar type, std::int64_t where) {
    const std::int64_t n = static_cast<std::int64_t>(items.size());
    if (n < 3) {
      fail(ErrorCode::FewIndices,
           "face " + std::to_string(id) + " has " + std::to_string(n) +
               (n == 1 ? " index" : " indices") + "; a face needs at least 3",
           where);
    }
    check_totals(n, "face", id, where);
    for (const std::int64_t v : items) {
      if (v < 0 || v >= vertex_count) bad_index("face " + std::to_string(id), v, type, where);
    }
    for (const std::int64_t v : items) soup.indices.push_back(static_cast<std::int32_t>(v));
    soup.offsets.push_back(static_cast<std::int64_t>(soup.indices.size()));
    soup.face_source.push_back(where);
  }

  [[noreturn]] void bad_index(const std::string& what, std::int64_t v, Scalar type,
                              std::int64_t where) const {
    fail(ErrorCode::BadIndex,
         what + " has index " + std::to_string(v) + ", out of range [0, " +
             std::to_string(vertex_count) + ")" + endian_hint(v, type),
         where);
  }

  /// Decodes `items` as triangle strips separated by -1 and appends their triangles.
  void add_strips(std::int64_t id, Scalar type, std::int64_t where) {
    const std::int64_t sep = unsigned_max(type);
    for (auto& v : items) {
      if (v == sep) v = -1;
      if (v != -1 && (v < 0 || v >= vertex_count)) {
        bad_index("tristrips record " + std::to_string(id), v, type, where);
      }
    }
    const std::size_t n = items.size();
    std::size_t begin = 0;
    while (begin < n) {
      std::size_t end = begin;
      while (end < n && items[end] != -1) ++end;
      for (std::size_t k = 0; k + 2 < end - begin; ++k) {
        std::int64_t a = items[begin + k], b = items[begin + k + 1];
        const std::int64_t c = items[begin + k + 2];
        if (k % 2 == 1) std::swap(a, b);
        if (a == b || b == c || a == c) continue;  // a degenerate joint between strips
        check_totals(3, "tristrips record", id, where);
        const std::int32_t tri[3] = {static_cast<std::int32_t>(a), static_cast<std::int32_t>(b),
                                     static_cast<std::int32_t>(c)};
        soup.add_face(tri, 3);
        soup.face_source.push_back(where);
      }
      begin = end + 1;
    }
  }
};

// ---- ascii ------------------------------------------------------------------------------------

/// Moves to the next line that is not blank; false at the end of the text.
bool next_content_line(TextCursor& c) {
  while (true) {
    if (!c.at_line_end()) return true;
    if (c.at_end()) return false;
    c.next_line();
  }
}

/// Reads the ascii records of all elements.
void parse_ascii(TextCursor& c, std::string_view bytes, Ctx& ctx) {
  std::int64_t extra_lines = 0, first_extra = 0;
  for (const Element& e : ctx.header.elements) {
    if (e.props.empty()) continue;  // records without values take no text
    for (std::int64_t r = 0; r < e.count; ++r) {
      if (!next_content_line(c)) {
        ctx.fail(ErrorCode::Truncated,
                 "the file ends after " + std::to_string(r) + " of " + std::to_string(e.count) +
                     " " + quote_token(e.name) + " records",
                 c.line());
      }
      const std::int64_t line = c.line();
      std::array<double, 3> xyz{0, 0, 0};
      ctx.items.clear();
      for (std::size_t k = 0; k < e.props.size(); ++k) {
        const Property& p = e.props[k];
        std::string_view tok = c.token();
        if (tok.empty()) {
          ctx.fail(ErrorCode::Truncated,
                   "the line ends before property " + quote_token(p.name) + " of " +
                       Ctx::record_name(e, r),
                   line);
        }
        if (!p.is_list) {
          const int kk = static_cast<int>(k);
          if (e.role == Role::Vertex && (kk == e.x || kk == e.y || kk == e.z)) {
            double v;
            if (!parse_double(tok, v)) {
              ctx.fail(ErrorCode::BadNumber,
                       std::string("bad ") +
                           (kk == e.x   ? "x"
                            : kk == e.y ? "y"
                                        : "z") +
                           " coordinate " + quote_token(tok) + " of vertex " + std::to_string(r),
                       line);
            }
            xyz[kk == e.x ? 0 : kk == e.y ? 1 : 2] = v;
          }
          continue;
        }
        std::int64_t n = 0;
        bool overflow = false;
        if (!parse_int64(tok, n, overflow)) {
          ctx.fail(overflow ? ErrorCode::TooLarge : ErrorCode::BadNumber,
                   "bad list count " + quote_token(tok) + " of property " + quote_token(p.name) +
                       " in " + Ctx::record_name(e, r),
                   line);
        }
        const bool wanted = static_cast<int>(k) == e.list && e.role != Role::Skip;
        if (wanted) {
          ctx.check_list_count(n, p.count_type, e, r, line);
        } else if (n < 0) {
          ctx.fail(ErrorCode::BadNumber,
                   "negative list count " + std::to_string(n) + " in " + Ctx::record_name(e, r),
                   line);
        }
        if (static_cast<std::uint64_t>(n) > bytes.size() - c.pos()) {
          ctx.fail(ErrorCode::TooLarge,
                   Ctx::record_name(e, r) + " has a list of " + std::to_string(n) +
                       " values, more than the bytes left in the file",
                   line);
        }
        // After the limits (a count over them stays TOO_LARGE), before the items are read.
        ctx.check_count_fits(n, p, e, r, line);
        for (std::int64_t j = 0; j < n; ++j) {
          tok = c.token();
          if (tok.empty()) {
            ctx.fail(ErrorCode::Truncated,
                     "the line ends after " + std::to_string(j) + " of " + std::to_string(n) +
                         " values of " + quote_token(p.name) + " in " + Ctx::record_name(e, r),
                     line);
          }
          if (!wanted) continue;
          std::int64_t v = 0;
          if (!parse_int64(tok, v, overflow)) {
            double d;
            if (!overflow && parse_double(tok, d) && integral_value(d, v)) {
              // an index written as "12.0"
            } else {
              ctx.fail(overflow ? ErrorCode::IndexOverflow : ErrorCode::BadNumber,
                       "bad index " + quote_token(tok) + " in " + Ctx::record_name(e, r), line);
            }
          }
          ctx.items.push_back(v);
        }
      }
      if (!c.at_line_end() && extra_lines++ == 0) first_extra = line;
      c.next_line();
      switch (e.role) {
        case Role::Vertex:
          ctx.soup.positions.push_back(xyz);
          ctx.soup.vertex_source.push_back(line);
          break;
        case Role::Face:
          ctx.add_face(r, e.props[e.list].type, line);
          break;
        case Role::Strips:
          ctx.add_strips(r, e.props[e.list].type, line);
          break;
        case Role::Skip:
          break;
      }
    }
  }
  if (extra_lines > 0) {
    ctx.soup.warnings.push_back(
        "ignored extra values at the end of " + std::to_string(extra_lines) +
        " record line(s), the first at line " + std::to_string(first_extra));
  }
  if (next_content_line(c)) {
    ctx.soup.warnings.push_back("ignored text after the last element, from line " +
                                std::to_string(c.line()));
  }
}

// ---- binary -----------------------------------------------------------------------------------

/// Reads the binary records of all elements; `Swap` when the file's byte order is not native.
template <bool Swap>
class BinaryReader {
 public:
  BinaryReader(std::string_view bytes, Ctx& ctx)
      : data_(reinterpret_cast<const unsigned char*>(bytes.data())),
        size_(bytes.size()),
        pos_(ctx.header.data_begin),
        ctx_(ctx) {}

  /// Reads every element in file order; returns the offset after the last record.
  std::size_t run() {
    for (const Element& e : ctx_.header.elements) {
      if (e.props.empty()) continue;
      if (e.role == Role::Vertex && e.fixed_size()) {
        fixed_vertices(e);
      } else if (e.role == Role::Face && e.props.size() == 1 &&
                 e.props[0].count_type == Scalar::U8 &&
                 (e.props[0].type == Scalar::I32 || e.props[0].type == Scalar::U32)) {
        uchar_int_faces(e);
      } else if (e.role == Role::Skip && e.fixed_size()) {
        const std::size_t rec = e.min_bytes();
        need_records(e, 0, e.count, rec);
        pos_ += static_cast<std::size_t>(e.count) * rec;
      } else {
        for (std::int64_t r = 0; r < e.count; ++r) record(e, r);
      }
    }
    return pos_;
  }

 private:
  /// Throws Truncated when `count` records of `rec` bytes from record `first` do not fit.
  void need_records(const Element& e, std::int64_t first, std::int64_t count, std::size_t rec) {
    const std::size_t left = size_ - pos_;
    if (static_cast<std::uint64_t>(count) > left / rec) {
      const std::int64_t bad = first + static_cast<std::int64_t>(left / rec);
      truncated(e, bad, pos_ + (left / rec) * rec);
    }
  }

  [[noreturn]] void truncated(const Element& e, std::int64_t r, std::size_t start) const {
    ctx_.fail(ErrorCode::Truncated,
              "the data ends inside " + Ctx::record_name(e, r) + " of " + std::to_string(e.count) +
                  ", whose record starts at byte " + std::to_string(start) + " (the file has " +
                  std::to_string(size_) + " bytes)",
              static_cast<std::int64_t>(start));
  }

  /// Vertices without list properties: one bounds check for the whole element.
  void fixed_vertices(const Element& e) {
    const std::size_t rec = e.min_bytes();
    need_records(e, 0, e.count, rec);
    std::size_t ox = 0, oy = 0, oz = 0, off = 0;
    for (int k = 0; k < static_cast<int>(e.props.size()); ++k) {
      if (k == e.x) ox = off;
      if (k == e.y) oy = off;
      if (k == e.z) oz = off;
      off += scalar_size(e.props[k].type);
    }
    const Scalar tx = e.props[e.x].type, ty = e.props[e.y].type, tz = e.props[e.z].type;
    auto& P = ctx_.soup.positions;
    auto& src = ctx_.soup.vertex_source;
    const std::size_t n = static_cast<std::size_t>(e.count);
    const std::size_t base = P.size();
    P.resize(base + n);
    src.resize(base + n);
    const unsigned char* p = data_ + pos_;
    if (tx == Scalar::F32 && ty == Scalar::F32 && tz == Scalar::F32) {
      for (std::size_t i = 0; i < n; ++i, p += rec) {
        P[base + i] = {load<Swap, float>(p + ox), load<Swap, float>(p + oy),
                       load<Swap, float>(p + oz)};
        src[base + i] = static_cast<std::int64_t>(pos_ + i * rec);
      }
    } else {
      for (std::size_t i = 0; i < n; ++i, p += rec) {
        P[base + i] = {load_double<Swap>(p + ox, tx), load_double<Swap>(p + oy, ty),
                       load_double<Swap>(p + oz, tz)};
        src[base + i] = static_cast<std::int64_t>(pos_ + i * rec);
      }
    }
    pos_ += n * rec;
  }

  /// The most common face layout: `property list uchar int|uint vertex_indices` alone. The output
  /// grows as faces are read: a count that the data does not hold allocates nothing.
  void uchar_int_faces(const Element& e) {
    const Scalar type = e.props[0].type;
    const std::uint32_t V = static_cast<std::uint32_t>(ctx_.vertex_count);
    auto& soup = ctx_.soup;
    const auto count = static_cast<std::size_t>(e.count);
    std::vector<std::int32_t>& idx = soup.indices;
    for (std::size_t f = 0; f < count; ++f) {
      const std::size_t start = pos_;
      if (start >= size_) truncated(e, static_cast<std::int64_t>(f), start);
      const std::size_t n = data_[start];
      if (size_ - start - 1 < 4 * n) truncated(e, static_cast<std::int64_t>(f), start);
      const auto id = static_cast<std::int64_t>(f);
      const auto where = static_cast<std::int64_t>(start);
      if (n < 3 || static_cast<std::int64_t>(n) > ctx_.options.max_face_corners) {
        ctx_.check_list_count(static_cast<std::int64_t>(n), Scalar::U8, e, id, where);
        ctx_.items.assign(n, 0);
        for (std::size_t j = 0; j < n; ++j) ctx_.items[j] = index_at(start + 1 + 4 * j, type);
        ctx_.add_face(id, type, where);  // throws FewIndices
      }
      ctx_.check_totals(static_cast<std::int64_t>(n), "face", id, where);
      const unsigned char* p = data_ + start + 1;
      for (std::size_t j = 0; j < n; ++j) {
        const std::uint32_t v = load<Swap, std::uint32_t>(p + 4 * j);
        if (v >= V) {
          ctx_.bad_index("face " + std::to_string(f), index_at(start + 1 + 4 * j, type), type,
                         where);
        }
        idx.push_back(static_cast<std::int32_t>(v));
      }
      soup.offsets.push_back(static_cast<std::int64_t>(idx.size()));
      soup.face_source.push_back(where);
      pos_ = start + 1 + 4 * n;
    }
  }

  /// The index at `at` as a signed value of its type.
  std::int64_t index_at(std::size_t at, Scalar type) const {
    std::int64_t v = 0;
    load_integer<Swap>(data_ + at, type, v);
    return v;
  }

  /// Any record, property by property, with a bounds check before every load.
  void record(const Element& e, std::int64_t r) {
    const std::size_t start = pos_;
    std::array<double, 3> xyz{0, 0, 0};
    ctx_.items.clear();
    for (int k = 0; k < static_cast<int>(e.props.size()); ++k) {
      const Property& p = e.props[k];
      if (!p.is_list) {
        const std::size_t sz = scalar_size(p.type);
        if (size_ - pos_ < sz) truncated(e, r, start);
        if (e.role == Role::Vertex && (k == e.x || k == e.y || k == e.z)) {
          xyz[k == e.x ? 0 : k == e.y ? 1 : 2] = load_double<Swap>(data_ + pos_, p.type);
        }
        pos_ += sz;
        continue;
      }
      const std::size_t csz = scalar_size(p.count_type);
      if (size_ - pos_ < csz) truncated(e, r, start);
      std::int64_t n = 0;
      load_integer<Swap>(data_ + pos_, p.count_type, n);
      pos_ += csz;
      const bool wanted = k == e.list && e.role != Role::Skip;
      if (wanted) {
        ctx_.check_list_count(n, p.count_type, e, r, static_cast<std::int64_t>(start));
      } else if (n < 0) {
        ctx_.fail(ErrorCode::BadNumber,
                  "negative list count " + std::to_string(n) + " in " + Ctx::record_name(e, r),
                  static_cast<std::int64_t>(start));
      }
      const std::size_t isz = scalar_size(p.type);
      if (static_cast<std::uint64_t>(n) > (size_ - pos_) / isz) truncated(e, r, start);
      if (wanted) {
        for (std::int64_t j = 0; j < n; ++j) {
          std::int64_t v = 0;
          if (!load_integer<Swap>(data_ + pos_ + j * isz, p.type, v)) {
            ctx_.fail(ErrorCode::BadIndex,
                      Ctx::record_name(e, r) + " has an index that is not an integer",
                      static_cast<std::int64_t>(start));
          }
          ctx_.items.push_back(v);
        }
      }
      pos_ += static_cast<std::size_t>(n) * isz;
    }
    const auto where = static_cast<std::int64_t>(start);
    switch (e.role) {
      case Role::Vertex:
        ctx_.soup.positions.push_back(xyz);
        ctx_.soup.vertex_source.push_back(where);
        break;
      case Role::Face:
        ctx_.add_face(r, e.props[e.list].type, where);
        break;
      case Role::Strips:
        ctx_.add_strips(r, e.props[e.list].type, where);
        break;
      case Role::Skip:
        break;
    }
  }

  const unsigned char* data_;
  std::size_t size_;
  std::size_t pos_;
  Ctx& ctx_;
};

/// How many ignored vertex properties one warning names; the rest are counted.
constexpr std::size_t kMaxNamedProperties = 8;

/// The warning for the vertex properties other than x, y, z (colours, normals, texture
/// coordinates, ...), which the reader skips, or "" when there are none.
std::string ignored_vertex_properties(const Element& vertex) {
  std::string names;
  std::size_t ignored = 0;
  for (int k = 0; k < static_cast<int>(vertex.props.size()); ++k) {
    if (k == vertex.x || k == vertex.y || k == vertex.z) continue;
    if (ignored++ < kMaxNamedProperties) {
      names += (names.empty() ? "" : ", ") + quote_token(vertex.props[k].name);
    }
  }
  if (ignored == 0) return "";
  if (ignored > kMaxNamedProperties) {
    names += " and " + std::to_string(ignored - kMaxNamedProperties) + " more";
  }
  return "ignored vertex " + std::string(ignored == 1 ? "property " : "properties ") + names +
         " (element 'vertex' at line " + std::to_string(vertex.line) + "; only x, y, z are read)";
}

/// Assigns roles, checks the required properties, and checks every count before allocation.
void check_header(Header& h, std::size_t size, const std::string& name,
                  const ReadOptions& options) {
  Element* vertex = nullptr;
  std::int64_t face_records = 0;
  bool have_faces = false;
  for (Element& e : h.elements) {
    if (e.name == "vertex") {
      e.role = Role::Vertex;
      e.x = find_scalar(e, "x", name);
      e.y = find_scalar(e, "y", name);
      e.z = find_scalar(e, "z", name);
      for (const char* axis : {"x", "y", "z"}) {
        if (find_scalar(e, axis, name) < 0) {
          header_error(name, e.line,
                       std::string("element 'vertex' has no property '") + axis + "'");
        }
      }
      vertex = &e;
    } else if (e.name == "face" || e.name == "tristrips") {
      e.role = e.name == "face" ? Role::Face : Role::Strips;
      e.list = find_index_list(e, name);
      have_faces = true;
      face_records += e.count;
    }
  }
  if (vertex == nullptr) {
    throw Error(ErrorCode::Empty, "the file has no 'vertex' element", Location{name});
  }
  if (vertex->count == 0) {
    throw Error(ErrorCode::Empty, "the file has no vertices (element vertex 0)",
                Location{name, vertex->line, -1});
  }
  if (!have_faces) {
    throw Error(ErrorCode::Empty, "the file has no 'face' or 'tristrips' element (a point cloud?)",
                Location{name});
  }
  if (face_records == 0) throw Error(ErrorCode::Empty, "the file has no faces", Location{name});

  // Every record needs at least min_bytes() bytes (binary) or one character per value and a
  // separator between values (ascii), and a face at least 3 indices: counts beyond that cannot
  // be real.
  const std::uint64_t left = size - h.data_begin;
  std::uint64_t used = 0;
  for (const Element& e : h.elements) {
    if (e.props.empty()) continue;
    const std::uint64_t per = h.encoding == Encoding::Ascii ? e.min_text_bytes() : e.min_bytes();
    const std::uint64_t room = left + (h.encoding == Encoding::Ascii ? 1 : 0) - used;
    if (static_cast<std::uint64_t>(e.count) > room / per) {
      throw Error(ErrorCode::TooLarge,
                  "element " + quote_token(e.name) + " declares " + std::to_string(e.count) +
                      " records of at least " + std::to_string(per) + " bytes each, but only " +
                      std::to_string(left - std::min(left, used)) +
                      " bytes are left after the header (is the file truncated?)",
                  Location{name, e.line, -1});
    }
    used += static_cast<std::uint64_t>(e.count) * per;
    // Strip records are not faces: their triangles are counted as they are read.
    const std::int64_t limit = e.role == Role::Vertex ? options.max_vertices
                               : e.role == Role::Face ? options.max_faces
                                                      : std::numeric_limits<std::int64_t>::max();
    if (e.count > limit) {
      throw Error(ErrorCode::TooLarge,
                  "element " + quote_token(e.name) + " declares " + std::to_string(e.count) +
                      " records, over the limit of " + std::to_string(limit) +
                      (e.role == Role::Vertex ? " vertices" : " faces"),
                  Location{name, e.line, -1});
    }
  }
  if (vertex->count > std::numeric_limits<std::int32_t>::max()) {
    throw Error(ErrorCode::TooLarge,
                "element 'vertex' declares " + std::to_string(vertex->count) +
                    " vertices, more than 32-bit indices can address",
                Location{name, vertex->line, -1});
  }
}

}  // namespace

PolygonSoup parse_ply(std::string_view bytes, const std::string& name, const ReadOptions& options) {
  TextCursor cursor(bytes, name);
  Header header = parse_header(cursor, bytes, name);
  check_header(header, bytes.size(), name, options);

  PolygonSoup soup;
  soup.name = name;
  const bool binary = header.encoding != Encoding::Ascii;
  soup.source_kind = binary ? SourceKind::ByteOffset : SourceKind::Line;
  Ctx ctx{name, options, header, soup, binary, 0, {}};
  for (const Element& e : header.elements) {
    if (e.role == Role::Vertex) ctx.vertex_count = e.count;
  }
  // The counts were checked against the file size and the limits, so these reservations are
  // bounded by both; they are reserved, not filled, so only what is read is touched.
  soup.positions.reserve(static_cast<std::size_t>(ctx.vertex_count));
  soup.vertex_source.reserve(static_cast<std::size_t>(ctx.vertex_count));
  for (const Element& e : header.elements) {
    if (e.role == Role::Face) {
      soup.offsets.reserve(static_cast<std::size_t>(e.count) + 1);
      soup.face_source.reserve(static_cast<std::size_t>(e.count));
      soup.indices.reserve(
          static_cast<std::size_t>(std::clamp<std::int64_t>(3 * e.count, 0, options.max_corners)));
    }
  }

  if (!binary) {
    parse_ascii(cursor, bytes, ctx);
  } else {
    const bool swap =
        (header.encoding == Encoding::BinaryBig) != (std::endian::native == std::endian::big);
    const std::size_t end =
        swap ? BinaryReader<true>(bytes, ctx).run() : BinaryReader<false>(bytes, ctx).run();
    if (end < bytes.size()) {
      soup.warnings.push_back("ignored " + std::to_string(bytes.size() - end) +
                              " bytes after the last element, from byte " + std::to_string(end));
    }
    std::int64_t nonfinite = 0;
    for (const auto& p : soup.positions) {
      if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2])) ++nonfinite;
    }
    if (nonfinite > 0) {
      soup.warnings.push_back(std::to_string(nonfinite) +
                              " vertices have NaN or infinite coordinates: is the byte order on "
                              "the 'format' line (line " +
                              std::to_string(header.format_line) + ") right?");
    }
  }
  if (header.unknown_lines > 0) {
    soup.warnings.push_back("ignored " + std::to_string(header.unknown_lines) +
                            " unknown header line(s), the first at line " +
                            std::to_string(header.first_unknown_line));
  }
  for (const Element& e : header.elements) {
    if (e.role != Role::Vertex) continue;
    std::string w = ignored_vertex_properties(e);
    if (!w.empty()) soup.warnings.push_back(std::move(w));
  }
  if (soup.face_count() == 0) {
    throw Error(ErrorCode::Empty, "the file has no faces (every strip triangle is degenerate)",
                Location{name});
  }
  return soup;
}

}  // namespace spheremorph::detail
