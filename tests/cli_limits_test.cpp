// End-to-end tests of the command's limits and control (issue 14): --threads, --timeout, the
// progress line, the memory figures of the morph report, the command-line messages, and
// docs/errors.md's table.
#include <gtest/gtest.h>
#include <pty.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "../app/exit_codes.h"
#include "helpers.h"
#include "spheremorph/core/errors.h"
#include "spheremorph/io/io.h"

namespace fs = std::filesystem;
using namespace spheremorph;
using namespace spheremorph::test;  // cli_path, q, run_shell, shared_mesh, temp_dir
using json = nlohmann::json;

namespace {

// The smallest usable pair (a morph of a fifth of a second), and a larger one whose morph takes
// most of a second (mapping 3301 + 3362 vertices and overlaying them), so a --timeout of 0.05 s
// must fire.
const std::string kSmallA = shared_mesh("spot_small.obj");
const std::string kSmallB = shared_mesh("fish.obj");
const std::string kLargeA = shared_mesh("bunny.obj");
const std::string kLargeB = shared_mesh("penguin.obj");

/// A map that reports progress for seconds: the paper's laplace initial map of the armadillo
/// (14587 vertices) takes thousands of smoothing iterations, each few hundred a progress call with
/// its percent (about 2 s of init on the project's machine, then the optimisation).
std::vector<std::string> slow_map(const fs::path& out) {
  return {
      "map",  shared_mesh("armadillo.obj"), "-o", out.string(), "--init", "laplace", "--objective",
      "paper"};
}

std::string joined(const std::vector<std::string>& args) {
  std::string s;
  for (const std::string& a : args) s += (s.empty() ? "" : " ") + q(a);
  return s;
}

/// The exit code, stdout and stderr of one run of the tool.
struct Outcome {
  int code = -1;
  std::string out, err;
};

Outcome run(const std::string& args) {
  const std::string err_file = (temp_dir() / "stderr.txt").string();
  const CliRun r = run_shell("timeout 300 " + cli_path() + " " + args + " 2>" + q(err_file));
  return Outcome{r.code, r.out, read_file(err_file)};
}

/// A fresh empty folder for one test's outputs.
fs::path fresh_dir(const std::string& name) {
  const fs::path d = temp_dir() / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string morph_args(const std::string& a, const std::string& b, const fs::path& out) {
  return "morph " + q(a) + " " + q(b) + " -o " + q(out.string());
}

/// The longest run of digits in `s`.
std::size_t longest_digit_run(const std::string& s) {
  std::size_t best = 0, now = 0;
  for (const char c : s) {
    now = std::isdigit(static_cast<unsigned char>(c)) ? now + 1 : 0;
    best = std::max(best, now);
  }
  return best;
}

/// Runs the tool with stdin, stdout and stderr on a pseudo-terminal, as in a shell; returns its
/// exit code and everything it wrote there.
Outcome run_on_terminal(const std::vector<std::string>& args) {
  Outcome r;
  int master = -1;
  winsize ws{};
  ws.ws_col = 120;
  ws.ws_row = 40;
  const pid_t pid = ::forkpty(&master, nullptr, nullptr, &ws);
  if (pid < 0) return r;
  if (pid == 0) {
    std::vector<char*> argv;
    std::string exe = cli_path();
    argv.push_back(exe.data());
    std::vector<std::string> copy = args;
    for (std::string& a : copy) argv.push_back(a.data());
    argv.push_back(nullptr);
    ::setenv("TERM", "xterm", 1);
    ::execv(exe.c_str(), argv.data());
    ::_exit(127);
  }
  char buf[4096];
  for (;;) {
    const ssize_t n = ::read(master, buf, sizeof buf);
    if (n <= 0) break;  // EIO once the child has closed the terminal
    r.out.append(buf, static_cast<std::size_t>(n));
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  ::close(master);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  return r;
}

}  // namespace

TEST(CliLimits, TimeoutCodeAndExitCodeAreNew) {
  EXPECT_STREQ(error_code_name(ErrorCode::Timeout), "TIMEOUT");
  EXPECT_EQ(static_cast<int>(ErrorCode::Timeout), 31);
  EXPECT_EQ(cli::exit_code_for(ErrorCode::Timeout), 10);
  EXPECT_EQ(cli::kTimeout, 10);
  // The exit code is not one of the others.
  for (const int other :
       {cli::kOk, cli::kNotUsable, cli::kUnreadable, cli::kWriteFailed, cli::kUsage, cli::kInternal,
        cli::kMapFailed, cli::kOverlayFailed, cli::kServeFailed, cli::kRenderFailed}) {
    EXPECT_NE(cli::kTimeout, other);
  }
}

TEST(CliLimits, ThreadsDoNotChangeTheMorph) {
  const fs::path d = fresh_dir("threads");
  const Outcome one = run(morph_args(kSmallA, kSmallB, d / "one.glb") + " --threads 1");
  ASSERT_EQ(one.code, 0) << one.err;
  const Outcome two = run(morph_args(kSmallA, kSmallB, d / "two.glb") + " --threads 2");
  ASSERT_EQ(two.code, 0) << two.err;
  // A generous timeout runs the watchdog thread beside the work and changes nothing either.
  const Outcome watched =
      run("--threads 2 " + morph_args(kSmallA, kSmallB, d / "watched.glb") + " --timeout 600");
  ASSERT_EQ(watched.code, 0) << watched.err;
  const std::string bytes = read_file((d / "one.glb").string());
  ASSERT_GT(bytes.size(), 1000u);
  EXPECT_TRUE(bytes == read_file((d / "two.glb").string()));
  EXPECT_TRUE(bytes == read_file((d / "watched.glb").string()));
}

TEST(CliLimits, ThreadsDoNotChangeALargerMorph) {
  // 80498 merged vertices: the overlay's per-crossing and per-face loops and the arap frames run
  // in parallel at this size (src/core/parallel.h), unlike the small pair's; the two meshes'
  // features are detected, and the arap interpolation's two sides set up, side by side.
  const fs::path d = fresh_dir("threads_large");
  const std::string a = shared_mesh("armadillo.obj"), b = shared_mesh("cat.obj");
  ASSERT_EQ(run(morph_args(a, b, d / "one.glb") + " --threads 1").code, 0);
  ASSERT_EQ(run(morph_args(a, b, d / "two.glb") + " --threads 2").code, 0);
  EXPECT_TRUE(read_file((d / "one.glb").string()) == read_file((d / "two.glb").string()));
}

TEST(CliLimits, ThreadsMustBePositive) {
  for (const char* n : {"0", "-2", "two"}) {
    const Outcome r = run("--threads " + std::string(n) + " check " + q(kSmallA));
    EXPECT_EQ(r.code, 4) << n;
    EXPECT_NE(r.err.find("--threads"), std::string::npos) << r.err;
  }
  EXPECT_EQ(run("check " + q(kSmallA) + " --threads 3").code, 0);
}

TEST(CliLimits, MorphTimeoutNamesTheStageAndWritesNothing) {
  const fs::path d = fresh_dir("timeout");
  const Outcome r = run(morph_args(kLargeA, kLargeB, d / "out.glb") + " --frames 3 --frames-dir " +
                        q((d / "frames").string()) + " --report " + q((d / "r.json").string()) +
                        " --timeout 0.05");
  EXPECT_EQ(r.code, 10) << r.err;
  EXPECT_NE(r.err.find("TIMEOUT"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--timeout 0.05 s"), std::string::npos) << r.err;
  // The stage named is one of the morph's stages, between quotes.
  const std::regex stage(
      "during stage '(read|validate|map A|map B|features|overlay|check|export)'");
  EXPECT_TRUE(std::regex_search(r.err, stage)) << r.err;
  EXPECT_NE(r.err.find("nothing written"), std::string::npos) << r.err;
  // No output, no report, no frames, no temporary file.
  EXPECT_TRUE(fs::is_empty(d)) << r.err;  // temporaries start with '.': none either

  // The same morph without --timeout succeeds (and takes longer than the timeout was; the
  // quickest pipeline is enough to show it).
  const Outcome ok = run(morph_args(kLargeA, kLargeB, d / "out.glb") + " --report " +
                         q((d / "r.json").string()) + kQuickMorph);
  ASSERT_EQ(ok.code, 0) << ok.err;
  EXPECT_TRUE(fs::exists(d / "out.glb"));
  const json j = json::parse(read_file((d / "r.json").string()));
  EXPECT_GT(j["seconds"]["total"].get<double>(), 0.05);
}

TEST(CliLimits, MapTimeoutWritesNothing) {
  const fs::path d = fresh_dir("map_timeout");
  const Outcome r = run("map " + q(kLargeA) + " -o " + q((d / "s.obj").string()) + " --report " +
                        q((d / "r.json").string()) + " --timeout 0.01 --max-iterations 100000");
  EXPECT_EQ(r.code, 10) << r.err;
  EXPECT_NE(r.err.find("TIMEOUT: map ran past --timeout 0.01 s"), std::string::npos) << r.err;
  EXPECT_TRUE(fs::is_empty(d));
}

TEST(CliLimits, FeaturesAndRenderTimeoutsWriteNothing) {
  const fs::path d = fresh_dir("other_timeouts");
  const fs::path glb = temp_dir() / "for_render.glb";
  ASSERT_EQ(run(morph_args(kSmallA, kSmallB, glb)).code, 0);
  // Reading the armadillo and finding its features takes over a tenth of a second; a render
  // starts an OpenGL context and draws 48 frames: both take far longer than 1 ms.
  for (const std::string& args :
       {"features " + q(shared_mesh("armadillo.obj")) + " -o " + q((d / "f.ply").string()) +
            " --json " + q((d / "f.json").string()),
        "render " + q(glb.string()) + " -o " + q((d / "r.gif").string())}) {
    const Outcome r = run(args + " --timeout 0.001");
    EXPECT_EQ(r.code, 10) << args << ": " << r.err;
    EXPECT_NE(r.err.find("TIMEOUT: "), std::string::npos) << r.err;
    EXPECT_TRUE(fs::is_empty(d)) << args;
  }
}

TEST(CliLimits, TimeoutMustBePositive) {
  for (const char* s : {"0", "-1", "soon"}) {
    const Outcome r = run("map " + q(kSmallA) + " -o x.obj --timeout " + std::string(s));
    EXPECT_EQ(r.code, 4) << s;
    EXPECT_NE(r.err.find("--timeout"), std::string::npos) << r.err;
  }
}

TEST(CliLimits, ProgressIsPlainLinesOffTerminalAndNothingWithQuiet) {
  const fs::path d = fresh_dir("progress");
  // stderr is a file here: plain lines, no carriage return, no escape sequence.
  const Outcome plain = run(joined(slow_map(d / "a.obj")));
  ASSERT_EQ(plain.code, 0) << plain.err;
  const std::regex line("\n  map: (init|optimise) +[0-9]+% \\([^\n]*\\), [0-9.]+ s\n");
  EXPECT_TRUE(std::regex_search(plain.err, line)) << plain.err;
  EXPECT_EQ(plain.err.find('\r'), std::string::npos);
  EXPECT_EQ(plain.err.find('\x1b'), std::string::npos);
  const Outcome quiet = run(joined(slow_map(d / "b.obj")) + " --quiet");
  ASSERT_EQ(quiet.code, 0);
  EXPECT_EQ(quiet.err, "");
}

TEST(CliLimits, ProgressIsOneRedrawnLineOnATerminal) {
  const fs::path d = fresh_dir("terminal");
  const std::string out = (d / "a.obj").string();
  const Outcome r = run_on_terminal(slow_map(out));
  ASSERT_EQ(r.code, 0) << r.out;
  // Redraws: carriage return, "  map: init [###   ]  42% (note), 1.5 s", erase to the end.
  const std::regex bar("\r  map: (init|optimise) \\[#* *\\] +[0-9]+%[^\r\n]*, [0-9.]+ s\x1b\\[K");
  EXPECT_TRUE(std::regex_search(r.out, bar)) << r.out;
  // The summary starts a clean line: after a newline, or where a bar was erased ("\r" then
  // erase; a bar left standing would end in its time, "s", before the erase).
  EXPECT_TRUE(r.out.find("\nwrote " + out) != std::string::npos ||
              r.out.find("\r\x1b[Kwrote " + out) != std::string::npos)
      << r.out;
  // The bar lines are cut to the terminal's 120 columns.
  std::istringstream lines(r.out);
  for (std::string line; std::getline(lines, line, '\r');) {
    const std::size_t end = line.find("\x1b[K");
    if (line.rfind("  map: ", 0) == 0 && end != std::string::npos) EXPECT_LE(end, 119u) << line;
  }
  // --quiet: nothing at all, even on a terminal.
  std::vector<std::string> args = slow_map(out);
  args.push_back("--quiet");
  const Outcome quiet = run_on_terminal(args);
  EXPECT_EQ(quiet.code, 0);
  EXPECT_EQ(quiet.out, "");
}

TEST(CliLimits, MorphReportHasThePeakMemoryOfEachStage) {
  const fs::path d = fresh_dir("memory");
  const Outcome r =
      run(morph_args(kSmallA, kSmallB, d / "m.glb") + " --report " + q((d / "r.json").string()));
  ASSERT_EQ(r.code, 0) << r.err;
  const json m = json::parse(read_file((d / "r.json").string()))["memory"];
  ASSERT_TRUE(m.is_object()) << m;
  std::int64_t previous = 0, grown = 0, first_before = -1;
  // The maps may run side by side, taking turns: their peaks are in either order.
  const std::int64_t maps_peak = std::max(m["map_a"]["peak_bytes"].get<std::int64_t>(),
                                          m["map_b"]["peak_bytes"].get<std::int64_t>());
  for (const char* stage :
       {"read", "validate", "map_a", "map_b", "features", "overlay", "check", "export"}) {
    ASSERT_TRUE(m[stage].is_object()) << stage << " " << m;
    const std::int64_t peak = m[stage]["peak_bytes"], growth = m[stage]["growth_bytes"];
    EXPECT_GT(peak, 1 << 20) << stage;   // a process that read two meshes holds more than 1 MiB
    EXPECT_GE(peak, previous) << stage;  // the peak only grows
    EXPECT_GE(growth, 0) << stage;
    if (first_before < 0) first_before = peak - growth;
    if (std::string(stage) != "map_a") previous = std::string(stage) == "map_b" ? maps_peak : peak;
    grown += growth;
  }
  // The growths add up to the rise of the peak over the stages, and the total is the last peak.
  EXPECT_EQ(first_before + grown, previous);
  EXPECT_GE(m["total"].get<std::int64_t>(), previous);
  // Mapping and merging two meshes needs memory that reading them did not.
  EXPECT_GT(previous, m["read"]["peak_bytes"].get<std::int64_t>());
}

TEST(CliLimits, UnknownCommandIsNamedWithTheCommands) {
  const Outcome r = run("frobnicate " + q(kSmallA));
  EXPECT_EQ(r.code, 4);
  EXPECT_NE(r.err.find("'frobnicate' is not a command"), std::string::npos) << r.err;
  for (const char* cmd :
       {"check", "repair", "convert", "map", "features", "morph", "render", "view"}) {
    EXPECT_NE(r.err.find(cmd), std::string::npos) << cmd << ": " << r.err;
  }
  EXPECT_EQ(r.err.find("A subcommand is required"), std::string::npos) << r.err;
  const Outcome none = run("--quiet");
  EXPECT_EQ(none.code, 4);
  EXPECT_NE(none.err.find("no command given"), std::string::npos) << none.err;
  EXPECT_NE(none.err.find("morph"), std::string::npos) << none.err;
  const Outcome option = run("--bogus");
  EXPECT_EQ(option.code, 4);
  EXPECT_NE(option.err.find("unknown option '--bogus' and no command given"), std::string::npos)
      << option.err;
}

TEST(CliLimits, FramesDirWithoutFramesNamesTheMissingOption) {
  const fs::path d = fresh_dir("frames_dir");
  const Outcome r = run(morph_args(kSmallA, kSmallB, d / "m.glb") + " --frames-dir " +
                        q((d / "frames").string()));
  EXPECT_EQ(r.code, 4);
  EXPECT_NE(r.err.find("--frames-dir DIR needs --frames N"), std::string::npos) << r.err;
  EXPECT_TRUE(fs::is_empty(d));
}

TEST(CliLimits, RangeErrorsShortenLongNumbers) {
  // CLI11 prints a bound of 1.8e308 (--weld's) as its 309 digits, and echoes typed digits.
  const std::string digits300(300, '9');
  for (const std::string& args :
       {"features " + q(kSmallA) + " -o x.ply --crease-angle " + digits300,
        "morph " + q(kSmallA) + " " + q(kSmallB) + " -o x.glb --keyframes " + digits300,
        "repair " + q(kSmallA) + " -o x.obj --weld -1"}) {
    const Outcome r = run(args);
    EXPECT_EQ(r.code, 4) << args;
    EXPECT_LE(longest_digit_run(r.err), 15u) << r.err;
    EXPECT_NE(r.err.find("-digit number, about "), std::string::npos) << r.err;
  }
  const Outcome big = run("repair " + q(kSmallA) + " -o x.obj --weld -1");
  EXPECT_NE(big.err.find("(a 309-digit number, about 1.79e+308)"), std::string::npos) << big.err;
  // A short value stays as typed.
  const Outcome small = run("features " + q(kSmallA) + " -o x.ply --crease-angle 200");
  EXPECT_EQ(small.code, 4);
  EXPECT_NE(small.err.find("200"), std::string::npos) << small.err;
  EXPECT_EQ(small.err.find("digit number"), std::string::npos) << small.err;
}

// Whether the tool was built with AddressSanitizer, whose shadow memory needs far more address
// space than any ulimit -v below leaves (the out-of-memory test cannot run there).
#if defined(__SANITIZE_ADDRESS__)
constexpr bool kAddressSanitizer = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr bool kAddressSanitizer = true;
#else
constexpr bool kAddressSanitizer = false;
#endif
#else
constexpr bool kAddressSanitizer = false;
#endif

TEST(CliLimits, OutOfMemoryExits5NamingTheStageAndWritesNothing) {
  if (kAddressSanitizer) GTEST_SKIP() << "ulimit -v and AddressSanitizer's shadow memory";
  // The tool starts and reads the horse within 20 MB of address space here and maps it within
  // about 60 MB on one thread: 40 MB runs out while mapping.
  const fs::path d = fresh_dir("out_of_memory");
  const CliRun r =
      run_shell("ulimit -v 40000; " + cli_path() + " map " + q(shared_mesh("horse.ply")) + " -o " +
                q((d / "s.obj").string()) + " --report " + q((d / "r.json").string()) +
                " --threads 1 2>&1 >/dev/null");
  EXPECT_EQ(r.code, spheremorph::cli::kInternal) << r.out;
  EXPECT_NE(r.out.find("out of memory during stage '"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("nothing was written"), std::string::npos) << r.out;
  EXPECT_TRUE(fs::is_empty(d)) << "no output, no report, no temporary file";
}

TEST(CliLimits, ALongTubeIsCheckedAndRepairedOnASmallStack) {
  // Every traversal is iterative (robustness.md R5): a capped tube of 20000 segments, whose
  // faces form one path 120000 faces long, with a 256 KiB stack (a recursion that deep needs
  // megabytes).
  const int n = 20000;
  std::string obj;
  obj.reserve(static_cast<std::size_t>(n) * 100);
  for (int i = 0; i < n; ++i) {
    for (int k = 0; k < 3; ++k) {
      const double a = 2.0943951023931953 * k;
      obj += "v " + std::to_string(std::cos(a)) + " " + std::to_string(std::sin(a)) + " " +
             std::to_string(0.01 * i) + "\n";
    }
  }
  auto v = [](int ring, int k) { return std::to_string(3 * ring + k + 1); };
  for (int i = 0; i + 1 < n; ++i) {
    for (int k = 0; k < 3; ++k) {
      const int k1 = (k + 1) % 3;
      obj += "f " + v(i, k) + " " + v(i, k1) + " " + v(i + 1, k1) + "\n";
      obj += "f " + v(i, k) + " " + v(i + 1, k1) + " " + v(i + 1, k) + "\n";
    }
  }
  obj += "f " + v(0, 0) + " " + v(0, 2) + " " + v(0, 1) + "\n";
  obj += "f " + v(n - 1, 0) + " " + v(n - 1, 1) + " " + v(n - 1, 2) + "\n";
  const std::string tube = write_temp("long_tube.obj", obj);
  const fs::path d = fresh_dir("small_stack");
  const CliRun check = run_shell("ulimit -s 256; " + cli_path() + " check " + q(tube) + " 2>&1");
  EXPECT_EQ(check.code, 0) << check.out;
  EXPECT_NE(check.out.find("genus 0"), std::string::npos) << check.out;
  const CliRun repair = run_shell("ulimit -s 256; " + cli_path() + " repair " + q(tube) + " -o " +
                                  q((d / "r.obj").string()) + " --auto 2>&1");
  EXPECT_EQ(repair.code, 0) << repair.out;
}

TEST(CliLimits, ErrorsDocListsEveryCodeWithWhatToDo) {
  const std::string doc = read_file(std::string(SPHEREMORPH_CORPUS_DIR) + "/../../docs/errors.md");
  // The code table: | # | name | meaning | where | exit | what to do |
  ASSERT_NE(doc.find("| what to do |"), std::string::npos);
  for (int c = 1; c <= static_cast<int>(ErrorCode::Timeout); ++c) {
    const std::string name = error_code_name(static_cast<ErrorCode>(c));
    const std::string start = "| " + std::to_string(c) + " | `" + name + "` |";
    const std::size_t at = doc.find(start);
    ASSERT_NE(at, std::string::npos) << name;
    const std::string row = doc.substr(at, doc.find('\n', at) - at);
    // Six cells, the last (what to do) with words in it.
    std::vector<std::string> cells;
    std::stringstream ss(row.substr(1));
    for (std::string cell; std::getline(ss, cell, '|');) cells.push_back(cell);
    ASSERT_GE(cells.size(), 6u) << row;
    EXPECT_GE(cells[5].size(), 20u) << name << ": " << row;
  }
  // Every exit code, the new one included.
  for (int e = 0; e <= cli::kTimeout; ++e) {
    EXPECT_NE(doc.find("\n| " + std::to_string(e) + " | "), std::string::npos) << e;
  }
}
