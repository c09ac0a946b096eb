// Running the Khronos glTF validator (tools/gltf-validator, installed by scripts/install-deps.sh)
// from a test. A missing node or validator is a test failure, never a skip: CI must run it.
#pragma once

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace spheremorph::test {

/// The checkout: SPHEREMORPH_CORPUS_DIR is <repo>/tests/corpus.
inline std::filesystem::path source_root() {
  return std::filesystem::path(SPHEREMORPH_CORPUS_DIR).parent_path().parent_path();
}

/// What one run of tools/gltf-validator/validate.mjs said.
struct ValidatorRun {
  int code = -1;                        ///< exit status (0: no errors and no warnings)
  std::string output;                   ///< stdout and stderr
  std::vector<nlohmann::json> reports;  ///< one summary per file, in order
};

/// Runs the validator on `files` (one node process for all). Adds a failure (and returns
/// code -1) when node or the validator is not installed.
inline ValidatorRun run_gltf_validator(const std::vector<std::string>& files) {
  ValidatorRun run;
  const std::filesystem::path tool = source_root() / "tools" / "gltf-validator";
  const std::filesystem::path script = tool / "validate.mjs";
  const std::filesystem::path package = tool / "node_modules" / "gltf-validator" / "package.json";
  if (std::system("command -v node >/dev/null 2>&1") != 0) {
    ADD_FAILURE() << "node is not installed: run scripts/install-deps.sh";
    return run;
  }
  if (!std::filesystem::exists(script) || !std::filesystem::exists(package)) {
    ADD_FAILURE() << "the glTF validator is not installed (" << package
                  << " is missing): run scripts/install-deps.sh";
    return run;
  }
  std::string cmd = "node '" + script.string() + "'";
  for (const std::string& f : files) cmd += " '" + f + "'";
  cmd += " 2>&1";
  FILE* p = ::popen(cmd.c_str(), "r");
  if (!p) {
    ADD_FAILURE() << "cannot run: " << cmd;
    return run;
  }
  char buf[4096];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) run.output.append(buf, n);
  const int status = ::pclose(p);
  run.code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  std::size_t start = 0;
  while (start < run.output.size()) {
    std::size_t end = run.output.find('\n', start);
    if (end == std::string::npos) end = run.output.size();
    const std::string line = run.output.substr(start, end - start);
    start = end + 1;
    if (!line.empty() && line[0] == '{') run.reports.push_back(nlohmann::json::parse(line));
  }
  return run;
}

/// Expects every file to validate with 0 errors and 0 warnings; returns the run (for its infos).
inline ValidatorRun expect_valid_gltf(const std::vector<std::string>& files) {
  ValidatorRun run = run_gltf_validator(files);
  if (run.code == -1) return run;
  EXPECT_EQ(run.code, 0) << run.output.substr(0, 4000);
  EXPECT_EQ(run.reports.size(), files.size()) << run.output.substr(0, 4000);
  for (const nlohmann::json& r : run.reports) {
    EXPECT_EQ(r.value("numErrors", -1), 0) << r.dump().substr(0, 2000);
    EXPECT_EQ(r.value("numWarnings", -1), 0) << r.dump().substr(0, 2000);
  }
  return run;
}

}  // namespace spheremorph::test
