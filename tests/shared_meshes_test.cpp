// Every file of ../shared/meshes: `spheremorph check --json` agrees with the folder's README table
// and with the independent checker ../shared/tools/meshcheck.py (run live, not copied numbers).
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <string>

#include "helpers.h"

namespace fs = std::filesystem;
using spheremorph::test::cli_path;
using spheremorph::test::shared_dir;

namespace {

std::string capture(const std::string& cmd) {
  std::string out;
  FILE* p = ::popen(cmd.c_str(), "r");
  if (!p) return out;
  char buf[4096];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) out.append(buf, n);
  ::pclose(p);
  return out;
}

struct ReadmeRow {
  long vertices = -1, faces = -1, components = -1;
  bool closed = false, manifold = false, usable = false;
  std::string genus;  // "0", "2", "None", "2 patches: 0"
  std::string notes;
};

// The rows of the tables in ../shared/meshes/README.md, keyed by file name.
std::map<std::string, ReadmeRow> readme_rows() {
  std::map<std::string, ReadmeRow> rows;
  std::ifstream in(shared_dir() + "/meshes/README.md");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("| ", 0) != 0) continue;
    std::vector<std::string> cells;
    std::stringstream ss(line.substr(1));
    std::string cell;
    while (std::getline(ss, cell, '|')) {
      const auto b = cell.find_first_not_of(' ');
      const auto e = cell.find_last_not_of(' ');
      cells.push_back(b == std::string::npos ? "" : cell.substr(b, e - b + 1));
    }
    if (cells.size() < 10 || cells[0] == "file" || cells[3].empty() || !std::isdigit(cells[3][0]))
      continue;
    ReadmeRow r;
    r.vertices = std::stol(cells[3]);
    r.faces = std::stol(cells[4]);
    r.closed = cells[5] == "yes";
    r.manifold = cells[6] == "yes";
    r.components = std::stol(cells[7]);
    r.genus = cells[8];
    r.notes = cells[9];
    r.usable = r.notes.rfind("usable", 0) == 0;
    rows[cells[0]] = r;
  }
  return rows;
}

// The count before `what` in the notes, read only up to any "welding" remark (which describes the
// mesh after welding, not as read); 0 when absent.
long note_count(const std::string& all_notes, const std::string& what) {
  const std::string notes = all_notes.substr(0, all_notes.find("welding"));
  std::smatch m;
  if (std::regex_search(notes, m, std::regex("(\\d+) " + what))) return std::stol(m[1]);
  return 0;
}

std::vector<std::string> mesh_files() {
  std::vector<std::string> files;
  for (const auto& e : fs::directory_iterator(shared_dir() + "/meshes")) {
    if (e.path().filename() != "README.md") files.push_back(e.path().filename().string());
  }
  std::sort(files.begin(), files.end());
  return files;
}

class SharedMesh : public ::testing::TestWithParam<std::string> {};

}  // namespace

TEST(SharedMeshes, TheFolderHasTheExpectedFiles) {
  const auto rows = readme_rows();
  const auto files = mesh_files();
  EXPECT_GE(files.size(), 28u);
  for (const auto& f : files) EXPECT_TRUE(rows.count(f)) << f << " is not in the README table";
  long usable = 0;
  for (const auto& [name, row] : rows) usable += row.usable;
  EXPECT_GE(usable, 16);
}

