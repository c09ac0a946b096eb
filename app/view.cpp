// spheremorph view OUT.glb [--port P] [--viewer-dir DIR]
//
// Checks that the file is a morph the viewer can play (read_morph_glb) and that the viewer page
// and its three.js are installed, then serves both on 127.0.0.1 and prints the URL. The page
// lives in the source tree (viewer/, SPHEREMORPH_VIEWER_DIR at compile time) unless --viewer-dir
// or the environment variable SPHEREMORPH_VIEWER_DIR names another. SIGINT and SIGTERM stop the
// server; that is the normal end of the command (exit 0).
#include <cctype>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "commands.h"
#include "exit_codes.h"
#include "http_server.h"
#include "spheremorph/core/errors.h"
#include "spheremorph/morph/morph_export.h"

namespace spheremorph::cli {
namespace {

namespace fs = std::filesystem;

volatile std::sig_atomic_t g_stop = 0;

extern "C" void on_stop_signal(int) { g_stop = 1; }

/// SIGINT and SIGTERM set g_stop; without SA_RESTART, so that poll() returns at once.
void install_stop_handlers() {
  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = 0;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

/// The viewer folder: --viewer-dir, else $SPHEREMORPH_VIEWER_DIR, else the source tree's.
fs::path viewer_dir(const ViewArgs& args) {
  if (!args.viewer_dir.empty()) return args.viewer_dir;
  if (const char* env = std::getenv("SPHEREMORPH_VIEWER_DIR"); env && *env) return env;
  return SPHEREMORPH_VIEWER_DIR;
}

/// A URL query value: every byte but the unreserved ones percent-encoded.
std::string url_encode(const std::string& s) {
  static const char* hex = "0123456789ABCDEF";
  std::string out;
  for (const unsigned char c : s) {
    if (std::isalnum(c) || c == '-' || c == '_' || c == '.' || c == '~') {
      out += static_cast<char>(c);
    } else {
      out += '%';
      out += hex[c >> 4];
      out += hex[c & 15];
    }
  }
  return out;
}

}  // namespace

int run_view(const ViewArgs& args, const Log& log) {
  // Everything is checked before the port is taken: a bad file never gets a URL.
  try {
    read_morph_glb(args.file);
  } catch (const Error& e) {
    log.error(std::string(e.what()) + " (view needs a morph .glb written by 'spheremorph morph')");
    return kUnreadable;
  }
  const fs::path dir = viewer_dir(args);
  if (!fs::is_regular_file(dir / "index.html")) {
    log.error("the viewer page " + (dir / "index.html").string() +
              " is missing (give the source tree's viewer/ folder with --viewer-dir or "
              "SPHEREMORPH_VIEWER_DIR)");
    return kServeFailed;
  }
  if (!fs::is_regular_file(dir / "node_modules" / "three" / "build" / "three.module.js")) {
    log.error("three.js is not installed in " + dir.string() + ": run 'cd " + dir.string() +
              " && npm ci' (or scripts/install-deps.sh)");
    return kServeFailed;
  }

  HttpListener listener = listen_local(args.port);
  if (listener.fd < 0) {
    log.error(listener.message +
              (listener.error == EADDRINUSE
                   ? " (another program serves on that port: pick another with --port P, or "
                     "--port 0 for any free one)"
                   : ""));
    return kServeFailed;
  }
  const std::string name = fs::path(args.file).filename().string();
  const std::string model = "/model/" + name;
  const HttpResolver resolve = [&](const std::string& path) -> std::string {
    if (path == "/") return (dir / "index.html").string();
    if (path == model) return args.file;
    return (dir / path.substr(1)).string();
  };
  install_stop_handlers();
  // The URL is the command's result: stdout, flushed, so a script can read it at once.
  std::printf("http://127.0.0.1:%d/?file=%s\n", listener.port, url_encode("model/" + name).c_str());
  std::fflush(stdout);
  log.info("view: serving " + args.file + " and the viewer in " + dir.string() +
           " on 127.0.0.1 only; Ctrl-C stops");
  serve_http(listener, resolve, g_stop, log);
  log.info("view: stopped");
  return kOk;
}

}  // namespace spheremorph::cli
