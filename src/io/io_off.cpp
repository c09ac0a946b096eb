// io_off.cpp: the OFF reader (OFF, COFF, NOFF, CNOFF, STOFF and their combinations, ascii only).
//
// Layout: a header keyword, the counts "nV nF [nE]" (on the header line or the next one), nV
// vertex lines whose first three numbers are the position (colours, normals and texture
// coordinates after them are ignored, with one warning), then nF face lines "n i1 ... in [colour
// ...]" with 0-based indices. '#' starts a comment anywhere; blank lines are skipped. Counts are
// checked against the bytes that follow before anything is reserved.
#include <algorithm>
#include <array>
#include <cstdint>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "io/readers.h"
#include "io/text.h"

namespace spheremorph::detail {
namespace {

/// Tokens of an OFF line: '#' starts a comment, even when it touches the token.
constexpr TokenRules kRules{.hash_comments = true};

/// The fewest bytes of a vertex line ("0 0 0\n") or a face line (a valid one has at least 8).
constexpr std::int64_t kMinLineBytes = 6;

/// The reader's state over one buffer.
class OffReader {
 public:
  OffReader(std::string_view text, const std::string& name, const ReadOptions& options)
      : text_(text), cur_(text, name, /*cr_line_ends=*/true), options_(options) {
    soup_.name = name;
    soup_.source_kind = SourceKind::Line;
  }

  /// Reads the whole buffer into the soup, or throws the first Error.
  PolygonSoup run() {
    skip_byte_order_mark(cur_, text_);
    read_header();
    read_counts();
    read_vertices();
    read_faces();
    check_trailing();
    warn_extra_vertex_values();
    return std::move(soup_);
  }

 private:
  /// Moves to the first line at or after the cursor that holds data (not blank, not only a
  /// comment) and remembers it. Returns false at the end of the text.
  bool next_content_line() {
    for (;;) {
      cur_.skip_blanks();
      if (cur_.at_end()) return false;
      const char c = cur_.peek();
      if (!cur_.is_line_end(c) && c != '#') {
        last_data_line_ = cur_.line();
        return true;
      }
      cur_.next_line();
    }
  }

  /// Data that ends too early is reported at the last line that held data.
  [[noreturn]] void fail_truncated(const std::string& message) const {
    throw Error(ErrorCode::Truncated, message, Location{soup_.name, last_data_line_, -1});
  }

  // "[ST][C][N]OFF"; 4OFF, nOFF and OFF BINARY are recognised and refused.
  void read_header() {
    if (!next_content_line()) {
      throw Error(ErrorCode::BadHeader, "missing OFF header: the file has no data",
                  Location{soup_.name, -1, -1});
    }
    const std::string_view header = cur_.next_token(kRules);
    const bool ends_off = header.size() >= 3 && header.substr(header.size() - 3) == "OFF";
    if (!ends_off) {
      cur_.fail(ErrorCode::BadHeader, "missing OFF header: the file starts with " +
                                          quote_token(header) +
                                          " (expected OFF, COFF, NOFF, CNOFF, STOFF, ...)");
    }
    header_ = std::string(header);
    std::string_view prefix = header.substr(0, header.size() - 3);
    if (prefix.find('4') != std::string_view::npos) {
      cur_.fail(ErrorCode::BadHeader,
                "header " + quote_token(header) + ": 4D OFF (4OFF) is not supported, only 3D");
    }
    if (prefix.find('n') != std::string_view::npos) {
      cur_.fail(ErrorCode::BadHeader, "header " + quote_token(header) +
                                          ": n-dimensional OFF (nOFF) is not supported, only 3D");
    }
    if (prefix.substr(0, 2) == "ST") {
      prefix.remove_prefix(2);
      vertex_extras_.push_back("texture coordinates");
    }
    if (prefix.substr(0, 1) == "C") {
      prefix.remove_prefix(1);
      vertex_extras_.push_back("colours");
    }
    if (prefix.substr(0, 1) == "N") {
      prefix.remove_prefix(1);
      vertex_extras_.push_back("normals");
    }
    if (!prefix.empty()) {
      cur_.fail(ErrorCode::BadHeader, "unknown OFF header " + quote_token(header) +
                                          " (expected OFF, COFF, NOFF, CNOFF, STOFF, ...)");
    }
  }

