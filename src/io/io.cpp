// io.cpp: format detection, file reading and atomic writing; per-format work is in io_*.cpp.
#include "spheremorph/io/io.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "io/readers.h"
#include "spheremorph/core/errors.h"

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

std::string read_file(const std::string& path, std::uint64_t max_bytes) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    throw Error(ErrorCode::Io, "is a directory, not a mesh file", Location{path});
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw Error(ErrorCode::Io, std::string("cannot open: ") + std::strerror(errno), Location{path});
  }
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  if (size < 0) throw Error(ErrorCode::Io, "cannot determine the file size", Location{path});
  if (static_cast<std::uint64_t>(size) > max_bytes) {
    throw Error(ErrorCode::TooLarge,
                "file has " + std::to_string(size) + " bytes, over the limit of " +
                    std::to_string(max_bytes),
                Location{path});
  }
  in.seekg(0, std::ios::beg);
  std::string data(static_cast<std::size_t>(size), '\0');
  if (size > 0 && !in.read(data.data(), size)) {
    throw Error(ErrorCode::Io, "read failed", Location{path});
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
  std::string base_dir = std::filesystem::path(path).parent_path().string();
  if (base_dir.empty()) base_dir = ".";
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
  std::string bytes;
  try {
    bytes = encode_mesh(mesh, format);
  } catch (const Error& e) {  // name the output file in the message
    if (!e.where().file.empty()) throw;
    throw Error(e.code(), e.message(), Location{path});
  }
  write_file_atomically(path, bytes);
}

namespace {

// Creates a new file beside `target` with open(O_CREAT | O_EXCL, 0666), so that the process umask
// applies as for any new file (mkstemp would force 0600, and reading the umask races with other
// threads). The name is short and hidden: ".<stem>.tmp-<pid>-<n>", with the stem cut to keep the
// whole name well under NAME_MAX.
int create_temp_beside(const std::filesystem::path& target, std::string& tmp_path) {
  static std::atomic<unsigned> counter{0};
  const std::filesystem::path dir =
      target.has_parent_path() ? target.parent_path() : std::filesystem::path(".");
  const std::string stem = target.filename().string().substr(0, 64);
  for (int attempt = 0; attempt < 100; ++attempt) {
    tmp_path = (dir / ("." + stem + ".tmp-" + std::to_string(::getpid()) + "-" +
                       std::to_string(counter.fetch_add(1))))
                   .string();
    const int fd = ::open(tmp_path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd >= 0 || errno != EEXIST) return fd;
  }
  errno = EEXIST;
  return -1;
}

}  // namespace

void write_file_atomically(const std::string& path, std::string_view bytes) {
  std::string tmp;
  const int fd = create_temp_beside(std::filesystem::path(path), tmp);
  if (fd < 0) {
    throw Error(ErrorCode::Io,
                std::string("cannot create a temporary file: ") + std::strerror(errno),
                Location{path});
  }
  const auto fail = [&](const char* what, int err) {
    ::unlink(tmp.c_str());
    throw Error(ErrorCode::Io, std::string(what) + ": " + std::strerror(err), Location{path});
  };
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t w = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (w < 0) {
      if (errno == EINTR) continue;
      const int err = errno;
      ::close(fd);
      fail("write failed", err);
    }
    done += static_cast<std::size_t>(w);
  }
  if (::close(fd) != 0) fail("close failed", errno);
  if (std::rename(tmp.c_str(), path.c_str()) != 0) fail("cannot rename into place", errno);
}

}  // namespace spheremorph
