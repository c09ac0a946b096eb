// Fuzz target: any bytes through every reader, then validation and the lossless fixes.
// Nothing may crash, hang, leak or read out of bounds; the only exception allowed out of the
// library is spheremorph::Error.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "fuzz_input.h"
#include "spheremorph/io/io.h"
#include "spheremorph/prepare/repair.h"
#include "spheremorph/prepare/validate.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace spheremorph;
  if (size == 0) return 0;
  // The first byte picks the reader (or content sniffing), the rest is the file.
  const Format format = fuzz::kFormats[data[0] % 7];
  const std::string_view bytes(reinterpret_cast<const char*>(data + 1), size - 1);
  try {
    PolygonSoup soup = parse_soup(bytes, format, "fuzz", fuzz::small_read_limits(100000));
    if (soup.face_count() <= 20000) {
      PrepareResult p = prepare(soup);
      (void)p.usable();
    }
  } catch (const Error&) {
    // a clean, named refusal is the expected outcome for most inputs
  }
  return 0;
}
