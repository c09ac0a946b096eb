// io_write.cpp: the OBJ, OFF, PLY and STL encoders behind encode_mesh (GLB is in glb_write.cpp).
//
// Every encoder checks that the faces index existing vertices before it reads a position, writes
// into one preallocated buffer (no streams, no locale), and formats doubles with std::to_chars,
// whose shortest form reads back to the same double.
#include <Eigen/Geometry>
#include <algorithm>
#include <bit>
#include <cfloat>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "io/readers.h"
#include "spheremorph/io/float32_range.h"

namespace spheremorph::detail {
namespace {

/// Room for the shortest form of any double ("-2.2250738585072014e-308" is 24 characters).
constexpr std::size_t kDoubleChars = 32;
/// Room for any 64-bit integer.
constexpr std::size_t kIntChars = 24;

/// The most characters one position line or one face line takes, keyword included.
constexpr std::size_t kPositionChars = 2 + 3 * (kDoubleChars + 1);
constexpr std::size_t kFaceChars = 2 + 3 * (kIntChars + 1);

/// Builds a large text through a small reused buffer, so that only the bytes actually written are
/// touched in the result (the upper bound is only reserved; touching memory is what costs).
class TextWriter {
 public:
  TextWriter(std::string& out, std::size_t upper_bound) : out_(out), buf_(kChunk) {
    out_.reserve(upper_bound);
  }
  /// A place for up to n (<= kChunk) characters; end it with commit().
  char* room(std::size_t n) {
    if (kChunk - used_ < n) flush();
    return buf_.data() + used_;
  }
  /// Marks the characters up to `end` (from the last room()) as written.
  void commit(const char* end) { used_ = static_cast<std::size_t>(end - buf_.data()); }
  /// Moves the buffered characters to the result.
  void flush() {
    out_.append(buf_.data(), used_);
    used_ = 0;
  }

 private:
  static constexpr std::size_t kChunk = std::size_t{1} << 18;
  std::string& out_;
  std::vector<char> buf_;
  std::size_t used_ = 0;
};

/// Writes the shortest round-trip form of x at p; returns the end.
char* put_double(char* p, double x) { return std::to_chars(p, p + kDoubleChars, x).ptr; }

/// Writes the decimal form of i at p; returns the end.
char* put_int(char* p, std::int64_t i) { return std::to_chars(p, p + kIntChars, i).ptr; }

/// Writes "x y z\n" for vertex v at p; returns the end.
char* put_position(char* p, const Mesh& mesh, Eigen::Index v) {
  p = put_double(p, mesh.V(v, 0));
  *p++ = ' ';
  p = put_double(p, mesh.V(v, 1));
  *p++ = ' ';
  p = put_double(p, mesh.V(v, 2));
  *p++ = '\n';
  return p;
}

/// Writes the three corners of face f, each plus `base`, separated by spaces, then '\n'.
char* put_face(char* p, const Mesh& mesh, Eigen::Index f, std::int64_t base) {
  for (int k = 0; k < 3; ++k) {
    *p++ = ' ';
    p = put_int(p, std::int64_t{mesh.F(f, k)} + base);
  }
  *p++ = '\n';
  return p;
}

/// Copies the little-endian bytes of a trivially copyable value to p; returns the end.
template <typename T>
char* put_le(char* p, T value) {
  unsigned char b[sizeof(T)];
  std::memcpy(b, &value, sizeof(T));
  if constexpr (std::endian::native == std::endian::big) {
    for (std::size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(b[i], b[sizeof(T) - 1 - i]);
  }
  std::memcpy(p, b, sizeof(T));
  return p + sizeof(T);
}

}  // namespace

/// Checks that every face corner indexes a vertex of the mesh.
/// \throw Error(InvalidArgument) naming the first bad face and corner.
void check_faces(const Mesh& mesh, const char* format) {
  const Eigen::Index nv = mesh.V.rows();
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f) {
    for (int k = 0; k < 3; ++k) {
      const std::int64_t i = mesh.F(f, k);
      if (i < 0 || i >= nv) {
        throw Error(ErrorCode::InvalidArgument,
                    std::string("cannot write ") + format + ": face " + std::to_string(f) +
                        " corner " + std::to_string(k) + " has vertex index " + std::to_string(i) +
                        ", outside [0, " + std::to_string(nv) + ")");
      }
    }
  }
}

/// The float32 positions of a mesh, for the formats that store float32.
/// \throw Error(OutOfRange) when the finite coordinates do not fit a float32 output
/// (check_float32_range), Error(NonFinite) naming the vertex when a coordinate is NaN or
/// infinite.
std::vector<float> float_positions(const Mesh& mesh, const char* format) {
  check_float32_range(mesh.V, std::string("cannot write ") + format);
  std::vector<float> out(static_cast<std::size_t>(mesh.V.rows()) * 3);
  for (Eigen::Index v = 0; v < mesh.V.rows(); ++v) {
    for (int k = 0; k < 3; ++k) {
      const double x = mesh.V(v, k);
      if (!(std::fabs(x) <= static_cast<double>(FLT_MAX))) {
        char buf[kDoubleChars];
        const std::string text(buf, put_double(buf, x));
        throw Error(ErrorCode::NonFinite, std::string("cannot write ") + format + ": vertex " +
                                              std::to_string(v) + " has coordinate " + text +
                                              ", which is not a finite float32");
      }
      out[static_cast<std::size_t>(v) * 3 + k] = static_cast<float>(x);
    }
  }
  return out;
}

std::string encode_obj(const Mesh& mesh) {
  check_faces(mesh, "OBJ");
  std::string out;
  TextWriter w(out, 16 + static_cast<std::size_t>(mesh.V.rows()) * kPositionChars +
                        static_cast<std::size_t>(mesh.F.rows()) * kFaceChars);
  char* p = w.room(16);
  std::memcpy(p, "# spheremorph\n", 14);
  w.commit(p + 14);
  for (Eigen::Index v = 0; v < mesh.V.rows(); ++v) {
    p = w.room(kPositionChars);
    *p++ = 'v';
    *p++ = ' ';
    w.commit(put_position(p, mesh, v));
  }
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f) {
    p = w.room(kFaceChars);
    *p++ = 'f';
    w.commit(put_face(p, mesh, f, 1));
  }
  w.flush();
  return out;
}

