// side_by_side.h: two independent pieces of work on two threads, or one after the other.
#pragma once

#include <exception>

namespace spheremorph::detail {

/// Runs first() and second(): side by side on two OpenMP threads when `together`, otherwise one
/// after the other. Both always run; then the first's exception, if any, is rethrown before the
/// second's, so that which one is reported does not depend on which failed sooner.
template <class First, class Second>
void side_by_side(bool together, First&& first, Second&& second) {
  std::exception_ptr error[2];
  auto run = [&error](int k, auto& work) {
    try {
      work();
    } catch (...) {
      error[k] = std::current_exception();
    }
  };
#pragma omp parallel sections num_threads(2) if (together)
  {
#pragma omp section
    run(0, first);
#pragma omp section
    run(1, second);
  }
  for (const std::exception_ptr& e : error) {
    if (e) std::rethrow_exception(e);
  }
}

}  // namespace spheremorph::detail
