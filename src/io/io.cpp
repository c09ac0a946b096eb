// io.cpp: format detection, file reading, and writing a mesh; per-format work is in io_*.cpp.
#include "spheremorph/io/io.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "io/readers.h"
#include "spheremorph/core/errors.h"
#include "spheremorph/io/output_files.h"

namespace spheremorph {

Format format_from_extension(std::string_view path) {
  const auto dot = path.find_last_of('.');
  const auto slash = path.find_last_of("/\\");
  if (dot == std::string_view::npos || (slash != std::string_view::npos && dot < slash)) {
    return Format::Unknown;
  }
  std::string ext(path.substr(dot + 1));
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) {
    return static_cast<char>(c >= 'A' && c <= 'Z' ? c + 32 : c);
  });
  if (ext == "obj") return Format::Obj;
  if (ext == "off") return Format::Off;
  if (ext == "ply") return Format::Ply;
  if (ext == "stl") return Format::Stl;
  if (ext == "gltf") return Format::Gltf;
  if (ext == "glb") return Format::Glb;
  return Format::Unknown;
}

namespace {

bool starts_with(std::string_view s, std::string_view p) { return s.substr(0, p.size()) == p; }

std::string_view skip_ws(std::string_view s) {
  std::size_t i = 0;
  while (i < s.size() && (s[i] == ' ' || s[i] == '\t' || s[i] == '\r' || s[i] == '\n')) ++i;
  return s.substr(i);
}

// The first line that is neither blank nor a '#' comment (lines end at '\n' or '\r').
std::string_view first_content_line(std::string_view s) {
  while (!s.empty()) {
    s = skip_ws(s);
    const auto nl = s.find_first_of("\n\r");
    std::string_view line = s.substr(0, nl);
    if (!line.empty() && line[0] != '#') return line;
    if (nl == std::string_view::npos) break;
    s = s.substr(nl + 1);
  }
  return {};
}

}  // namespace

Format sniff_format(std::string_view bytes) {
  if (starts_with(bytes, "glTF")) return Format::Glb;
  if (starts_with(bytes, "ply") && bytes.size() > 3 && (bytes[3] == '\n' || bytes[3] == '\r')) {
    return Format::Ply;
  }
  // Binary STL: an 80-byte header, a uint32 count n, and exactly 50 bytes per facet. This is
  // decided before the "solid" test, since many binary STL headers start with "solid".
  if (bytes.size() >= 84) {
    std::uint32_t n = 0;
    std::memcpy(&n, bytes.data() + 80, 4);  // little-endian on every platform we build for
    if (84 + 50 * static_cast<std::uint64_t>(n) == bytes.size()) return Format::Stl;
  }
  const std::string_view head = skip_ws(bytes);
  const auto lower5 = [](std::string_view h) {
    std::string l(h.substr(0, 5));
    for (char& c : l) c = static_cast<char>(c >= 'A' && c <= 'Z' ? c + 32 : c);
    return l;
  };
  if (lower5(head) == "solid" && (head.size() == 5 || head[5] == ' ' || head[5] == '\t' ||
                                  head[5] == '\r' || head[5] == '\n')) {
    return Format::Stl;
  }
  if (starts_with(head, "{") && bytes.find("\"asset\"") != std::string_view::npos) {
    return Format::Gltf;
  }
  const std::string_view line = first_content_line(bytes.substr(0, 1 << 16));
  if (!line.empty()) {
    std::string_view tok = line.substr(0, line.find_first_of(" \t\r"));
    // OFF headers: OFF, COFF, NOFF, CNOFF, STOFF, 4OFF, nOFF, ... optionally followed by counts.
    if (tok.size() >= 3 && tok.substr(tok.size() - 3) == "OFF" && tok.size() <= 8)
      return Format::Off;
    static constexpr std::string_view kObjKeys[] = {"v", "vt", "vn", "vp", "f",      "o",
                                                    "g", "s",  "l",  "p",  "mtllib", "usemtl"};
    for (auto k : kObjKeys) {
      if (tok == k) return Format::Obj;
    }
  }
  return Format::Unknown;
}

const char* detail::file_kind(unsigned mode) {
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISFIFO(mode)) return "a FIFO (named pipe)";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

namespace {

/// Refuses what is not a regular file (a FIFO would block in open() and read forever, a device
/// has no size), naming its kind.
void require_regular(const struct stat& st, const std::string& path) {
  if (S_ISREG(st.st_mode)) return;
  throw Error(ErrorCode::Io,
              std::string("is ") + detail::file_kind(st.st_mode) +
                  ", not a regular file; only regular "
                  "files are read",
              Location{path});
}

}  // namespace

