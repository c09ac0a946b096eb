// glb_bytes.h: a GLB file's bytes in the pieces it is made of, so that a file of gigabytes is
// written piece by piece and never joined in memory.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace spheremorph {

/// The bytes of a GLB file, in order: `head` (the 12-byte header, the JSON chunk and the BIN
/// chunk's 8-byte header), `bin` (the BIN chunk's data, moved out of the model it was built in)
/// and `tail` (the BIN chunk's padding to 4 bytes).
struct GlbBytes {
  std::string head;
  std::vector<unsigned char> bin;
  std::string tail;

  /// The length of the file.
  std::size_t size() const { return head.size() + bin.size() + tail.size(); }
  /// The three pieces as views (valid while this object lives and is not changed), for
  /// StagedOutputs::stage and write_file_atomically.
  std::vector<std::string_view> pieces() const {
    return {head, {reinterpret_cast<const char*>(bin.data()), bin.size()}, tail};
  }
  /// The whole file in one string (a copy: for small files and tests).
  std::string joined() const {
    std::string out;
    out.reserve(size());
    for (const std::string_view p : pieces()) out.append(p);
    return out;
  }
};

}  // namespace spheremorph
