// io_gltf.cpp: the glTF 2.0 reader (.gltf and .glb) through tinygltf. The GLB writer is in
// glb_write.cpp.
//
// Reading: tinygltf parses the JSON and loads the buffers (never decoding images, never touching
// files outside base_dir); then every accessor, buffer view, node and index this reader uses is
// checked here before a byte is read, since tinygltf checks almost none of them. The GLB chunk
// layout is checked here too, before tinygltf sees it.
#include <tiny_gltf.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <bit>
#include <cfloat>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "io/readers.h"
#include "io/text.h"

namespace spheremorph::detail {
namespace {

// ---------------------------------------------------------------------------------------------
// Small helpers
// ---------------------------------------------------------------------------------------------

/// Reads a little-endian value of type T at p (p must have sizeof(T) readable bytes).
template <typename T>
T get_le(const unsigned char* p) {
  unsigned char b[sizeof(T)];
  std::memcpy(b, p, sizeof(T));
  if constexpr (std::endian::native == std::endian::big) {
    for (std::size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(b[i], b[sizeof(T) - 1 - i]);
  }
  T value;
  std::memcpy(&value, b, sizeof(T));
  return value;
}

/// tinygltf's error text on one line and of bounded length (it can quote a whole data URI), with
/// every byte that is not printable ASCII written as \xNN (the text quotes the file's strings).
std::string clip_text(const std::string& text) {
  static constexpr char kHex[] = "0123456789abcdef";
  constexpr std::size_t kMax = 300;
  std::string out;
  for (char ch : text) {
    if (out.size() >= kMax) {
      out += "...";
      break;
    }
    const auto c = static_cast<unsigned char>(ch);
    if (c == '\n' || c == '\r') {
      if (!out.empty() && out.back() != ' ') out += "; ";
    } else if (c >= 0x20 && c < 0x7f && c != '\\') {
      out += ch;
    } else {
      out += "\\x";
      out += kHex[c >> 4];
      out += kHex[c & 15];
    }
  }
  while (!out.empty() && (out.back() == ' ' || out.back() == ';')) out.pop_back();
  return out;
}

/// The size in bytes of a glTF component type, or 0 for an unknown one.
std::size_t component_size(int component_type) {
  switch (component_type) {
    case TINYGLTF_COMPONENT_TYPE_BYTE:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
      return 1;
    case TINYGLTF_COMPONENT_TYPE_SHORT:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
      return 2;
    case TINYGLTF_COMPONENT_TYPE_INT:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
    case TINYGLTF_COMPONENT_TYPE_FLOAT:
      return 4;
    case TINYGLTF_COMPONENT_TYPE_DOUBLE:
      return 8;
    default:
      return 0;
  }
}

/// The number of components of a glTF accessor type, or 0 for an unknown one.
std::size_t component_count(int type) {
  switch (type) {
    case TINYGLTF_TYPE_SCALAR:
      return 1;
    case TINYGLTF_TYPE_VEC2:
      return 2;
    case TINYGLTF_TYPE_VEC3:
      return 3;
    case TINYGLTF_TYPE_VEC4:
    case TINYGLTF_TYPE_MAT2:
      return 4;
    case TINYGLTF_TYPE_MAT3:
      return 9;
    case TINYGLTF_TYPE_MAT4:
      return 16;
    default:
      return 0;
  }
}

/// The glTF name of an accessor type ("VEC3", ...).
std::string type_name(int type) {
  switch (type) {
    case TINYGLTF_TYPE_SCALAR:
      return "SCALAR";
    case TINYGLTF_TYPE_VEC2:
      return "VEC2";
    case TINYGLTF_TYPE_VEC3:
      return "VEC3";
    case TINYGLTF_TYPE_VEC4:
      return "VEC4";
    case TINYGLTF_TYPE_MAT2:
      return "MAT2";
    case TINYGLTF_TYPE_MAT3:
      return "MAT3";
    case TINYGLTF_TYPE_MAT4:
      return "MAT4";
    default:
      return std::to_string(type);
  }
}

// ---------------------------------------------------------------------------------------------
// Reader: the GLB container
// ---------------------------------------------------------------------------------------------

/// Where the parts of a GLB file lie, after its chunk layout was checked.
struct GlbLayout {
  std::size_t length = 0;      ///< the total length the header declares (<= the file size)
  std::size_t json_begin = 0;  ///< first byte of the JSON chunk's data
  std::size_t json_size = 0;
  std::size_t bin_begin = 0;  ///< first byte of the BIN chunk's data (0: no BIN chunk)
  std::size_t bin_size = 0;
};

/// Checks the 12-byte header and the chunk headers of a GLB file, which tinygltf trusts too far.
/// \throw Error(Truncated) or Error(BadHeader) at the byte offset of the offending field.
GlbLayout check_glb_layout(std::string_view bytes, const std::string& name) {
  const auto* b = reinterpret_cast<const unsigned char*>(bytes.data());
  const std::size_t size = bytes.size();
  auto fail = [&](ErrorCode code, const std::string& message, std::size_t at) -> Error {
    return Error(code, "GLB: " + message, Location{name, -1, static_cast<std::int64_t>(at)});
  };
  if (size < 20) {
    throw fail(ErrorCode::Truncated,
               "the file has " + std::to_string(size) + " bytes, fewer than the 20 of a header",
               size);
  }
  if (std::memcmp(b, "glTF", 4) != 0) throw fail(ErrorCode::BadHeader, "no 'glTF' magic", 0);
  const std::uint32_t version = get_le<std::uint32_t>(b + 4);
  if (version == 1) {
    throw fail(ErrorCode::BadHeader, "glTF 1.0 is not supported; convert it to glTF 2.0", 4);
  }
  if (version != 2) {
    throw fail(ErrorCode::BadHeader, "version " + std::to_string(version) + ", only 2 is supported",
               4);
  }
  GlbLayout g;
  g.length = get_le<std::uint32_t>(b + 8);
  if (g.length > size) {
    throw fail(ErrorCode::Truncated,
               "the header declares " + std::to_string(g.length) + " bytes, the file has " +
                   std::to_string(size),
               8);
  }
  const std::uint64_t json_size = get_le<std::uint32_t>(b + 12);
  if (get_le<std::uint32_t>(b + 16) != 0x4E4F534Au) {
    throw fail(ErrorCode::BadHeader, "the first chunk is not of type JSON", 16);
  }
  if (json_size == 0) throw fail(ErrorCode::BadHeader, "the JSON chunk is empty", 12);
  if (20 + json_size > g.length) {
    throw fail(ErrorCode::Truncated,
               "the JSON chunk declares " + std::to_string(json_size) + " bytes, only " +
                   std::to_string(g.length - 20) + " follow",
               12);
  }
  g.json_begin = 20;
  g.json_size = static_cast<std::size_t>(json_size);
  const std::size_t next = g.json_begin + g.json_size;
  if (next == g.length) return g;
  if (next + 8 > g.length) {
    throw fail(ErrorCode::Truncated, "a chunk header is cut off by the end of the data", next);
  }
  const std::uint64_t bin_size = get_le<std::uint32_t>(b + next);
  if (get_le<std::uint32_t>(b + next + 4) != 0x004E4942u) {
    throw fail(ErrorCode::BadHeader, "the second chunk is not of type BIN", next + 4);
  }
  if (next + 8 + bin_size > g.length) {
    throw fail(ErrorCode::Truncated,
               "the BIN chunk declares " + std::to_string(bin_size) + " bytes, only " +
                   std::to_string(g.length - next - 8) + " follow",
               next);
  }
  g.bin_begin = next + 8;
  g.bin_size = static_cast<std::size_t>(bin_size);
  return g;
}

// ---------------------------------------------------------------------------------------------
// Reader: checks on the JSON before tinygltf sees it
// ---------------------------------------------------------------------------------------------

/// The deepest nesting of JSON arrays and objects accepted: tinygltf parses nested values
/// recursively, so a deep file would overflow the stack. Real files stay far below.
constexpr int kMaxJsonDepth = 64;

/// Throws BadHeader at the byte where arrays and objects nest deeper than kMaxJsonDepth
/// (brackets inside strings do not count). `offset` is where the JSON starts in the file.
void check_json_depth(std::string_view json, std::size_t offset, const std::string& kind,
                      const std::string& name) {
  int depth = 0;
  bool in_string = false;
  for (std::size_t i = 0; i < json.size(); ++i) {
    const char c = json[i];
    if (in_string) {
      if (c == '\\') {
        ++i;  // the escaped character, '"' included
      } else if (c == '"') {
        in_string = false;
      }
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      if (++depth > kMaxJsonDepth) {
        const std::size_t at = offset + i;
        throw Error(ErrorCode::BadHeader,
                    kind + ": the JSON nests arrays and objects more than " +
                        std::to_string(kMaxJsonDepth) + " levels deep at byte " +
                        std::to_string(at),
                    Location{name, -1, static_cast<std::int64_t>(at)});
      }
    } else if ((c == ']' || c == '}') && depth > 0) {
      --depth;
    }
  }
}

/// Throws BadHeader unless `version` (asset.version) is 2.x: tinygltf reads glTF 1.0 files as
/// scenes without meshes, which would show as a misleading EMPTY.
void check_asset_version(const std::string& version, const std::string& kind,
                         const std::string& name) {
  if (version == "2" || version.compare(0, 2, "2.") == 0) return;
  if (version == "1" || version.compare(0, 2, "1.") == 0) {
    throw Error(ErrorCode::BadHeader, kind + ": glTF 1.0 is not supported; convert it to glTF 2.0",
                Location{name});
  }
  throw Error(
      ErrorCode::BadHeader,
      kind + ": asset.version " + quote_token(version) + " is not supported (only glTF 2.x is)",
      Location{name});
}

// ---------------------------------------------------------------------------------------------
// Reader: file access and images for tinygltf
// ---------------------------------------------------------------------------------------------

/// What the filesystem callbacks may touch.
struct FsContext {
  std::string base_dir;     ///< "" when external files are not allowed
  std::uint64_t max_bytes;  ///< the largest external file to read
};

/// The non-empty components of a path made absolute and free of "." and ".." (symbolic links
/// that exist are followed), or false when that fails.
bool resolved_components(const std::filesystem::path& path, std::vector<std::string>& out) {
  std::error_code ec;
  const std::filesystem::path abs = std::filesystem::weakly_canonical(path, ec);
  if (ec) return false;
  out.clear();
  for (const auto& part : abs) {
    if (!part.empty()) out.push_back(part.string());
  }
  return true;
}

/// True when `path` lies inside the folder `base`: both resolved, then compared component by
/// component (a string prefix would take "/a/bc" for a file in "/a/b").
bool path_within(const std::filesystem::path& base, const std::filesystem::path& path) {
  std::vector<std::string> b, p;
  if (!resolved_components(base, b) || !resolved_components(path, p)) return false;
  return p.size() > b.size() && std::equal(b.begin(), b.end(), p.begin());
}

/// tinygltf looks a file up as "<base_dir>/<uri>" and then "./<uri>": only the first counts, and
/// only when it resolves inside base_dir.
bool fs_file_exists(const std::string& path, void* user) {
  const auto* ctx = static_cast<const FsContext*>(user);
  if (ctx->base_dir.empty()) return false;
  std::string prefix = ctx->base_dir;
  if (prefix.back() != '/') prefix += '/';
  if (path.compare(0, prefix.size(), prefix) != 0) return false;
  if (!path_within(ctx->base_dir, path)) return false;
  std::error_code ec;
  return std::filesystem::is_regular_file(path, ec);
}

/// Paths are used as they are (tinygltf's default would expand "~" and variables).
std::string fs_expand_path(const std::string& path, void*) { return path; }

/// Reads an external buffer (or image) file, within the size limit.
bool fs_read_file(std::vector<unsigned char>* out, std::string* err, const std::string& path,
                  void* user) {
  const auto* ctx = static_cast<const FsContext*>(user);
  if (ctx->base_dir.empty() || !path_within(ctx->base_dir, path)) {
    if (err) *err += "the file is outside the folder of the glTF file";
    return false;
  }
  try {
    const std::string data = read_file(path, ctx->max_bytes);
    out->assign(data.begin(), data.end());
    return true;
  } catch (const std::exception& e) {
    if (err) *err += e.what();
    return false;
  }
}

/// The reader never writes.
bool fs_write_file(std::string* err, const std::string&, const std::vector<unsigned char>&, void*) {
  if (err) *err += "writing is not allowed";
  return false;
}

/// Accepts any image without decoding it: only geometry is read.
bool ignore_image(tinygltf::Image*, const int, std::string*, std::string*, int, int,
                  const unsigned char*, int, void*) {
  return true;
}

/// The number of bytes a base64 text decodes to (ignoring whitespace is not needed: data URIs
/// have none).
std::size_t base64_decoded_size(std::string_view text) {
  std::size_t n = text.size();
  std::size_t pad = 0;
  while (n > 0 && text[n - 1] == '=' && pad < 2) {
    --n;
    ++pad;
  }
  return n / 4 * 3 + (n % 4 == 3 ? 2 : n % 4 == 2 ? 1 : 0);
}

/// What is wrong with a base64 text ("" when nothing): a character outside the alphabet, '='
/// padding that is not at the end or longer than 2, or a length that no base64 text has.
std::string base64_problem(std::string_view text) {
  const auto in_alphabet = [](char c) {
    return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '+' ||
           c == '/';
  };
  std::size_t n = text.size();
  std::size_t pad = 0;
  while (n > 0 && text[n - 1] == '=') {
    --n;
    ++pad;
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (!in_alphabet(text[i])) {
      return "character " + std::to_string(i) + " of the base64 data is " +
             quote_token(text.substr(i, 1)) + ", which is not base64";
    }
  }
  if (pad > 2) return "the base64 data ends in " + std::to_string(pad) + " '=' (at most 2)";
  if (n % 4 == 1) {
    return "the base64 data has " + std::to_string(n) +
           " characters before its padding, which no base64 text has (4k + 1)";
  }
  return "";
}

/// A URI with its %XX escapes decoded (as tinygltf does before it opens a file).
std::string percent_decode(const std::string& uri) {
  std::string out;
  for (std::size_t i = 0; i < uri.size(); ++i) {
    int value = 0;
    if (uri[i] == '%' && i + 2 < uri.size() &&
        std::from_chars(uri.data() + i + 1, uri.data() + i + 3, value, 16).ptr ==
            uri.data() + i + 3) {
      out += static_cast<char>(value);
      i += 2;
    } else {
      out += uri[i];
    }
  }
  return out;
}

/// True when a URI starts with a scheme ("file:", "http:", ...): letters, digits, '+', '-' or
/// '.' after a first letter, then ':', before any '/'.
bool has_scheme(std::string_view uri) {
  const auto colon = uri.find(':');
  if (colon == std::string_view::npos || colon == 0) return false;
  const auto alpha = [](char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z'); };
  if (!alpha(uri[0])) return false;
  for (std::size_t i = 1; i < colon; ++i) {
    const char c = uri[i];
    if (!alpha(c) && !(c >= '0' && c <= '9') && c != '+' && c != '-' && c != '.') return false;
  }
  return true;
}

/// Refuses the URI of an external file (not a data URI) that is absolute, names a scheme, or
/// resolves outside base_dir, with Error(Io) naming it; `label` says whose URI it is.
void check_external_uri(const std::string& uri, const std::string& base_dir,
                        const std::string& label, const Location& where) {
  const std::string decoded = percent_decode(uri);
  const std::filesystem::path rel(decoded);
  if (rel.has_root_path() || decoded.compare(0, 1, "\\") == 0 || has_scheme(decoded)) {
    throw Error(ErrorCode::Io,
                label + ": the external file " + quote_token(uri) +
                    " is an absolute path or URL; only paths relative to the glTF file are read",
                where);
  }
  if (base_dir.empty()) {
    throw Error(ErrorCode::Io,
                label + " refers to the external file " + quote_token(uri) +
                    ", but the data was parsed from memory without a base folder",
                where);
  }
  if (!path_within(base_dir, std::filesystem::path(base_dir) / rel)) {
    throw Error(ErrorCode::Io,
                label + ": the external file " + quote_token(uri) +
                    " lies outside the folder of the glTF file, which is all that is read",
                where);
  }
}

/// After tinygltf failed: looks at the buffers in the JSON to turn the failure into the precise
/// error (a short buffer is Truncated, a missing file is Io); otherwise BadHeader with its text.
[[noreturn]] void throw_load_failure(std::string_view json_text, bool binary, std::size_t bin_size,
                                     const std::string& base_dir, const std::string& name,
                                     const std::string& err) {
  const Location where{name};
  const std::string kind = binary ? "GLB" : "glTF";
  const nlohmann::json doc = nlohmann::json::parse(json_text, nullptr, false);
  if (doc.is_object() && doc.contains("asset") && doc["asset"].is_object() &&
      doc["asset"].contains("version")) {
    // glTF 1.0 exporters also wrote the version as a number.
    const auto& version = doc["asset"]["version"];
    if (version.is_string()) check_asset_version(version.get<std::string>(), kind, name);
    if (version.is_number()) check_asset_version(version.dump(), kind, name);
  }
  if (doc.is_object() && doc.contains("buffers") && doc["buffers"].is_array()) {
    const auto& buffers = doc["buffers"];
    for (std::size_t i = 0; i < buffers.size(); ++i) {
      const auto& buf = buffers[i];
      if (!buf.is_object() || !buf.contains("byteLength") ||
          !buf["byteLength"].is_number_unsigned()) {
        continue;
      }
      const std::uint64_t want = buf["byteLength"].get<std::uint64_t>();
      const std::string label = kind + ": buffer " + std::to_string(i);
      if (!buf.contains("uri") || !buf["uri"].is_string()) {
        if (binary && want > bin_size) {
          throw Error(ErrorCode::Truncated,
                      label + " has byteLength " + std::to_string(want) + ", but the BIN chunk " +
                          "holds " + std::to_string(bin_size) + " bytes",
                      where);
        }
        continue;
      }
      const std::string uri = buf["uri"].get<std::string>();
      if (uri.compare(0, 5, "data:") == 0) {
        const auto comma = uri.find(',');
        if (comma == std::string::npos ||
            uri.compare(comma >= 7 ? comma - 7 : 0, 7, ";base64") != 0) {
          throw Error(ErrorCode::BadHeader, label + ": the data URI is not base64", where);
        }
        const std::string_view data = std::string_view(uri).substr(comma + 1);
        if (const std::string problem = base64_problem(data); !problem.empty()) {
          throw Error(ErrorCode::BadHeader,
                      label + ": its data URI is not valid base64: " + problem, where);
        }
        const std::size_t have = base64_decoded_size(data);
        if (have < want) {
          throw Error(ErrorCode::Truncated,
                      label + " has byteLength " + std::to_string(want) +
                          ", but its data URI holds " + std::to_string(have) + " bytes",
                      where);
        }
        if (have > want) {
          throw Error(ErrorCode::BadHeader,
                      label + " has byteLength " + std::to_string(want) +
                          ", but its data URI holds " + std::to_string(have) + " bytes",
                      where);
        }
        continue;
      }
      check_external_uri(uri, base_dir, label, where);
      const std::filesystem::path path = std::filesystem::path(base_dir) / percent_decode(uri);
      std::error_code ec;
      if (!std::filesystem::is_regular_file(path, ec)) {
        throw Error(ErrorCode::Io,
                    label + ": cannot open the external file " + quote_token(uri) + " in '" +
                        base_dir + "'",
                    where);
      }
      const std::uint64_t have = std::filesystem::file_size(path, ec);
      if (!ec && have != want) {
        throw Error(have < want ? ErrorCode::Truncated : ErrorCode::BadHeader,
                    label + " has byteLength " + std::to_string(want) + ", but the external file " +
                        quote_token(uri) + " has " + std::to_string(have) + " bytes",
                    where);
      }
    }
  }
  throw Error(ErrorCode::BadHeader,
              kind + ": " + clip_text(err.empty() ? "cannot parse the file" : err), where);
}

// ---------------------------------------------------------------------------------------------
// Reader: accessors
// ---------------------------------------------------------------------------------------------

/// A checked view of an accessor's elements: element i starts at data + i * stride, or the
/// accessor has no buffer view (data == nullptr: all zeros, unless sparse values replace some).
struct AccessorView {
  const unsigned char* data = nullptr;
  std::size_t stride = 0;
  std::size_t count = 0;
  int component_type = 0;
  std::size_t components = 0;
  std::int64_t file_offset = -1;  ///< byte offset of element 0 in the GLB file, or -1
};

/// Everything needed to check accessors and to say where they are.
struct ReadContext {
  const tinygltf::Model& model;
  const std::string& name;
  const ReadOptions& options;
  std::size_t glb_bin_begin = 0;  ///< file offset of the GLB BIN chunk data (0: none)
  std::size_t input_bytes = 0;    ///< size of the parsed data, bounds what costs no bytes

  [[noreturn]] void fail(ErrorCode code, const std::string& message) const {
    throw Error(code, message, Location{name});
  }
};

/// Checks that `count` elements of `element_size` bytes at `offset` with `stride` fit in buffer
/// view `view_index`, and that the view fits in its buffer; returns a pointer to the first one.
const unsigned char* checked_range(const ReadContext& ctx, const std::string& what, int view_index,
                                   std::size_t offset, std::size_t stride, std::size_t count,
                                   std::size_t element_size, std::int64_t* file_offset) {
  const auto& m = ctx.model;
  if (view_index < 0 || static_cast<std::size_t>(view_index) >= m.bufferViews.size()) {
    ctx.fail(ErrorCode::BadHeader, what + " refers to bufferView " + std::to_string(view_index) +
                                       ", which does not exist (" +
                                       std::to_string(m.bufferViews.size()) + " bufferViews)");
  }
  const tinygltf::BufferView& view = m.bufferViews[static_cast<std::size_t>(view_index)];
  const std::string view_label = "bufferView " + std::to_string(view_index);
  if (view.buffer < 0 || static_cast<std::size_t>(view.buffer) >= m.buffers.size()) {
    ctx.fail(ErrorCode::BadHeader, view_label + " refers to buffer " + std::to_string(view.buffer) +
                                       ", which does not exist (" +
                                       std::to_string(m.buffers.size()) + " buffers)");
  }
  const tinygltf::Buffer& buffer = m.buffers[static_cast<std::size_t>(view.buffer)];
  if (view.byteOffset > buffer.data.size() ||
      view.byteLength > buffer.data.size() - view.byteOffset) {
    ctx.fail(ErrorCode::Truncated, view_label + " spans bytes [" + std::to_string(view.byteOffset) +
                                       ", " + std::to_string(view.byteOffset + view.byteLength) +
                                       ") of buffer " + std::to_string(view.buffer) +
                                       ", which has only " + std::to_string(buffer.data.size()) +
                                       " bytes");
  }
  if (count > 0) {
    // The last element ends at offset + stride * (count - 1) + element_size; computed without
    // overflow since each step is checked against the view's length first.
    const std::size_t length = view.byteLength;
    const bool fits = offset <= length && element_size <= length - offset &&
                      (count - 1) <= (length - offset - element_size) / stride;
    if (!fits) {
      ctx.fail(ErrorCode::Truncated, what + " needs " + std::to_string(count) + " elements of " +
                                         std::to_string(element_size) + " bytes (stride " +
                                         std::to_string(stride) + ") from byte " +
                                         std::to_string(offset) + " of " + view_label +
                                         ", which has " + std::to_string(length) + " bytes");
    }
  }
  *file_offset = -1;
  if (ctx.glb_bin_begin > 0 && buffer.uri.empty()) {
    *file_offset = static_cast<std::int64_t>(ctx.glb_bin_begin + view.byteOffset + offset);
  }
  return buffer.data.data() + view.byteOffset + offset;
}

/// Checks accessor `index` for use as `what` (type, component types, counts, ranges); its count
/// may be at most `limit` (`limit_name` names that limit).
AccessorView checked_accessor(const ReadContext& ctx, const std::string& what, int index, int type,
                              std::initializer_list<int> component_types, std::int64_t limit,
                              const char* limit_name) {
  const auto& m = ctx.model;
  if (index < 0 || static_cast<std::size_t>(index) >= m.accessors.size()) {
    ctx.fail(ErrorCode::BadHeader, what + " refers to accessor " + std::to_string(index) +
                                       ", which does not exist (" +
                                       std::to_string(m.accessors.size()) + " accessors)");
  }
  const tinygltf::Accessor& acc = m.accessors[static_cast<std::size_t>(index)];
  const std::string label = what + " (accessor " + std::to_string(index) + ")";
  if (acc.type != type) {
    ctx.fail(ErrorCode::BadHeader,
             label + " has type " + type_name(acc.type) + ", expected " + type_name(type));
  }
  if (std::find(component_types.begin(), component_types.end(), acc.componentType) ==
      component_types.end()) {
    ctx.fail(ErrorCode::BadHeader, label + " has componentType " +
                                       std::to_string(acc.componentType) +
                                       ", which is not supported here");
  }
  if (acc.count > static_cast<std::uint64_t>(std::max<std::int64_t>(0, limit))) {
    ctx.fail(ErrorCode::TooLarge, label + " has " + std::to_string(acc.count) +
                                      " elements, over the limit of " + std::to_string(limit) +
                                      " " + limit_name);
  }
  AccessorView v;
  v.count = acc.count;
  v.component_type = acc.componentType;
  v.components = component_count(type);
  const std::size_t element = v.components * component_size(acc.componentType);
  if (acc.bufferView >= 0) {
    if (static_cast<std::size_t>(acc.bufferView) >= m.bufferViews.size()) {
      ctx.fail(ErrorCode::BadHeader, label + " refers to bufferView " +
                                         std::to_string(acc.bufferView) +
                                         ", which does not exist (" +
                                         std::to_string(m.bufferViews.size()) + " bufferViews)");
    }
    const tinygltf::BufferView& view = m.bufferViews[static_cast<std::size_t>(acc.bufferView)];
    v.stride = view.byteStride != 0 ? view.byteStride : element;
    if (v.stride < element) {
      ctx.fail(ErrorCode::BadHeader, label + ": bufferView " + std::to_string(acc.bufferView) +
                                         " has byteStride " + std::to_string(view.byteStride) +
                                         ", less than the element size " + std::to_string(element));
    }
    v.data = checked_range(ctx, label, acc.bufferView, acc.byteOffset, v.stride, v.count, element,
                           &v.file_offset);
  } else if (!acc.sparse.isSparse) {
    ctx.fail(ErrorCode::BadHeader, label + " has no bufferView and is not sparse");
  } else if (acc.count > ctx.input_bytes) {
    // Zeros cost no bytes in the file: bound them by its size before allocating.
    ctx.fail(ErrorCode::TooLarge, label + " has no bufferView and " + std::to_string(acc.count) +
                                      " elements, more than the " +
                                      std::to_string(ctx.input_bytes) + " bytes of the file");
  }
  return v;
}

/// Reads component k of element i of a checked view as a double.
double read_component(const AccessorView& v, std::size_t i, std::size_t k) {
  if (v.data == nullptr) return 0.0;
  const unsigned char* p = v.data + i * v.stride + k * component_size(v.component_type);
  switch (v.component_type) {
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
      return *p;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
      return get_le<std::uint16_t>(p);
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
      return get_le<std::uint32_t>(p);
    case TINYGLTF_COMPONENT_TYPE_FLOAT:
      return get_le<float>(p);
    default:
      return 0.0;  // not reached: component types are checked
  }
}

/// The element values of accessor `index` (count × components, as T: every value of the allowed
/// component types must fit T exactly), sparse substitution applied. `source`, when given,
/// receives each element's byte offset in the file (or is left empty).
template <typename T>
std::vector<T> read_accessor(const ReadContext& ctx, const std::string& what, int index, int type,
                             std::initializer_list<int> component_types, std::int64_t limit,
                             const char* limit_name, std::vector<std::int64_t>* source) {
  const AccessorView v =
      checked_accessor(ctx, what, index, type, component_types, limit, limit_name);
  std::vector<T> out(v.count * v.components);
  for (std::size_t i = 0; i < v.count; ++i) {
    for (std::size_t k = 0; k < v.components; ++k) {
      out[i * v.components + k] = static_cast<T>(read_component(v, i, k));
    }
  }
  if (source) {
    source->clear();
    if (v.file_offset >= 0) {
      source->resize(v.count);
      for (std::size_t i = 0; i < v.count; ++i) {
        (*source)[i] = v.file_offset + static_cast<std::int64_t>(i * v.stride);
      }
    }
  }
  const tinygltf::Accessor& acc = ctx.model.accessors[static_cast<std::size_t>(index)];
  if (!acc.sparse.isSparse) return out;

  // Sparse: `count` indices (strictly increasing, < v.count) and as many replacement values.
  if (source) source->clear();  // replaced values live elsewhere: no per-element offsets
  const std::string label = what + " (sparse accessor " + std::to_string(index) + ")";
  const auto& sp = acc.sparse;
  if (sp.count < 1 || static_cast<std::size_t>(sp.count) > v.count) {
    ctx.fail(ErrorCode::BadHeader, label + " has sparse count " + std::to_string(sp.count) +
                                       ", outside [1, " + std::to_string(v.count) + "]");
  }
  if (sp.indices.byteOffset < 0 || sp.values.byteOffset < 0) {
    ctx.fail(ErrorCode::BadHeader, label + " has a negative sparse byteOffset");
  }
  const std::size_t isize = component_size(sp.indices.componentType);
  if (sp.indices.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE &&
      sp.indices.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
      sp.indices.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT) {
    ctx.fail(ErrorCode::BadHeader,
             label + " has sparse index componentType " + std::to_string(sp.indices.componentType));
  }
  const std::size_t n = static_cast<std::size_t>(sp.count);
  std::int64_t unused = 0;
  const unsigned char* ip =
      checked_range(ctx, label + " indices", sp.indices.bufferView,
                    static_cast<std::size_t>(sp.indices.byteOffset), isize, n, isize, &unused);
  const std::size_t element = v.components * component_size(v.component_type);
  AccessorView values = v;
  values.stride = element;
  values.count = n;
  values.data =
      checked_range(ctx, label + " values", sp.values.bufferView,
                    static_cast<std::size_t>(sp.values.byteOffset), element, n, element, &unused);
  std::uint64_t previous = 0;
  for (std::size_t j = 0; j < n; ++j) {
    const unsigned char* p = ip + j * isize;
    const std::uint64_t target = isize == 1   ? *p
                                 : isize == 2 ? get_le<std::uint16_t>(p)
                                              : get_le<std::uint32_t>(p);
    if (target >= v.count || (j > 0 && target <= previous)) {
      throw Error(ErrorCode::BadIndex,
                  label + ": sparse index " + std::to_string(j) + " is " + std::to_string(target) +
                      (target >= v.count ? ", not below the count " + std::to_string(v.count)
                                         : ", not above the previous one"),
                  Location{ctx.name});
    }
    previous = target;
    for (std::size_t k = 0; k < v.components; ++k) {
      out[target * v.components + k] = static_cast<T>(read_component(values, j, k));
    }
  }
  return out;
}

// ---------------------------------------------------------------------------------------------
// Reader: nodes and primitives
// ---------------------------------------------------------------------------------------------

/// The local transform of a node (matrix, or T·R·S), checked.
Eigen::Matrix4d local_transform(const ReadContext& ctx, const tinygltf::Node& node, int index) {
  const std::string label = "node " + std::to_string(index);
  auto check = [&](const std::vector<double>& values, std::size_t size, const char* field) {
    if (!values.empty() && values.size() != size) {
      ctx.fail(ErrorCode::BadHeader, label + ": '" + field + "' has " +
                                         std::to_string(values.size()) + " numbers, not " +
                                         std::to_string(size));
    }
    for (double x : values) {
      if (!std::isfinite(x))
        ctx.fail(ErrorCode::BadHeader, label + ": '" + field + "' is not finite");
    }
  };
  check(node.matrix, 16, "matrix");
  check(node.translation, 3, "translation");
  check(node.rotation, 4, "rotation");
  check(node.scale, 3, "scale");
  Eigen::Matrix4d M = Eigen::Matrix4d::Identity();
  // (tinygltf drops translation/rotation/scale when a node also has a matrix.)
  if (!node.matrix.empty()) {
    for (int c = 0; c < 4; ++c) {
      for (int r = 0; r < 4; ++r) M(r, c) = node.matrix[static_cast<std::size_t>(c * 4 + r)];
    }
    return M;
  }
  if (!node.scale.empty()) {
    M = Eigen::Vector4d(node.scale[0], node.scale[1], node.scale[2], 1.0).asDiagonal();
  }
  if (!node.rotation.empty()) {
    // glTF stores (x, y, z, w); Eigen's constructor takes (w, x, y, z).
    Eigen::Quaterniond q(node.rotation[3], node.rotation[0], node.rotation[1], node.rotation[2]);
    if (q.norm() == 0)
      ctx.fail(ErrorCode::BadHeader, label + ": 'rotation' is the zero quaternion");
    q.normalize();
    Eigen::Matrix4d R = Eigen::Matrix4d::Identity();
    R.topLeftCorner<3, 3>() = q.toRotationMatrix();
    M = R * M;
  }
  if (!node.translation.empty()) {
    Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
    T.topRightCorner<3, 1>() =
        Eigen::Vector3d(node.translation[0], node.translation[1], node.translation[2]);
    M = T * M;
  }
  return M;
}

/// Reserves room for `size` elements, at least doubling (so that many primitives stay linear).
template <typename T>
void grow(std::vector<T>& v, std::size_t size) {
  if (v.capacity() < size) v.reserve(std::max(size, 2 * v.capacity()));
}

/// The triangles and vertices a mesh adds each time a node draws it, from its accessors' counts
/// (nothing decoded; an accessor that does not exist counts 0, for the reader to refuse).
struct MeshSize {
  std::uint64_t triangles = 0, vertices = 0;
};
MeshSize mesh_size(const tinygltf::Model& model, int mesh_index) {
  MeshSize size;
  const auto count_of = [&](int accessor) -> std::uint64_t {
    if (accessor < 0 || static_cast<std::size_t>(accessor) >= model.accessors.size()) return 0;
    return model.accessors[static_cast<std::size_t>(accessor)].count;
  };
  for (const tinygltf::Primitive& prim :
       model.meshes[static_cast<std::size_t>(mesh_index)].primitives) {
    const int mode = prim.mode;
    if (mode != TINYGLTF_MODE_TRIANGLES && mode != TINYGLTF_MODE_TRIANGLE_STRIP &&
        mode != TINYGLTF_MODE_TRIANGLE_FAN) {
      continue;
    }
    const auto pos = prim.attributes.find("POSITION");
    const std::uint64_t nv = pos == prim.attributes.end() ? 0 : count_of(pos->second);
    const std::uint64_t n = prim.indices >= 0 ? count_of(prim.indices) : nv;
    size.vertices += nv;
    size.triangles += mode == TINYGLTF_MODE_TRIANGLES ? n / 3 : n >= 3 ? n - 2 : 0;
  }
  return size;
}

/// a + b, or UINT64_MAX when that overflows.
std::uint64_t saturating_add(std::uint64_t a, std::uint64_t b) {
  return a > UINT64_MAX - b ? UINT64_MAX : a + b;
}

/// Refuses a scene that draws a mesh at several nodes (each a copy of the mesh) whose nodes add
/// up to more triangles, corners or vertices than the limits, before any accessor is decoded: a
/// small file can draw one mesh at hundreds of thousands of nodes. `instance_meshes` holds the
/// mesh of each node that has one.
/// \throw Error(TooLarge) naming the node count and the totals.
void check_instanced_size(const tinygltf::Model& model, const std::vector<int>& instance_meshes,
                          const std::string& name, const ReadOptions& options) {
  std::vector<MeshSize> sizes(model.meshes.size());
  std::vector<char> known(model.meshes.size(), 0);
  std::uint64_t triangles = 0, vertices = 0;
  bool copies = false;  // some mesh drawn by two nodes or more
  for (const int m : instance_meshes) {
    const auto i = static_cast<std::size_t>(m);
    if (!known[i]) {
      sizes[i] = mesh_size(model, m);
      known[i] = 1;
    } else {
      copies = true;
    }
    triangles = saturating_add(triangles, sizes[i].triangles);
    vertices = saturating_add(vertices, sizes[i].vertices);
  }
  // Without copies the elements are those of the file's own accessors, which the reader bounds
  // one by one as it decodes them (with messages naming the accessor).
  if (!copies) return;
  const std::string scene = "glTF: the scene's " + std::to_string(instance_meshes.size()) +
                            " node(s) with a mesh (a mesh counts once per node that draws it) "
                            "hold ";
  const auto over = [](std::uint64_t total, std::int64_t limit) {
    return limit >= 0 && total > static_cast<std::uint64_t>(limit);
  };
  if (over(triangles, options.max_faces)) {
    throw Error(ErrorCode::TooLarge,
                scene + std::to_string(triangles) + " triangles in all, over the limit of " +
                    std::to_string(options.max_faces) + " faces (--max-faces)",
                Location{name});
  }
  if (triangles <= UINT64_MAX / 3 && over(3 * triangles, options.max_corners)) {
    throw Error(ErrorCode::TooLarge,
                scene + std::to_string(3 * triangles) + " face corners in all, over the limit of " +
                    std::to_string(options.max_corners) + " corners",
                Location{name});
  }
  const std::int64_t max_v = std::min<std::int64_t>(options.max_vertices, INT32_MAX);
  if (over(vertices, max_v)) {
    throw Error(ErrorCode::TooLarge,
                scene + std::to_string(vertices) + " vertices in all, over the limit of " +
                    std::to_string(max_v) + " vertices (--max-vertices)",
                Location{name});
  }
}

/// One primitive, with its world transform, appended to the soup.
struct PrimitiveReader {
  const ReadContext& ctx;
  PolygonSoup& soup;
  bool sources = true;          ///< false once an element has no file offset
  std::int64_t skipped = 0;     ///< point and line primitives
  std::int64_t degenerate = 0;  ///< strip/fan primitives with fewer than 3 vertices

  void add(int mesh_index, int primitive_index, const Eigen::Matrix4d& world, bool identity) {
    const tinygltf::Primitive& prim = ctx.model.meshes[static_cast<std::size_t>(mesh_index)]
                                          .primitives[static_cast<std::size_t>(primitive_index)];
    const std::string label =
        "mesh " + std::to_string(mesh_index) + " primitive " + std::to_string(primitive_index);
    const int mode = prim.mode;
    if (mode >= TINYGLTF_MODE_POINTS && mode <= TINYGLTF_MODE_LINE_STRIP) {
      ++skipped;
      return;
    }
    if (mode != TINYGLTF_MODE_TRIANGLES && mode != TINYGLTF_MODE_TRIANGLE_STRIP &&
        mode != TINYGLTF_MODE_TRIANGLE_FAN) {
      ctx.fail(ErrorCode::BadHeader, label + " has mode " + std::to_string(mode) +
                                         ", which is not a glTF primitive mode");
    }
    const auto pos_it = prim.attributes.find("POSITION");
    if (pos_it == prim.attributes.end()) {
      ctx.fail(ErrorCode::BadHeader, label + " has no POSITION attribute");
    }
    std::vector<std::int64_t> vsource;
    const std::vector<double> P =
        read_accessor<double>(ctx, label + " POSITION", pos_it->second, TINYGLTF_TYPE_VEC3,
                              {TINYGLTF_COMPONENT_TYPE_FLOAT}, ctx.options.max_vertices, "vertices",
                              sources ? &vsource : nullptr);
    const std::size_t nv = P.size() / 3;

    // The corner list: the indices, or 0..nv-1.
    std::vector<std::uint32_t> corners;
    std::vector<std::int64_t> csource;
    if (prim.indices >= 0) {
      const std::string what = label + " indices";
      corners = read_accessor<std::uint32_t>(
          ctx, what, prim.indices, TINYGLTF_TYPE_SCALAR,
          {TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT,
           TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT},
          ctx.options.max_corners, "face corners", sources ? &csource : nullptr);
      for (std::size_t i = 0; i < corners.size(); ++i) {
        if (corners[i] >= nv) {
          throw Error(ErrorCode::BadIndex,
                      what + " (accessor " + std::to_string(prim.indices) + "): index " +
                          std::to_string(i) + " is " + std::to_string(corners[i]) +
                          ", but POSITION has " + std::to_string(nv) + " vertices",
                      Location{ctx.name, -1, csource.empty() ? -1 : csource[i]});
        }
      }
    } else {
      corners.resize(nv);
      for (std::size_t i = 0; i < nv; ++i) corners[i] = static_cast<std::uint32_t>(i);
      csource = vsource;
    }
    if (sources && (vsource.size() != nv || csource.size() != corners.size())) sources = false;

    // The number of triangles, from the mode.
    const std::size_t n = corners.size();
    std::size_t triangles = 0;
    if (mode == TINYGLTF_MODE_TRIANGLES) {
      if (n % 3 != 0) {
        ctx.fail(ErrorCode::BadHeader, label + " has " + std::to_string(n) +
                                           " corners, not a multiple of 3 for TRIANGLES");
      }
      triangles = n / 3;
    } else if (n < 3) {
      ++degenerate;
    } else {
      triangles = n - 2;
    }

    const std::int64_t base = soup.vertex_count();
    const std::int64_t total_v = base + static_cast<std::int64_t>(nv);
    const std::int64_t total_f = soup.face_count() + static_cast<std::int64_t>(triangles);
    const std::int64_t max_v = std::min<std::int64_t>(ctx.options.max_vertices, INT32_MAX);
    if (total_v > max_v) {
      ctx.fail(ErrorCode::TooLarge, "the scene has over " + std::to_string(max_v) +
                                        " vertices (the limit), at " + label);
    }
    if (total_f > ctx.options.max_faces) {
      ctx.fail(ErrorCode::TooLarge, "the scene has over " + std::to_string(ctx.options.max_faces) +
                                        " faces (the limit), at " + label);
    }
    if (3 * total_f > ctx.options.max_corners) {
      ctx.fail(ErrorCode::TooLarge, "the scene has over " +
                                        std::to_string(ctx.options.max_corners) +
                                        " face corners (the limit), at " + label);
    }
    if (triangles > 0 && ctx.options.max_face_corners < 3) {
      ctx.fail(ErrorCode::TooLarge, "glTF faces are triangles, over the limit of " +
                                        std::to_string(ctx.options.max_face_corners) +
                                        " corners for one polygon");
    }
    // A mirroring transform turns the winding around: flip it back so outward stays outward.
    const bool flip = !identity && world.topLeftCorner<3, 3>().determinant() < 0;
    grow(soup.positions, static_cast<std::size_t>(total_v));
    for (std::size_t v = 0; v < nv; ++v) {
      const Eigen::Vector3d p(P[3 * v], P[3 * v + 1], P[3 * v + 2]);
      if (identity) {
        soup.positions.push_back({p.x(), p.y(), p.z()});
      } else {
        const Eigen::Vector3d q = world.topLeftCorner<3, 3>() * p + world.topRightCorner<3, 1>();
        soup.positions.push_back({q.x(), q.y(), q.z()});
      }
    }
    grow(soup.indices, soup.indices.size() + 3 * triangles);
    grow(soup.offsets, soup.offsets.size() + triangles);
    if (sources) grow(soup.face_source, soup.face_source.size() + triangles);
    // Triangle t as positions (a, b, c) in `corners`; glTF 2.0 §3.7.2.1 defines strips as
    // (v_t, v_{t+1+t%2}, v_{t+2-t%2}) and fans as (v_{t+1}, v_{t+2}, v_0).
    for (std::size_t t = 0; t < triangles; ++t) {
      std::size_t a = 3 * t, b = 3 * t + 1, c = 3 * t + 2;
      if (mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
        a = t, b = t + 1 + t % 2, c = t + 2 - t % 2;
      } else if (mode == TINYGLTF_MODE_TRIANGLE_FAN) {
        a = t + 1, b = t + 2, c = 0;
      }
      std::int32_t face[3] = {static_cast<std::int32_t>(base + corners[a]),
                              static_cast<std::int32_t>(base + corners[b]),
                              static_cast<std::int32_t>(base + corners[c])};
      if (flip) std::swap(face[1], face[2]);
      soup.add_face(face, 3);
      if (sources) soup.face_source.push_back(csource[a]);
    }
    if (sources)
      soup.vertex_source.insert(soup.vertex_source.end(), vsource.begin(), vsource.end());
  }
};

}  // namespace

PolygonSoup parse_gltf(std::string_view bytes, bool binary, const std::string& name,
                       const ReadOptions& options, const std::string& base_dir) {
  if (bytes.size() > options.max_file_bytes || bytes.size() >= (std::uint64_t{1} << 32)) {
    throw Error(ErrorCode::TooLarge,
                "glTF data of " + std::to_string(bytes.size()) +
                    " bytes is over the limit (and tinygltf takes at most 4 GiB)",
                Location{name});
  }
  GlbLayout glb;
  if (binary) glb = check_glb_layout(bytes, name);
  const std::string kind = binary ? "GLB" : "glTF";
  const std::string_view json = binary ? bytes.substr(glb.json_begin, glb.json_size) : bytes;
  check_json_depth(json, binary ? glb.json_begin : 0, kind, name);

  FsContext fs_ctx{base_dir, options.max_file_bytes};
  tinygltf::TinyGLTF loader;
  loader.SetImageLoader(&ignore_image, nullptr);
  loader.SetFsCallbacks(tinygltf::FsCallbacks{&fs_file_exists, &fs_expand_path, &fs_read_file,
                                              &fs_write_file, &fs_ctx});
  tinygltf::Model model;
  std::string err;
  std::string warn;
  const bool ok =
      binary ? loader.LoadBinaryFromMemory(&model, &err, &warn,
                                           reinterpret_cast<const unsigned char*>(bytes.data()),
                                           static_cast<unsigned int>(glb.length), base_dir)
             : loader.LoadASCIIFromString(&model, &err, &warn, bytes.data(),
                                          static_cast<unsigned int>(bytes.size()), base_dir);
  if (!ok) throw_load_failure(json, binary, glb.bin_size, base_dir, name, err);
  check_asset_version(model.asset.version, kind, name);
  // The file callbacks kept every read inside base_dir; an absolute URI is refused even when the
  // file it names from there exists.
  // tinygltf also stops decoding base64 at the first '=' and ignores what follows: a data URI
  // that is not valid base64 throughout is refused here.
  for (std::size_t i = 0; i < model.buffers.size(); ++i) {
    const std::string& uri = model.buffers[i].uri;
    const std::string label = kind + ": buffer " + std::to_string(i);
    if (uri.compare(0, 5, "data:") == 0) {
      const auto comma = uri.find(',');
      const std::string problem = comma == std::string::npos
                                      ? "it has no ','"
                                      : base64_problem(std::string_view(uri).substr(comma + 1));
      if (!problem.empty()) {
        throw Error(ErrorCode::BadHeader, label + ": its data URI is not valid base64: " + problem,
                    Location{name});
      }
    } else if (!uri.empty()) {
      check_external_uri(uri, base_dir, label, Location{name});
    }
  }

  for (const std::string& ext : model.extensionsRequired) {
    if (ext == "KHR_draco_mesh_compression" || ext == "EXT_meshopt_compression" ||
        ext == "KHR_mesh_quantization") {
      throw Error(ErrorCode::BadHeader,
                  "glTF: the file requires the extension " + ext + ", which is not supported",
                  Location{name});
    }
  }

  PolygonSoup soup;
  soup.name = name;
  const ReadContext ctx{model, name, options, binary ? glb.bin_begin : 0, bytes.size()};
  PrimitiveReader reader{ctx, soup};

  // The root nodes: of the default scene, else scene 0, else every node that is nobody's child.
  std::vector<int> roots;
  const std::size_t node_count = model.nodes.size();
  if (!model.scenes.empty()) {
    int scene = model.defaultScene;
    if (scene >= static_cast<int>(model.scenes.size())) {
      throw Error(ErrorCode::BadHeader,
                  "glTF: the default scene " + std::to_string(scene) + " does not exist (" +
                      std::to_string(model.scenes.size()) + " scenes)",
                  Location{name});
    }
    if (scene < 0) scene = 0;
    roots = model.scenes[static_cast<std::size_t>(scene)].nodes;
  } else {
    std::vector<char> is_child(node_count, 0);
    for (const auto& node : model.nodes) {
      for (int c : node.children) {
        if (c >= 0 && static_cast<std::size_t>(c) < node_count)
          is_child[static_cast<std::size_t>(c)] = 1;
      }
    }
    for (std::size_t i = 0; i < node_count; ++i) {
      if (!is_child[i]) roots.push_back(static_cast<int>(i));
    }
  }

  // Depth-first over the node tree with an explicit stack; a node reached twice means a cycle
  // or a shared child, which glTF forbids (and which would otherwise loop forever).
  struct Item {
    int node;
    Eigen::Matrix4d parent;
    bool parent_identity;
  };
  struct Instance {
    int mesh;
    Eigen::Matrix4d world;
    bool identity;
  };
  std::vector<Instance> instances;  // the nodes with a mesh, in the order they are read
  std::vector<char> visited(node_count, 0);
  std::vector<Item> stack;
  for (auto it = roots.rbegin(); it != roots.rend(); ++it) {
    stack.push_back({*it, Eigen::Matrix4d::Identity(), true});
  }
  while (!stack.empty()) {
    const Item item = stack.back();
    stack.pop_back();
    if (item.node < 0 || static_cast<std::size_t>(item.node) >= node_count) {
      throw Error(ErrorCode::BadHeader,
                  "glTF: node " + std::to_string(item.node) + " does not exist (" +
                      std::to_string(node_count) + " nodes)",
                  Location{name});
    }
    if (visited[static_cast<std::size_t>(item.node)]) {
      throw Error(ErrorCode::BadHeader,
                  "glTF: node " + std::to_string(item.node) +
                      " is reached twice (a cycle, or a node with two parents)",
                  Location{name});
    }
    visited[static_cast<std::size_t>(item.node)] = 1;
    const tinygltf::Node& node = model.nodes[static_cast<std::size_t>(item.node)];
    const Eigen::Matrix4d local = local_transform(ctx, node, item.node);
    const bool local_identity = local == Eigen::Matrix4d::Identity();
    const Eigen::Matrix4d world =
        item.parent_identity ? local : Eigen::Matrix4d(item.parent * local);
    const bool identity = item.parent_identity && local_identity;
    if (node.mesh >= 0) {
      if (static_cast<std::size_t>(node.mesh) >= model.meshes.size()) {
        throw Error(ErrorCode::BadHeader,
                    "glTF: node " + std::to_string(item.node) + " refers to mesh " +
                        std::to_string(node.mesh) + ", which does not exist (" +
                        std::to_string(model.meshes.size()) + " meshes)",
                    Location{name});
      }
      instances.push_back({node.mesh, world, identity});
    }
    for (auto it = node.children.rbegin(); it != node.children.rend(); ++it) {
      stack.push_back({*it, world, identity});
    }
  }
  // Every instance copies its mesh: bound the whole scene by the limits before decoding any.
  {
    std::vector<int> meshes;
    meshes.reserve(instances.size());
    for (const Instance& in : instances) meshes.push_back(in.mesh);
    check_instanced_size(model, meshes, name, options);
  }
  for (const Instance& in : instances) {
    const auto& mesh = model.meshes[static_cast<std::size_t>(in.mesh)];
    for (std::size_t p = 0; p < mesh.primitives.size(); ++p) {
      reader.add(in.mesh, static_cast<int>(p), in.world, in.identity);
    }
  }

  if (soup.face_count() == 0) {
    throw Error(ErrorCode::Empty,
                "glTF: no triangles in the scene (" + std::to_string(model.meshes.size()) +
                    " meshes, " + std::to_string(reader.skipped) + " point/line primitives)",
                Location{name});
  }
  if (reader.sources && soup.vertex_source.size() == soup.positions.size()) {
    soup.source_kind = SourceKind::ByteOffset;
  } else {
    soup.vertex_source.clear();
    soup.face_source.clear();
  }
  if (reader.skipped > 0) {
    soup.warnings.push_back("glTF: skipped " + std::to_string(reader.skipped) +
                            " point/line primitive(s)");
  }
  if (reader.degenerate > 0) {
    soup.warnings.push_back("glTF: skipped " + std::to_string(reader.degenerate) +
                            " strip/fan primitive(s) with fewer than 3 vertices");
  }
  if (!warn.empty()) soup.warnings.push_back("glTF: " + clip_text(warn));
  return soup;
}

}  // namespace spheremorph::detail