std::string read_file(const std::string& path, std::uint64_t max_bytes) {
  // stat before open, so that a FIFO is refused without blocking; then open without blocking
  // and check the descriptor again (the path may have changed in between).
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) {
    throw Error(ErrorCode::Io, std::string("cannot open: ") + std::strerror(errno), Location{path});
  }
  require_regular(st, path);
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    throw Error(ErrorCode::Io, std::string("cannot open: ") + std::strerror(errno), Location{path});
  }
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  if (::fstat(fd, &st) != 0) {
    throw Error(ErrorCode::Io,
                std::string("cannot determine the file size: ") + std::strerror(errno),
                Location{path});
  }
  require_regular(st, path);
  const auto size = static_cast<std::uint64_t>(st.st_size);
  if (size > max_bytes) {
    throw Error(ErrorCode::TooLarge,
                "file has " + std::to_string(size) + " bytes, over the limit of " +
                    std::to_string(max_bytes),
                Location{path});
  }
  std::string data(static_cast<std::size_t>(size), '\0');
  std::size_t done = 0;
  while (done < data.size()) {
    const ssize_t r = ::read(fd, data.data() + done, data.size() - done);
    if (r < 0 && errno == EINTR) continue;
    if (r < 0) {
      throw Error(ErrorCode::Io, std::string("read failed: ") + std::strerror(errno),
                  Location{path});
    }
    if (r == 0) {
      throw Error(ErrorCode::Io,
                  "read failed: the file shrank while it was read (" + std::to_string(done) +
                      " of " + std::to_string(size) + " bytes)",
                  Location{path});
    }
    done += static_cast<std::size_t>(r);
  }
  return data;
}

PolygonSoup parse_soup(std::string_view bytes, Format format, const std::string& name,
                       const ReadOptions& options, const std::string& base_dir) {
  if (bytes.empty()) throw Error(ErrorCode::Empty, "the file is empty", Location{name, -1, 0});
  if (format == Format::Unknown) format = sniff_format(bytes);
  PolygonSoup soup;
  switch (format) {
    case Format::Obj:
      soup = detail::parse_obj(bytes, name, options);
      break;
    case Format::Off:
      soup = detail::parse_off(bytes, name, options);
      break;
    case Format::Ply:
      soup = detail::parse_ply(bytes, name, options);
      break;
    case Format::Stl:
      soup = detail::parse_stl(bytes, name, options);
      break;
    case Format::Gltf:
      soup = detail::parse_gltf(bytes, false, name, options, base_dir);
      break;
    case Format::Glb:
      soup = detail::parse_gltf(bytes, true, name, options, base_dir);
      break;
    case Format::Unknown:
      throw Error(ErrorCode::UnknownFormat,
                  "cannot tell the format from the content or the extension (known: obj, off, ply, "
                  "stl, gltf, glb)",
                  Location{name});
  }
  soup.format = format_name(format);
  return soup;
}

PolygonSoup read_soup(const std::string& path, const ReadOptions& options) {
  const std::string data = read_file(path, options.max_file_bytes);
  if (data.empty()) throw Error(ErrorCode::Empty, "the file is empty", Location{path, -1, 0});
  Format format = sniff_format(data);
  const Format by_ext = format_from_extension(path);
  if (format == Format::Unknown) format = by_ext;
  // External glTF buffers resolve beside the file; a bare file name lies in the working folder.
  // (Built whole rather than assigned "." afterwards: GCC 12 warns falsely of an overlapping
  // memcpy in that assignment, -Wrestrict, its bug 105329.)
  const std::filesystem::path parent = std::filesystem::path(path).parent_path();
  const std::string base_dir = parent.empty() ? std::string(".") : parent.string();
  PolygonSoup soup = parse_soup(data, format, path, options, base_dir);
  if (by_ext != Format::Unknown && by_ext != format &&
      !(by_ext == Format::Gltf && format == Format::Glb)) {
    soup.warnings.push_back(std::string("the content is ") + format_name(format) +
                            " although the extension says " + format_name(by_ext));
  }
  return soup;
}

std::string encode_mesh(const Mesh& mesh, Format format) {
  switch (format) {
    case Format::Obj:
      return detail::encode_obj(mesh);
    case Format::Off:
      return detail::encode_off(mesh);
    case Format::Ply:
      return detail::encode_ply(mesh);
    case Format::Stl:
      return detail::encode_stl(mesh);
    case Format::Glb:
      return detail::encode_glb(mesh);
    case Format::Gltf:
    case Format::Unknown:
      break;
  }
  throw Error(ErrorCode::InvalidArgument, std::string("cannot write format '") +
                                              format_name(format) +
                                              "' (writable: obj, off, ply, stl, glb)");
}

void write_mesh(const std::string& path, const Mesh& mesh, Format format) {
  if (format == Format::Unknown) format = format_from_extension(path);
  if (format == Format::Unknown || format == Format::Gltf) {
    throw Error(ErrorCode::UnknownFormat,
                "cannot tell the output format from the extension (writable: .obj, .off, .ply, "
                ".stl, .glb)",
                Location{path});
  }
  StagedOutputs out;
  stage_mesh(out, path, mesh, format);
  out.commit();
}

void stage_mesh(StagedOutputs& out, const std::string& path, const Mesh& mesh, Format format) {
  std::string bytes;
  try {
    bytes = encode_mesh(mesh, format);
  } catch (const Error& e) {  // name the output file in the message
    if (!e.where().file.empty()) throw;
    throw Error(e.code(), e.message(), Location{path});
  }
  out.stage(path, bytes);
}

}  // namespace spheremorph