  // Parses one count token; `what` names it in messages and `limit` is its configured limit.
  std::int64_t parse_count(std::string_view tok, const char* what, std::int64_t limit) const {
    if (tok.empty()) {
      cur_.fail(ErrorCode::BadNumber,
                std::string("missing ") + what + " (expected \"vertices faces [edges]\")");
    }
    std::int64_t n = 0;
    bool overflow = false;
    if (!parse_int64(tok, n, overflow)) {
      if (overflow) {
        cur_.fail(ErrorCode::TooLarge,
                  std::string(what) + " " + quote_token(tok) + " is too large");
      }
      cur_.fail(ErrorCode::BadNumber, std::string("bad ") + what + " " + quote_token(tok));
    }
    if (n < 0)
      cur_.fail(ErrorCode::BadNumber, std::string("negative ") + what + " " + quote_token(tok));
    if (n > limit) {
      cur_.fail(ErrorCode::TooLarge, std::string(what) + " " + std::to_string(n) +
                                         " is over the limit of " + std::to_string(limit));
    }
    return n;
  }

  // "nV nF [nE]", on the rest of the header line or on the next data line.
  void read_counts() {
    const std::string_view tok = cur_.next_token(kRules);
    if (tok == "BINARY") cur_.fail(ErrorCode::BadHeader, "binary OFF is not supported");
    std::string_view first = tok;
    if (first.empty()) {
      cur_.next_line();
      if (!next_content_line()) {
        fail_truncated("the file ends before the vertex and face counts");
      }
      first = cur_.next_token(kRules);
    }
    nv_ = parse_count(first, "vertex count", options_.max_vertices);
    nf_ = parse_count(cur_.next_token(kRules), "face count", options_.max_faces);
    const std::string_view edges = cur_.next_token(kRules);
    // The edge count is not used: any non-negative number will do.
    if (!edges.empty()) parse_count(edges, "edge count", std::numeric_limits<std::int64_t>::max());
    const std::int64_t counts_line = cur_.line();
    if (nv_ > std::numeric_limits<std::int32_t>::max()) {
      cur_.fail(ErrorCode::TooLarge,
                "vertex count " + std::to_string(nv_) + " is over the index limit of 2147483647");
    }
    cur_.next_line();
    // Every vertex or face line takes at least kMinLineBytes bytes (the last one without its
    // newline): reject impossible counts before reserving anything.
    const auto remaining = static_cast<std::int64_t>(text_.size() - cur_.pos());
    const std::int64_t lines = (remaining + 1) / kMinLineBytes;
    if (nv_ > lines || nf_ > lines || nv_ + nf_ > lines) {
      throw Error(ErrorCode::TooLarge,
                  "the header declares " + std::to_string(nv_) + " vertices and " +
                      std::to_string(nf_) + " faces, but only " + std::to_string(remaining) +
                      " bytes follow, too few for that many lines of at least " +
                      std::to_string(kMinLineBytes) +
                      " bytes (is the file truncated, or the header wrong?)",
                  Location{soup_.name, counts_line, -1});
    }
    if (nf_ == 0) {
      throw Error(ErrorCode::Empty, "no faces: the header declares 0 faces",
                  Location{soup_.name, counts_line, -1});
    }
    soup_.positions.reserve(static_cast<std::size_t>(nv_));
    soup_.vertex_source.reserve(static_cast<std::size_t>(nv_));
    soup_.offsets.reserve(static_cast<std::size_t>(nf_) + 1);
    soup_.face_source.reserve(static_cast<std::size_t>(nf_));
    soup_.indices.reserve(
        static_cast<std::size_t>(std::clamp<std::int64_t>(3 * nf_, 0, options_.max_corners)));
  }

  // nV lines of "x y z [extra values]".
  void read_vertices() {
    static constexpr const char* kAxis[] = {"x", "y", "z"};
    for (std::int64_t i = 0; i < nv_; ++i) {
      if (!next_content_line()) {
        fail_truncated("the data ends after " + std::to_string(i) + " of the " +
                       std::to_string(nv_) + " vertices");
      }
      std::array<double, 3> p;
      for (int k = 0; k < 3; ++k) {
        const std::string_view tok = cur_.next_token(kRules);
        if (tok.empty()) {
          cur_.fail(ErrorCode::Truncated, "vertex " + std::to_string(i) + " has only " +
                                              std::to_string(k) + " of its 3 coordinates");
        }
        if (!parse_double(tok, p[k])) {
          cur_.fail(ErrorCode::BadNumber, std::string("bad ") + kAxis[k] + " coordinate " +
                                              quote_token(tok) + " of vertex " + std::to_string(i) +
                                              ": not a number, or out of range");
        }
      }
      soup_.positions.push_back(p);
      soup_.vertex_source.push_back(cur_.line());
      if (!cur_.next_token(kRules).empty() && extra_vertices_++ == 0) {
        first_extra_line_ = cur_.line();
      }
      cur_.next_line();  // colours, normals, texture coordinates
    }
  }

