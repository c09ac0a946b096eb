// output_files.h: checking where outputs go before any work, and writing several outputs all or
// none.
//
// A command that writes several files (a mesh and its report, a morph's frames and its .glb)
// checks every path first (check_output_file, check_output_folder), does its work, then stages
// every file as a temporary file beside its destination and renames them all at the end
// (StagedOutputs::commit). A failure before the renames leaves nothing: the temporaries and the
// folders made for them are removed.
//
// Symbolic links: an output path that is a symbolic link is written THROUGH the link: the file
// the link (finally) names is replaced atomically and the link itself stays. A link that names
// nothing yet creates its target (its folder must exist).
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace spheremorph {

/// The file a write to `path` replaces: `path` itself, or, when it is a symbolic link, the file
/// at the end of its chain of links (a relative link resolves against the link's own folder).
/// \throw Error(Io) naming `path` for a chain of more than 40 links (a loop).
std::string write_target(const std::string& path);

/// Checks, before any work, that a file can be written at `path`: the path is not empty; it
/// (or its link's target) is not a folder nor anything but a regular file (FIFO, device,
/// socket); its folder exists, is a folder, and a file can be created there (a probe file is
/// created and removed at once).
/// \throw Error(Io) naming `path` and what is wrong.
void check_output_file(const std::string& path);

/// Checks, before any work, that files can be written in the folder `dir`: it is a folder where
/// a file can be created, or it does not exist and its nearest existing ancestor is such a
/// folder (so it can be created).
/// \throw Error(Io) naming `dir` and what is wrong.
void check_output_folder(const std::string& dir);

/// Outputs written all or none: each staged file is a finished temporary file beside its
/// destination (its link's target); commit() renames them all into place. Destroyed (or
/// discarded) without a commit, it removes its temporaries and the folders it created.
class StagedOutputs {
 public:
  StagedOutputs() = default;
  StagedOutputs(const StagedOutputs&) = delete;
  StagedOutputs& operator=(const StagedOutputs&) = delete;
  ~StagedOutputs() { discard(); }

  /// Creates the folder `dir` and its missing parents; the ones created here are removed again
  /// (when empty) unless commit() succeeds.
  /// \throw Error(Io) naming `dir` when it cannot be made or is not a folder.
  void create_folder(const std::string& dir);

  /// Writes `bytes` to a new temporary file beside the target of `path`.
  /// \throw Error(Io) naming `path` when the file cannot be created or written (the temporary
  ///        is removed).
  void stage(const std::string& path, std::string_view bytes);
  /// The same for a file given in consecutive pieces, written one after another (a large file
  /// need not be joined in memory first).
  void stage(const std::string& path, const std::vector<std::string_view>& pieces);

  /// Renames every staged file into place, in the order staged. Before the renames every file
  /// it replaces is kept under a temporary hard link, so that when a rename fails the files
  /// already renamed are put back (a new file removed, a replaced one restored) and nothing is
  /// left changed.
  /// \throw Error(Io) naming the path whose rename failed.
  void commit();

  /// Removes the staged temporaries and the folders created for them (what the destructor
  /// does); a no-op after commit(). Never throws.
  void discard() noexcept;

  /// The paths staged so far (as given to stage), in order.
  std::vector<std::string> paths() const;

 private:
  struct File {
    std::string path;    ///< as given
    std::string target;  ///< the file the rename replaces (write_target(path))
    std::string tmp;     ///< the staged bytes
  };
  std::vector<File> files_;
  std::vector<std::string> created_;  ///< folders made by create_folder, outermost first
  bool committed_ = false;
};

}  // namespace spheremorph
