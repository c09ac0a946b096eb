// mp4.cpp: find_ffmpeg and write_mp4 of image_files.h.
//
// The frames go as raw RGB on ffmpeg's standard input (posix_spawn and a pipe); ffmpeg encodes
// H.264 in yuv420p (what every player opens) into a temporary file beside the output, renamed
// over it only when ffmpeg succeeds. Its messages go to another temporary file, whose end the
// error quotes when it fails.
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "spheremorph/core/errors.h"
#include "spheremorph/render/image_files.h"

extern char** environ;

namespace spheremorph {
namespace {

std::string tail_of(const std::string& path, std::size_t bytes) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  std::string text = s.str();
  if (text.size() > bytes) text = "..." + text.substr(text.size() - bytes);
  while (!text.empty() && (text.back() == '\n' || text.back() == '\r')) text.pop_back();
  return text;
}

/// Writes all of `data` to fd; false when the reader went away.
bool write_all(int fd, const std::uint8_t* data, std::size_t size) {
  while (size > 0) {
    const ssize_t n = ::write(fd, data, size);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    data += n;
    size -= static_cast<std::size_t>(n);
  }
  return true;
}

}  // namespace

std::string find_ffmpeg() {
  const char* path = std::getenv("PATH");
  if (path == nullptr) return "";
  std::stringstream dirs(path);
  std::string dir;
  while (std::getline(dirs, dir, ':')) {
    if (dir.empty()) continue;
    const std::string candidate = dir + "/ffmpeg";
    if (::access(candidate.c_str(), X_OK) == 0) return candidate;
  }
  return "";
}

void write_mp4(const std::string& path, const std::vector<Image>& frames, double fps,
               const std::string& ffmpeg) {
  if (frames.empty()) throw Error(ErrorCode::InvalidArgument, "write_mp4: no frames");
  if (!(fps > 0 && fps <= 240))
    throw Error(ErrorCode::InvalidArgument,
                "write_mp4: fps " + std::to_string(fps) + " is not in (0, 240]");
  const int w = frames.front().width, h = frames.front().height;
  for (const Image& f : frames) {
    if (f.width != w || f.height != h ||
        f.rgb.size() != static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 3 || w < 1 ||
        h < 1)
      throw Error(ErrorCode::InvalidArgument, "write_mp4: frames of different sizes");
  }
  if (ffmpeg.empty())
    throw Error(ErrorCode::Io, path +
                                   ": writing MP4 needs ffmpeg on PATH, and there is none "
                                   "(Debian: apt-get install ffmpeg); .gif and .png need nothing");

  const std::string partial = path + ".partial-" + std::to_string(::getpid()) + ".mp4";
  const std::string messages = path + ".ffmpeg-" + std::to_string(::getpid()) + ".log";
  const std::string size = std::to_string(w) + "x" + std::to_string(h);
  const std::string rate = std::to_string(fps);
  // yuv420p needs even sizes: pad by one pixel where odd.
  std::vector<std::string> args = {ffmpeg,
                                   "-hide_banner",
                                   "-loglevel",
                                   "error",
                                   "-y",
                                   "-f",
                                   "rawvideo",
                                   "-pix_fmt",
                                   "rgb24",
                                   "-s",
                                   size,
                                   "-r",
                                   rate,
                                   "-i",
                                   "-",
                                   "-vf",
                                   "pad=ceil(iw/2)*2:ceil(ih/2)*2",
                                   "-c:v",
                                   "libx264",
                                   "-pix_fmt",
                                   "yuv420p",
                                   "-movflags",
                                   "+faststart",
                                   "-f",
                                   "mp4",
                                   partial};
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);

  int pipe_fds[2];
  if (::pipe(pipe_fds) != 0)
    throw Error(ErrorCode::Io, path + ": cannot make a pipe to ffmpeg: " + std::strerror(errno));
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, pipe_fds[0], 0);
  posix_spawn_file_actions_addclose(&actions, pipe_fds[1]);
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 2, messages.c_str(), O_WRONLY | O_CREAT | O_TRUNC,
                                   0644);
  pid_t child = 0;
  const int spawned = posix_spawn(&child, ffmpeg.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  ::close(pipe_fds[0]);
  if (spawned != 0) {
    ::close(pipe_fds[1]);
    throw Error(ErrorCode::Io, path + ": cannot run " + ffmpeg + ": " + std::strerror(spawned));
  }
  // A reader that quits early must not kill us with SIGPIPE.
  struct sigaction ignore {
  }, previous{};
  ignore.sa_handler = SIG_IGN;
  sigaction(SIGPIPE, &ignore, &previous);
  bool fed = true;
  for (const Image& f : frames) {
    if (!(fed = write_all(pipe_fds[1], f.rgb.data(), f.rgb.size()))) break;
  }
  ::close(pipe_fds[1]);
  sigaction(SIGPIPE, &previous, nullptr);
  int status = 0;
  while (::waitpid(child, &status, 0) < 0 && errno == EINTR) {
  }
  const bool ok = fed && WIFEXITED(status) && WEXITSTATUS(status) == 0;
  const std::string said = tail_of(messages, 600);
  std::error_code ignored;
  std::filesystem::remove(messages, ignored);
  if (!ok) {
    std::filesystem::remove(partial, ignored);
    throw Error(ErrorCode::Io,
                path + ": ffmpeg failed" +
                    (WIFEXITED(status) ? " (exit " + std::to_string(WEXITSTATUS(status)) + ")"
                                       : std::string(" (killed)")) +
                    (said.empty() ? std::string() : ": " + said));
  }
  std::error_code renamed;
  std::filesystem::rename(partial, path, renamed);
  if (renamed) {
    std::filesystem::remove(partial, ignored);
    throw Error(ErrorCode::Io, path + ": cannot move the MP4 into place: " + renamed.message());
  }
}

}  // namespace spheremorph