  // nF lines of "n i1 ... in [colour values]".
  void read_faces() {
    for (std::int64_t f = 0; f < nf_; ++f) {
      if (!next_content_line()) {
        fail_truncated("the data ends after " + std::to_string(f) + " of the " +
                       std::to_string(nf_) + " faces");
      }
      const std::string_view count_tok = cur_.next_token(kRules);
      std::int64_t n = 0;
      bool overflow = false;
      if (!parse_int64(count_tok, n, overflow)) {
        if (overflow) {
          cur_.fail(ErrorCode::TooLarge, "corner count " + quote_token(count_tok) + " of face " +
                                             std::to_string(f) + " is too large");
        }
        cur_.fail(ErrorCode::BadNumber,
                  "bad corner count " + quote_token(count_tok) + " of face " + std::to_string(f) +
                      " (is the vertex count in the header, " + std::to_string(nv_) + ", right?)");
      }
      if (n < 0) {
        cur_.fail(ErrorCode::BadNumber,
                  "negative corner count " + std::to_string(n) + " of face " + std::to_string(f));
      }
      if (n < 3) {
        cur_.fail(ErrorCode::FewIndices, "face " + std::to_string(f) + " has " + std::to_string(n) +
                                             " corners; a face needs at least 3");
      }
      if (n > options_.max_face_corners) {
        cur_.fail(ErrorCode::TooLarge, "face " + std::to_string(f) + " has " + std::to_string(n) +
                                           " corners, over the limit of " +
                                           std::to_string(options_.max_face_corners) +
                                           " for one polygon");
      }
      if (n > options_.max_corners - static_cast<std::int64_t>(soup_.indices.size())) {
        cur_.fail(ErrorCode::TooLarge, "face " + std::to_string(f) + " has " + std::to_string(n) +
                                           " corners: more than " +
                                           std::to_string(options_.max_corners) +
                                           " face corners in all (the configured limit)");
      }
      for (std::int64_t k = 0; k < n; ++k) {
        const std::string_view tok = cur_.next_token(kRules);
        if (tok.empty()) {
          cur_.fail(ErrorCode::Truncated, "face " + std::to_string(f) + " declares " +
                                              std::to_string(n) + " corners but the line has " +
                                              std::to_string(k) + " indices");
        }
        std::int64_t idx = 0;
        if (!parse_int64(tok, idx, overflow)) {
          if (overflow) {
            cur_.fail(ErrorCode::IndexOverflow, "index " + quote_token(tok) + " of face " +
                                                    std::to_string(f) +
                                                    " does not fit in a 64-bit integer");
          }
          cur_.fail(ErrorCode::BadNumber,
                    "bad index " + quote_token(tok) + " of face " + std::to_string(f));
        }
        if (idx < 0 || idx >= nv_) {
          cur_.fail(ErrorCode::BadIndex, "index " + std::to_string(idx) + " of face " +
                                             std::to_string(f) + " is out of range [0, " +
                                             std::to_string(nv_) + ")");
        }
        soup_.indices.push_back(static_cast<std::int32_t>(idx));
      }
      soup_.offsets.push_back(static_cast<std::int64_t>(soup_.indices.size()));
      soup_.face_source.push_back(cur_.line());
      cur_.next_line();  // face colours
    }
  }

  // Data after the last face means the counts in the header are wrong.
  void check_trailing() {
    if (next_content_line()) {
      cur_.fail(ErrorCode::BadHeader, "data after the last of the " + std::to_string(nf_) +
                                          " faces the header declares (is the face count right?)");
    }
  }

  // One warning for the values after x y z that vertex lines hold, named by the header
  // ("the colours" for COFF), or "the extra values" when the header announces none.
  void warn_extra_vertex_values() {
    if (extra_vertices_ == 0) return;
    std::string what;
    for (std::size_t i = 0; i < vertex_extras_.size(); ++i) {
      if (i > 0) what += i + 1 == vertex_extras_.size() ? " and " : ", ";
      what += vertex_extras_[i];
    }
    if (what.empty()) what = "extra values (after x y z)";
    soup_.warnings.push_back("ignored the " + what + " of " + std::to_string(extra_vertices_) +
                             (extra_vertices_ == 1 ? " vertex (" : " vertices (") + header_ +
                             "), the first at line " + std::to_string(first_extra_line_));
  }

  std::string_view text_;
  TextCursor cur_;
  const ReadOptions& options_;
  PolygonSoup soup_;
  std::int64_t nv_ = 0;
  std::int64_t nf_ = 0;
  std::int64_t last_data_line_ = 1;
  std::string header_;                      ///< the header keyword, e.g. "COFF"
  std::vector<const char*> vertex_extras_;  ///< what its prefix says vertex lines add
  std::int64_t extra_vertices_ = 0;         ///< vertex lines with values after x y z
  std::int64_t first_extra_line_ = 0;
};

}  // namespace

PolygonSoup parse_off(std::string_view bytes, const std::string& name, const ReadOptions& options) {
  return OffReader(bytes, name, options).run();
}

}  // namespace spheremorph::detail
