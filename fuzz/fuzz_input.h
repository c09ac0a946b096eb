// fuzz_input.h: what the fuzz targets share: the readers a first byte picks, small read limits,
// and a fuzz input read as a stream of choices (for the structured targets).
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "spheremorph/io/io.h"

namespace spheremorph::fuzz {

/// The reader a byte picks (Unknown: sniff the content): byte % 7.
inline constexpr Format kFormats[] = {Format::Unknown, Format::Obj,  Format::Off, Format::Ply,
                                      Format::Stl,     Format::Gltf, Format::Glb};

/// Read limits small enough that an out-of-memory report under the fuzzer is a real finding.
inline ReadOptions small_read_limits(std::int64_t faces) {
  ReadOptions options;
  options.max_vertices = options.max_faces = faces;
  options.max_corners = 4 * faces;
  options.max_face_corners = 1000;
  return options;
}

/// Each read takes the next bytes of the input; past its end every read gives 0, so any input,
/// the empty one included, decodes to something.

class Bytes {
 public:
  Bytes(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}

  std::uint8_t byte() { return pos_ < size_ ? data_[pos_++] : 0; }
  /// An integer in [0, n), n >= 1.
  unsigned below(unsigned n) { return byte() % n; }
  /// A double whose 8 bytes come from the input (any bit pattern, NaN and infinities included).
  double raw_double() {
    std::uint64_t bits = 0;
    for (int k = 0; k < 8; ++k) bits |= std::uint64_t{byte()} << (8 * k);
    double x;
    std::memcpy(&x, &bits, sizeof x);
    return x;
  }
  /// A fraction in [0, 1] in steps of 1/255.
  double unit() { return byte() / 255.0; }
  bool done() const { return pos_ >= size_; }

 private:
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t pos_ = 0;
};

}  // namespace spheremorph::fuzz