std::string encode_off(const Mesh& mesh) {
  check_faces(mesh, "OFF");
  std::string out;
  TextWriter w(out, 64 + static_cast<std::size_t>(mesh.V.rows()) * kPositionChars +
                        static_cast<std::size_t>(mesh.F.rows()) * kFaceChars);
  char* p = w.room(64);
  std::memcpy(p, "OFF\n", 4);
  p = put_int(p + 4, mesh.V.rows());
  *p++ = ' ';
  p = put_int(p, mesh.F.rows());
  std::memcpy(p, " 0\n", 3);
  w.commit(p + 3);
  for (Eigen::Index v = 0; v < mesh.V.rows(); ++v) {
    w.commit(put_position(w.room(kPositionChars), mesh, v));
  }
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f) {
    p = w.room(kFaceChars);
    *p++ = '3';
    w.commit(put_face(p, mesh, f, 0));
  }
  w.flush();
  return out;
}

std::string encode_ply(const Mesh& mesh) { return spheremorph::encode_ply(mesh, {}); }

std::string encode_stl(const Mesh& mesh) {
  check_faces(mesh, "STL");
  if (mesh.F.rows() > static_cast<Eigen::Index>(UINT32_MAX)) {
    throw Error(ErrorCode::InvalidArgument, "cannot write STL: " + std::to_string(mesh.F.rows()) +
                                                " faces, more than a binary STL can count");
  }
  const std::vector<float> P = float_positions(mesh, "STL");
  const std::size_t nf = static_cast<std::size_t>(mesh.F.rows());
  std::string out(84 + nf * 50, '\0');
  // The header must not start with "solid", or other readers may take the file for ASCII STL.
  static constexpr std::string_view kHeader = "binary STL written by spheremorph";
  std::memcpy(out.data(), kHeader.data(), kHeader.size());
  char* p = put_le<std::uint32_t>(out.data() + 80, static_cast<std::uint32_t>(nf));
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f) {
    // The facet normal from the double positions: unit length, or zero for a degenerate facet.
    const Eigen::RowVector3d a = mesh.V.row(mesh.F(f, 0));
    const Eigen::RowVector3d n = (mesh.V.row(mesh.F(f, 1)) - a).cross(mesh.V.row(mesh.F(f, 2)) - a);
    const double len = n.norm();
    const bool usable = len > 0 && std::isfinite(len);
    for (int k = 0; k < 3; ++k)
      p = put_le<float>(p, usable ? static_cast<float>(n(k) / len) : 0.0f);
    for (int c = 0; c < 3; ++c) {
      const std::size_t v = static_cast<std::size_t>(mesh.F(f, c));
      for (int k = 0; k < 3; ++k) p = put_le<float>(p, P[v * 3 + k]);
    }
    p = put_le<std::uint16_t>(p, 0);
  }
  return out;
}

}  // namespace spheremorph::detail

