// wait_policy.cpp: wait_policy.h.
//
// The optimisers run many short parallel regions (one per colour class of a sweep). libgomp's
// default lets an idle thread spin between them, which costs little on a quiet machine and a
// great deal on a busy one: two `morph --features auto` of the human pair side by side on the
// project's 2-core machine took 20 s each with spinning threads and 6.9 s each with sleeping ones
// (docs/limits.md). The variable cannot be set from main (libgomp has read it by then), and
// setting it earlier, in an ELF pre-initialiser, runs before the C library is ready; so the
// command runs itself again with the variable set. A value the user set is kept.
#include "wait_policy.h"

#include <unistd.h>

#include <cstdlib>

namespace spheremorph::cli {

void sleep_while_waiting(char** argv) {
  if (std::getenv("OMP_WAIT_POLICY") != nullptr) return;
  if (setenv("OMP_WAIT_POLICY", "passive", 0) != 0) return;
  execv("/proc/self/exe", argv);
  // Still here: the exec failed. Run on with the policy libgomp already chose.
}

}  // namespace spheremorph::cli
