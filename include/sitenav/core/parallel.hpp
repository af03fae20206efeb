#pragma once
/// \file A work queue over indices on a few threads: batches of independent jobs (the seeded
/// runs of a Monte Carlo study, the queries of a batch plan) that share read-only state.
#include <algorithm>
#include <atomic>
#include <cstddef>
#include <exception>
#include <stdexcept>
#include <thread>
#include <vector>

namespace sitenav {

/// The worker count that `requested` threads mean: `requested` itself, or every core
/// (std::thread::hardware_concurrency(), at least 1) when it is 0.
inline int workerThreads(int requested) {
  if (requested > 0) return requested;
  return static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

/// Calls `body(i)` once for every i in [0, n) on min(threads, n) workers (the calling thread
/// alone when that is 1), the indices taken in increasing order from one queue. After a call
/// throws, no worker takes a further index; when all have ended, the exception of the lowest
/// index is rethrown. `body` must be safe to call from several threads at once.
template <class Body>
void parallelFor(int n, int threads, Body&& body) {
  if (n < 0) throw std::invalid_argument("parallelFor: negative job count");
  std::vector<std::exception_ptr> errors(static_cast<std::size_t>(n));
  std::atomic<int> next{0};
  std::atomic<bool> failed{false};
  auto work = [&] {
    for (;;) {
      const int i = next.fetch_add(1);
      if (i >= n || failed.load()) return;
      try {
        body(i);
      } catch (...) {
        errors[static_cast<std::size_t>(i)] = std::current_exception();
        failed.store(true);
      }
    }
  };
  const int workers = std::max(1, std::min(threads, n));
  if (workers == 1) {
    work();  // no thread for the common single-core / n = 1 case
  } else {
    std::vector<std::thread> pool;
    pool.reserve(static_cast<std::size_t>(workers));
    for (int w = 0; w < workers; ++w) pool.emplace_back(work);
    for (auto& t : pool) t.join();
  }
  for (auto& e : errors)
    if (e) std::rethrow_exception(e);
}

}  // namespace sitenav