namespace spheremorph {

std::uint64_t obj_bytes_bound(std::int64_t vertices, std::int64_t faces) {
  // The longest shortest form of a double is 24 characters ("-2.2250738585072014e-308"); a
  // 1-based index of an int32 row has at most 10 digits.
  constexpr std::uint64_t kVertexLine = 2 + 3 * 24 + 2 + 1;  // "v x y z\n"
  constexpr std::uint64_t kFaceLine = 1 + 3 * (1 + 10) + 1;  // "f a b c\n"
  return 14 + static_cast<std::uint64_t>(std::max<std::int64_t>(vertices, 0)) * kVertexLine +
         static_cast<std::uint64_t>(std::max<std::int64_t>(faces, 0)) * kFaceLine;
}

std::string encode_ply(const Mesh& mesh, const PlyVertexProperties& properties) {
  detail::check_faces(mesh, "PLY");
  const Eigen::Index nv = mesh.V.rows();
  auto check_name = [&](const std::string& name, Eigen::Index rows) {
    if (name.empty() || name.find_first_of(" \t\r\n") != std::string::npos) {
      throw Error(ErrorCode::InvalidArgument,
                  "PLY property name '" + name + "' is empty or holds white space");
    }
    if (rows != nv) {
      throw Error(ErrorCode::InvalidArgument, "PLY property " + name + " has " +
                                                  std::to_string(rows) + " values for " +
                                                  std::to_string(nv) + " vertices");
    }
  };
  std::string header =
      "ply\nformat binary_little_endian 1.0\ncomment spheremorph\nelement vertex " +
      std::to_string(nv) + "\nproperty double x\nproperty double y\nproperty double z\n";
  std::size_t per_vertex = 24;
  for (const auto& [name, values] : properties.floats) {
    check_name(name, values.size());
    header += "property float " + name + "\n";
    per_vertex += 4;
  }
  for (const auto& [name, values] : properties.ints) {
    check_name(name, values.size());
    header += "property int " + name + "\n";
    per_vertex += 4;
  }
  const bool colours = properties.colours.rows() > 0;
  if (colours) {
    check_name("red", properties.colours.rows());
    header += "property uchar red\nproperty uchar green\nproperty uchar blue\n";
    per_vertex += 3;
  }
  header += "element face " + std::to_string(mesh.F.rows()) +
            "\nproperty list uchar int vertex_indices\nend_header\n";
  std::string out;
  out.resize(header.size() + static_cast<std::size_t>(nv) * per_vertex +
             static_cast<std::size_t>(mesh.F.rows()) * 13);
  char* p = out.data();
  std::memcpy(p, header.data(), header.size());
  p += header.size();
  for (Eigen::Index v = 0; v < nv; ++v) {
    for (int k = 0; k < 3; ++k) p = detail::put_le<double>(p, mesh.V(v, k));
    for (const auto& entry : properties.floats) p = detail::put_le<float>(p, entry.second[v]);
    for (const auto& entry : properties.ints) p = detail::put_le<std::int32_t>(p, entry.second[v]);
    if (colours) {
      for (int k = 0; k < 3; ++k) *p++ = static_cast<char>(properties.colours(v, k));
    }
  }
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f) {
    *p++ = 3;
    for (int k = 0; k < 3; ++k) p = detail::put_le<std::int32_t>(p, mesh.F(f, k));
  }
  return out;
}

}  // namespace spheremorph
