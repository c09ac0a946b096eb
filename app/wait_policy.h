// wait_policy.h: the command's OpenMP threads sleep, rather than spin, while they wait for work.
#pragma once

namespace spheremorph::cli {

/// When OMP_WAIT_POLICY is not set, sets it to "passive" and runs the command again in the same
/// process (execv of /proc/self/exe with the same arguments): libgomp reads the variable once,
/// before main. Returns only when it did not (the variable was set, or the exec failed: then the
/// command runs with the default policy). Call first in main.
void sleep_while_waiting(char** argv);

}  // namespace spheremorph::cli
