// Fuzz target: validation and every repair. The input (the first byte picks the repairs and the
// reader, the rest is the file) is parsed, prepared with those opt-in repairs and the lossless
// fixes, and the outcome is held to what the repairs promise:
// - a soup that is usable as read is still usable after the lossless fixes (a fix never breaks a
//   usable mesh);
// - when the result is usable, validating it again finds it usable, and preparing it again (no
//   repairs) keeps it usable and does not change its counts (the fixes are idempotent);
// - nothing but spheremorph::Error leaves the library.
// A violation aborts (a finding).
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "fuzz_input.h"
#include "spheremorph/core/errors.h"
#include "spheremorph/io/io.h"
#include "spheremorph/prepare/repair.h"
#include "spheremorph/prepare/validate.h"

namespace {
void require(bool ok) {
  if (!ok) std::abort();
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace spheremorph;
  if (size < 2) return 0;
  const std::uint8_t choice = data[0], format_choice = data[1];
  RepairOptions repairs;
  repairs.split_nonmanifold = (choice & 1) != 0;
  repairs.remove_degenerate = (choice & 2) != 0;
  repairs.largest_component = (choice & 4) != 0;
  repairs.reorient = (choice & 8) != 0;
  repairs.fill_holes = (choice & 16) != 0;
  repairs.weld_epsilon = (choice & 32) != 0 ? 1e-3 : 0.0;
  const Format format = fuzz::kFormats[format_choice % 7];
  const std::string_view bytes(reinterpret_cast<const char*>(data + 2), size - 2);
  try {
    const PolygonSoup soup = parse_soup(bytes, format, "fuzz", fuzz::small_read_limits(20000));
    const PrepareResult lossless = prepare(soup);
    if (lossless.before.usable()) require(lossless.after.usable());
    const PrepareResult repaired = prepare(soup, repairs);
    if (repaired.usable()) {
      require(validate(repaired.soup).usable());
      const PrepareResult again = prepare(repaired.soup);
      require(again.usable());
      require(again.after.vertices == repaired.after.vertices &&
              again.after.faces == repaired.after.faces);
    }
  } catch (const Error&) {
    // a clean, named refusal
  }
  return 0;
}
