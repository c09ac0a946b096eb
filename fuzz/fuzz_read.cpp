// Fuzz target: any bytes through every reader, then validation and the lossless fixes.
// Nothing may crash, hang, leak or read out of bounds; the only exception allowed out of the
// library is spheremorph::Error.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "spheremorph/io/io.h"
#include "spheremorph/prepare/repair.h"
#include "spheremorph/prepare/validate.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace spheremorph;
  if (size == 0) return 0;
  // The first byte picks the reader (or content sniffing), the rest is the file.
  static constexpr Format kFormats[] = {Format::Unknown, Format::Obj,  Format::Off, Format::Ply,
                                        Format::Stl,     Format::Gltf, Format::Glb};
  const Format format = kFormats[data[0] % 7];
  const std::string_view bytes(reinterpret_cast<const char*>(data + 1), size - 1);
  ReadOptions options;
  // Small limits keep out-of-memory reports meaningful under the fuzzer.
  options.max_vertices = options.max_faces = 100000;
  options.max_corners = 400000;
  options.max_face_corners = 1000;
  try {
    PolygonSoup soup = parse_soup(bytes, format, "fuzz", options);
    if (soup.face_count() <= 20000) {
      PrepareResult p = prepare(soup);
      (void)p.usable();
    }
  } catch (const Error&) {
    // a clean, named refusal is the expected outcome for most inputs
  }
  return 0;
}
