// Runs independent tasks at once, one per OpenMP thread. Used where a stage makes several results from
// the same input (the surface with holes and the one with holes and gap; the cast, the fea model and the
// reference solid): each task runs serially inside (nested OpenMP regions are inactive), the set in
// about the time of the longest on two cores.
#pragma once

#include <chrono>
#include <exception>
#include <functional>
#include <vector>

namespace orthocast::geometry {

/// Runs every task, largest first is best (they are handed out in order); the first exception a task
/// throws is rethrown once all are done. `seconds`, when given, receives each task's own wall time.
inline void run_concurrently(const std::vector<std::function<void()>>& tasks,
                             std::vector<double>* seconds = nullptr) {
  const int n = static_cast<int>(tasks.size());
  std::vector<std::exception_ptr> errors(tasks.size());
  std::vector<double> own(tasks.size(), 0.0);
#pragma omp parallel for schedule(dynamic, 1)
  for (int i = 0; i < n; ++i) {
    const auto start = std::chrono::steady_clock::now();
    try {
      tasks[i]();
    } catch (...) {
      errors[i] = std::current_exception();
    }
    own[i] = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
  for (const std::exception_ptr& e : errors)
    if (e) std::rethrow_exception(e);
  if (seconds) *seconds = own;
}

}  // namespace orthocast::geometry