TEST_P(SharedMesh, CheckAgreesWithReadmeAndMeshcheck) {
  const std::string name = GetParam();
  const std::string path = shared_dir() + "/meshes/" + name;
  const auto rows = readme_rows();
  ASSERT_TRUE(rows.count(name)) << name;
  const ReadmeRow& row = rows.at(name);

  const std::string ours_text = capture(cli_path() + " check --json '" + path + "' 2>/dev/null");
  ASSERT_FALSE(ours_text.empty()) << "spheremorph printed nothing for " << name;
  const auto ours = nlohmann::json::parse(ours_text);
  const std::string ref_text = capture("/usr/bin/python3 '" + shared_dir() +
                                       "/tools/meshcheck.py' --json '" + path + "' 2>/dev/null");
  ASSERT_FALSE(ref_text.empty()) << "meshcheck.py printed nothing for " << name
                                 << " (is /usr/bin/python3 there?)";
  const auto ref = nlohmann::json::parse(ref_text);

  // Against the README table.
  EXPECT_EQ(ours["usable"].get<bool>(), row.usable) << name << ": " << ours["errors"].dump();
  EXPECT_EQ(ours["vertices"].get<long>(), row.vertices) << name;
  EXPECT_EQ(ours["faces"].get<long>(), row.faces) << name;
  EXPECT_EQ(ours["components"].get<long>(), row.components) << name;
  EXPECT_EQ(ours["boundary_loops"].get<long>() == 0, row.closed) << name;
  EXPECT_EQ(ours["nonmanifold_edges"].get<long>() + ours["nonmanifold_vertices"].get<long>() == 0,
            row.manifold)
      << name;
  EXPECT_EQ(ours["boundary_edges"].get<long>(), note_count(row.notes, "boundary edges")) << name;
  {
    std::smatch m;
    if (std::regex_search(row.notes, m, std::regex("boundary edges in (\\d+) loops"))) {
      EXPECT_EQ(ours["boundary_loops"].get<long>(), std::stol(m[1])) << name;
    }
  }
  EXPECT_EQ(ours["nonmanifold_edges"].get<long>(), note_count(row.notes, "non-manifold edges"))
      << name;
  EXPECT_EQ(ours["nonmanifold_vertices"].get<long>(),
            note_count(row.notes, "non-manifold vertices"))
      << name;
  std::smatch pm;
  if (std::regex_match(row.genus, pm, std::regex("(\\d+) patches: (\\d+)"))) {
    EXPECT_EQ(ours["patches"].get<long>(), std::stol(pm[1])) << name;
    EXPECT_TRUE(ours["genus"].is_null()) << name;
    for (const auto& p : ours["as_read"]["patches"])
      EXPECT_EQ(p["genus"], std::stol(pm[2])) << name;
  } else if (row.genus == "None") {
    EXPECT_TRUE(ours["genus"].is_null()) << name;
  } else {
    EXPECT_EQ(ours["genus"], std::stol(row.genus)) << name;
  }

  // Against meshcheck.py, live.
  EXPECT_EQ(ours["usable"], ref["usable"]) << name;
  EXPECT_EQ(ours["vertices"], ref["vertices"]) << name;
  EXPECT_EQ(ours["faces"], ref["faces"]) << name;
  EXPECT_EQ(ours["boundary_edges"], ref["boundary_edges"]) << name;
  EXPECT_EQ(ours["boundary_loops"], ref["boundary_loops"]) << name;
  EXPECT_EQ(ours["nonmanifold_edges"], ref["non_manifold_edges"]) << name;
  EXPECT_EQ(ours["nonmanifold_vertices"], ref["non_manifold_vertices"]) << name;
  EXPECT_EQ(ours["components"], ref["components"]) << name;
  EXPECT_EQ(ours["patches"], ref["surface_components"]) << name;
  if (ref["genus"].is_array()) {
    ASSERT_EQ(ours["as_read"]["patches"].size(), ref["genus"].size()) << name;
  } else {
    EXPECT_EQ(ours["genus"], ref["genus"]) << name;
  }
  EXPECT_EQ(ours["as_read"]["misoriented_edges"], ref["misoriented_edges"]) << name;
  EXPECT_EQ(ours["as_read"]["duplicate_faces"]["count"], ref["duplicate_faces"]) << name;
  EXPECT_EQ(ours["as_read"]["unreferenced_vertices"]["count"], ref["unreferenced_vertices"])
      << name;
  EXPECT_EQ(ours["as_read"]["duplicate_positions"]["count"], ref["duplicate_vertices"]) << name;
}

INSTANTIATE_TEST_SUITE_P(All, SharedMesh, ::testing::ValuesIn(mesh_files()),
                         [](const ::testing::TestParamInfo<std::string>& info) {
                           std::string s = info.param;
                           for (auto& c : s)
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           return s;
                         });
