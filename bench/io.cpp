// bench_io: how fast the writers and readers are on a large icosphere, against plain baselines.
//
// Generates an icosphere with at least --faces faces (default 1,310,720: level 8), writes it with
// every writer, then reads the OBJ and the binary PLY back with read_soup and compares with a
// plain std::ifstream >> loop (OBJ) and a plain std::ifstream::read of the bytes (PLY). Every
// time is the best of 3 runs. Prints a table; it is a benchmark, not a test.
//
// Usage: bench_io [--faces N] [--dir D]   (files stay in D when given, else a temp folder is
// used and removed)
#include "spheremorph/io/io.h"

#include <unistd.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <unordered_map>
#include <vector>

#include "common.h"
#include "spheremorph/core/errors.h"
#include "spheremorph/core/mesh.h"

namespace {

using spheremorph::Format;
using spheremorph::Mesh;
using spheremorph::bench::Clock;
using spheremorph::bench::seconds_since;

/// An icosphere: the icosahedron, each triangle split in 4 `levels` times, on the unit sphere.
Mesh icosphere(int levels) {
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<std::array<double, 3>> V = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0},
                                          {0, -1, t}, {0, 1, t}, {0, -1, -t}, {0, 1, -t},
                                          {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  std::vector<std::array<int, 3>> F = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                                       {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                       {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                                       {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  auto normalize = [](std::array<double, 3>& p) {
    const double n = std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
    for (double& x : p) x /= n;
  };
  for (auto& p : V) normalize(p);
  for (int level = 0; level < levels; ++level) {
    std::unordered_map<std::uint64_t, int> midpoint;
    midpoint.reserve(F.size() * 2);
    auto mid = [&](int a, int b) {
      const std::uint64_t key =
          (std::uint64_t(std::min(a, b)) << 32) | std::uint32_t(std::max(a, b));
      const auto [it, inserted] = midpoint.try_emplace(key, static_cast<int>(V.size()));
      if (inserted) {
        std::array<double, 3> p;
        for (int k = 0; k < 3; ++k) p[k] = (V[a][k] + V[b][k]) / 2;
        normalize(p);
        V.push_back(p);
      }
      return it->second;
    };
    std::vector<std::array<int, 3>> next;
    next.reserve(F.size() * 4);
    for (const auto& f : F) {
      const int ab = mid(f[0], f[1]), bc = mid(f[1], f[2]), ca = mid(f[2], f[0]);
      next.push_back({f[0], ab, ca});
      next.push_back({f[1], bc, ab});
      next.push_back({f[2], ca, bc});
      next.push_back({ab, bc, ca});
    }
    F.swap(next);
  }
  Mesh m;
  m.V.resize(static_cast<Eigen::Index>(V.size()), 3);
  for (std::size_t i = 0; i < V.size(); ++i) {
    for (int k = 0; k < 3; ++k) m.V(static_cast<Eigen::Index>(i), k) = V[i][k];
  }
  m.F.resize(static_cast<Eigen::Index>(F.size()), 3);
  for (std::size_t i = 0; i < F.size(); ++i) {
    for (int k = 0; k < 3; ++k) m.F(static_cast<Eigen::Index>(i), k) = F[i][k];
  }
  return m;
}

/// The best wall time of 3 runs of f, in seconds.
double best_of_3(const std::function<void()>& f) {
  double best = 1e300;
  for (int run = 0; run < 3; ++run) {
    const Clock::time_point t0 = Clock::now();
    f();
    best = std::min(best, seconds_since(t0));
  }
  return best;
}

/// The baseline OBJ reader: std::ifstream >> tokens, 3 doubles per 'v', 3 ints per 'f'.
std::size_t baseline_obj(const std::string& path, std::vector<double>& P, std::vector<int>& F) {
  std::ifstream in(path);
  std::string key;
  P.clear();
  F.clear();
  while (in >> key) {
    if (key == "v") {
      double x, y, z;
      in >> x >> y >> z;
      P.insert(P.end(), {x, y, z});
    } else if (key == "f") {
      int a, b, c;
      in >> a >> b >> c;
      F.insert(F.end(), {a, b, c});
    } else {
      std::getline(in, key);
    }
  }
  return F.size() / 3;
}

/// The baseline PLY "reader": the bytes only, with one std::ifstream::read.
std::size_t baseline_bytes(const std::string& path, std::string& bytes) {
  std::ifstream in(path, std::ios::binary);
  in.seekg(0, std::ios::end);
  bytes.resize(static_cast<std::size_t>(in.tellg()));
  in.seekg(0);
  in.read(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  return bytes.size();
}

struct Row {
  std::string what;
  double mb = 0;
  std::int64_t faces = 0;
  double seconds = 0;
  double baseline = 0;  ///< 0: no baseline for this row
};

void print_table(const char* title, const std::vector<Row>& rows) {
  std::printf("\n%s\n", title);
  std::printf("%-26s %9s %10s %9s %9s %12s %9s %12s\n", "format", "MB", "faces", "seconds", "MB/s",
              "faces/s", "ratio", "target < 1 s");
  for (const Row& r : rows) {
    char ratio[32] = "-";
    if (r.baseline > 0) std::snprintf(ratio, sizeof ratio, "%.2f", r.seconds / r.baseline);
    std::printf("%-26s %9.1f %10lld %9.3f %9.1f %12.3g %9s %12s\n", r.what.c_str(), r.mb,
                static_cast<long long>(r.faces), r.seconds, r.mb / r.seconds,
                static_cast<double>(r.faces) / r.seconds, ratio, r.seconds < 1.0 ? "yes" : "no");
  }
}

}  // namespace

int main(int argc, char** argv) {
  std::int64_t want_faces = 1310720;
  std::string dir_arg;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--faces" && i + 1 < argc) {
      want_faces = std::atoll(argv[++i]);
    } else if (a == "--dir" && i + 1 < argc) {
      dir_arg = argv[++i];
    } else {
      std::fprintf(stderr, "usage: bench_io [--faces N] [--dir D]\n");
      return 2;
    }
  }
  int levels = 0;
  while (20 * (std::int64_t{1} << (2 * levels)) < want_faces && levels < 12) ++levels;

  namespace fs = std::filesystem;
  const bool keep = !dir_arg.empty();
  const fs::path dir =
      keep ? fs::path(dir_arg)
           : fs::temp_directory_path() / ("spheremorph-bench-io-" + std::to_string(::getpid()));
  fs::create_directories(dir);

  try {
    spheremorph::bench::print_banner("bench_io", "folder " + dir.string());
    const Clock::time_point t0 = Clock::now();
    const Mesh mesh = icosphere(levels);
    const double gen = seconds_since(t0);
    const std::int64_t nf = mesh.F.rows();
    std::printf("icosphere level %d: %lld vertices, %lld faces (generated in %.3f s)\n", levels,
                static_cast<long long>(mesh.V.rows()), static_cast<long long>(nf), gen);

    struct Target {
      Format format;
      const char* name;
    };
    const Target targets[] = {{Format::Obj, "obj"},
                              {Format::Off, "off"},
                              {Format::Ply, "ply"},
                              {Format::Stl, "stl"},
                              {Format::Glb, "glb"}};
    std::vector<Row> writes;
    for (const Target& t : targets) {
      const std::string path = (dir / (std::string("icosphere.") + t.name)).string();
      Row e;
      e.what = std::string(t.name) + " encode";
      e.faces = nf;
      std::size_t bytes = 0;
      e.seconds = best_of_3([&] { bytes = spheremorph::encode_mesh(mesh, t.format).size(); });
      e.mb = static_cast<double>(bytes) / 1e6;
      writes.push_back(e);
      Row r;
      r.what = std::string(t.name) + " encode+write";
      r.faces = nf;
      r.seconds = best_of_3([&] { spheremorph::write_mesh(path, mesh, t.format); });
      r.mb = static_cast<double>(fs::file_size(path)) / 1e6;
      writes.push_back(r);
    }
    print_table("Writers (best of 3)", writes);

    std::vector<Row> reads;
    auto read_row = [&](const char* name, double baseline) {
      const std::string path = (dir / (std::string("icosphere.") + name)).string();
      Row r;
      r.what = std::string(name) + " read_soup";
      r.mb = static_cast<double>(fs::file_size(path)) / 1e6;
      r.seconds = best_of_3([&] {
        const spheremorph::PolygonSoup s = spheremorph::read_soup(path);
        r.faces = s.face_count();
      });
      r.baseline = baseline;
      return r;
    };

    // OBJ against the ifstream >> loop.
    {
      const std::string path = (dir / "icosphere.obj").string();
      std::vector<double> P;
      std::vector<int> F;
      Row b;
      b.what = "obj ifstream>> (base)";
      b.mb = static_cast<double>(fs::file_size(path)) / 1e6;
      b.seconds = best_of_3([&] { b.faces = static_cast<std::int64_t>(baseline_obj(path, P, F)); });
      Row r = read_row("obj", b.seconds);
      reads.push_back(b);
      reads.push_back(r);
    }
    // PLY against reading its bytes.
    {
      const std::string path = (dir / "icosphere.ply").string();
      std::string bytes;
      Row b;
      b.what = "ply ifstream.read (base)";
      b.mb = static_cast<double>(fs::file_size(path)) / 1e6;
      b.seconds = best_of_3([&] { baseline_bytes(path, bytes); });
      b.faces = nf;
      Row r = read_row("ply", b.seconds);
      reads.push_back(b);
      reads.push_back(r);
    }
    // The other readers, for information (no baseline).
    for (const char* name : {"off", "stl", "glb"}) reads.push_back(read_row(name, 0));
    print_table("Readers (best of 3; ratio = read_soup time / baseline time)", reads);

    for (const Row& r : reads) {
      if (r.faces != nf) {
        std::fprintf(stderr, "%s read %lld faces, expected %lld\n", r.what.c_str(),
                     static_cast<long long>(r.faces), static_cast<long long>(nf));
        return 1;
      }
    }
  } catch (const spheremorph::Error& e) {
    std::fprintf(stderr, "bench_io: %s\n", e.what());
    if (!keep) fs::remove_all(dir);
    return 1;
  }
  if (!keep) fs::remove_all(dir);
  return 0;
}
