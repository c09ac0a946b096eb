// output_files.cpp: output paths checked before the work, files staged beside their targets and
// renamed into place together (write_file_atomically is the one-file case).
#include "spheremorph/io/output_files.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "io/readers.h"
#include "spheremorph/core/errors.h"
#include "spheremorph/io/io.h"

namespace spheremorph {

namespace fs = std::filesystem;

namespace {

[[noreturn]] void fail_io(const std::string& path, const std::string& message) {
  throw Error(ErrorCode::Io, message, Location{path});
}

/// The folder of a file path ("." for a bare name).
fs::path folder_of(const fs::path& file) {
  return file.has_parent_path() ? file.parent_path() : fs::path(".");
}

/// Creates a new file beside `target` with open(O_CREAT | O_EXCL, 0666), so that the process
/// umask applies as for any new file (mkstemp would force 0600, and reading the umask races with
/// other threads). The name is short and hidden: ".<stem>.tmp-<pid>-<n>", with the stem cut to
/// keep the whole name well under NAME_MAX. Returns the descriptor, or -1 with errno set.
int create_temp_beside(const fs::path& target, std::string& tmp_path) {
  static std::atomic<unsigned> counter{0};
  const fs::path dir = folder_of(target);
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

/// Creates and removes a probe file in `dir` (which exists and is a folder).
/// \throw Error(Io) naming `shown` when no file can be created there.
void probe_folder(const fs::path& dir, const std::string& shown) {
  std::string tmp;
  const int fd = create_temp_beside(dir / "probe", tmp);
  if (fd < 0) {
    fail_io(shown,
            "cannot create a file in the folder '" + dir.string() + "': " + std::strerror(errno));
  }
  ::close(fd);
  ::unlink(tmp.c_str());
}

}  // namespace

std::string write_target(const std::string& path) {
  fs::path p(path);
  for (int hops = 0; hops <= 40; ++hops) {
    std::error_code ec;
    if (!fs::is_symlink(fs::symlink_status(p, ec))) return p.string();
    const fs::path next = fs::read_symlink(p, ec);
    if (ec) fail_io(path, "cannot read the symbolic link '" + p.string() + "': " + ec.message());
    p = next.is_absolute() ? next : folder_of(p) / next;
  }
  fail_io(path, "more than 40 symbolic links in a chain (a loop?)");
}

void check_output_file(const std::string& path) {
  if (path.empty()) fail_io(path, "the output path is empty");
  const std::string target = write_target(path);
  const std::string via = target == path ? "" : " (the target of the symbolic link)";
  struct stat st {};
  if (::lstat(target.c_str(), &st) == 0) {
    if (!S_ISREG(st.st_mode)) {
      fail_io(path, "'" + target + "'" + via + " is " + detail::file_kind(st.st_mode) +
                        "; an output must be a regular file or a new name");
    }
  } else if (errno != ENOENT && errno != ENOTDIR) {  // ENOTDIR: the folder check says which
    fail_io(path, "cannot look at '" + target + "'" + via + ": " + std::strerror(errno));
  }
  const fs::path dir = folder_of(target);
  if (::stat(dir.c_str(), &st) != 0) {
    fail_io(path, "the output folder '" + dir.string() + "' " +
                      (errno == ENOENT ? std::string("does not exist") : std::strerror(errno)));
  }
  if (!S_ISDIR(st.st_mode)) fail_io(path, "'" + dir.string() + "' is not a folder");
  probe_folder(dir, path);
}

void check_output_folder(const std::string& dir) {
  if (dir.empty()) fail_io(dir, "the output folder is empty");
  fs::path p(dir);
  for (;;) {
    struct stat st {};
    if (::stat(p.c_str(), &st) == 0) {
      if (!S_ISDIR(st.st_mode)) {
        fail_io(dir, "'" + p.string() + "' is not a folder");
      }
      probe_folder(p, dir);
      return;
    }
    if (errno != ENOENT && errno != ENOTDIR) {
      fail_io(dir, "cannot look at '" + p.string() + "': " + std::strerror(errno));
    }
    const fs::path parent = p.has_parent_path() ? p.parent_path() : fs::path(".");
    if (parent == p) fail_io(dir, "no existing folder above it");
    p = parent;
  }
}

void StagedOutputs::create_folder(const std::string& dir) {
  // The missing folders, innermost first, then made outermost first.
  std::vector<fs::path> missing;
  for (fs::path p(dir); !p.empty();) {
    struct stat st {};
    if (::stat(p.c_str(), &st) == 0) {
      if (!S_ISDIR(st.st_mode)) fail_io(dir, "'" + p.string() + "' is not a folder");
      break;
    }
    missing.push_back(p);
    if (!p.has_parent_path() || p.parent_path() == p) break;
    p = p.parent_path();
  }
  for (auto it = missing.rbegin(); it != missing.rend(); ++it) {
    if (::mkdir(it->c_str(), 0777) != 0 && errno != EEXIST) {
      fail_io(dir, "cannot create the folder '" + it->string() + "': " + std::strerror(errno));
    }
    created_.push_back(it->string());
  }
}

void StagedOutputs::stage(const std::string& path, std::string_view bytes) {
  stage(path, std::vector<std::string_view>{bytes});
}

void StagedOutputs::stage(const std::string& path, const std::vector<std::string_view>& pieces) {
  File file{path, write_target(path), ""};
  const int fd = create_temp_beside(fs::path(file.target), file.tmp);
  if (fd < 0) {
    fail_io(path, std::string("cannot create a temporary file: ") + std::strerror(errno));
  }
  const auto fail = [&](const char* what, int err) {
    ::unlink(file.tmp.c_str());
    fail_io(path, std::string(what) + ": " + std::strerror(err));
  };
  for (const std::string_view bytes : pieces) {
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
  }
  if (::close(fd) != 0) fail("close failed", errno);
  files_.push_back(std::move(file));
}

void StagedOutputs::commit() {
  // Keep every file about to be replaced under a hard link, so a failed rename can be undone.
  std::vector<std::string> backup(files_.size());
  std::vector<char> existed(files_.size(), 0);
  for (std::size_t i = 0; i < files_.size(); ++i) {
    struct stat st {};
    if (::lstat(files_[i].target.c_str(), &st) != 0 || !S_ISREG(st.st_mode)) continue;
    existed[i] = 1;
    std::string tmp;
    const int fd = create_temp_beside(fs::path(files_[i].target), tmp);
    if (fd < 0) continue;  // no backup: the rename still replaces the file atomically
    ::close(fd);
    ::unlink(tmp.c_str());
    if (::link(files_[i].target.c_str(), tmp.c_str()) == 0) backup[i] = tmp;
  }
  for (std::size_t i = 0; i < files_.size(); ++i) {
    if (std::rename(files_[i].tmp.c_str(), files_[i].target.c_str()) == 0) continue;
    const int err = errno;
    bool undone = true;
    for (std::size_t j = 0; j < i; ++j) {  // undo the renames done
      if (!backup[j].empty()) {
        undone = std::rename(backup[j].c_str(), files_[j].target.c_str()) == 0 && undone;
        backup[j].clear();
      } else if (!existed[j]) {
        ::unlink(files_[j].target.c_str());
      } else {
        undone = false;  // replaced, and no hard link could keep the old file
      }
    }
    for (const std::string& b : backup) {
      if (!b.empty()) ::unlink(b.c_str());
    }
    files_.erase(files_.begin(), files_.begin() + static_cast<std::ptrdiff_t>(i));
    fail_io(files_.front().path, std::string("cannot rename into place: ") + std::strerror(err) +
                                     (undone ? " (no output was changed)"
                                             : " (an earlier output could not be put back)"));
  }
  for (const std::string& b : backup) {
    if (!b.empty()) ::unlink(b.c_str());
  }
  committed_ = true;
  files_.clear();
  created_.clear();
}

void StagedOutputs::discard() noexcept {
  if (committed_) return;
  for (const File& f : files_) ::unlink(f.tmp.c_str());
  files_.clear();
  for (auto it = created_.rbegin(); it != created_.rend(); ++it) ::rmdir(it->c_str());
  created_.clear();
}

std::vector<std::string> StagedOutputs::paths() const {
  std::vector<std::string> out;
  out.reserve(files_.size());
  for (const File& f : files_) out.push_back(f.path);
  return out;
}

void write_file_atomically(const std::string& path, std::string_view bytes) {
  write_file_atomically(path, std::vector<std::string_view>{bytes});
}

void write_file_atomically(const std::string& path, const std::vector<std::string_view>& pieces) {
  StagedOutputs out;
  out.stage(path, pieces);
  out.commit();
}

}  // namespace spheremorph
