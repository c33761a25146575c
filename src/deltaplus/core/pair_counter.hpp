#pragma once
// Counts neighbour pairs visited by the sweeps, one cache-line-padded counter per OpenMP
// thread (no atomics, no false sharing). The total is an integer sum: exact and the same for
// any thread count.
#include <cstdint>
#include <vector>

#include "deltaplus/core/parallel.hpp"

namespace dp {

class PairCounter {
 public:
  PairCounter() : slots_(static_cast<std::size_t>(max_threads_ever())) {}

  /// Add n pairs to the calling thread's counter (called once per particle, not per pair).
  void add(std::uint64_t n) const { slots_[static_cast<std::size_t>(thread_id())].n += n; }

  [[nodiscard]] std::uint64_t total() const {
    std::uint64_t t = 0;
    for (const auto& s : slots_) t += s.n;
    return t;
  }

  void reset() {
    for (auto& s : slots_) s.n = 0;
  }

 private:
  struct alignas(64) Slot {
    std::uint64_t n = 0;
  };
  static int thread_id() {
#ifdef _OPENMP
    return omp_get_thread_num();
#else
    return 0;
#endif
  }
  static int max_threads_ever() {
#ifdef _OPENMP
    return std::max(omp_get_max_threads(), omp_get_num_procs()) + 64;  // room for later set_threads
#else
    return 1;
#endif
  }
  mutable std::vector<Slot> slots_;
};

}  // namespace dp
