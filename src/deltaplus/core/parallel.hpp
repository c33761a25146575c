#pragma once
// OpenMP helpers. Every loop in deltaplus is a gather (one particle writes its own result),
// so results do not depend on the number of threads. Reductions that must be reproducible
// bit for bit (sums) go through deterministic_sum, whose summation order is fixed by the
// data size and not by the thread count.
#include <algorithm>
#include <cstddef>
#include <vector>
#ifdef _OPENMP
#include <omp.h>
#endif

namespace dp {

inline int max_threads() {
#ifdef _OPENMP
  return omp_get_max_threads();
#else
  return 1;
#endif
}

inline void set_threads(int n) {
#ifdef _OPENMP
  if (n > 0) omp_set_num_threads(n);
#else
  (void)n;
#endif
}

/// Sum f(i) for i in [0, n) in fixed-size blocks, then the block sums in order:
/// the same bits for any thread count.
template <class F>
double deterministic_sum(std::size_t n, F&& f) {
  constexpr std::size_t block = 2048;
  const std::size_t nb = (n + block - 1) / block;
  std::vector<double> partial(nb, 0.0);
#pragma omp parallel for schedule(static)
  for (std::size_t b = 0; b < nb; ++b) {
    double s = 0.0;
    const std::size_t end = std::min(n, (b + 1) * block);
    for (std::size_t i = b * block; i < end; ++i) s += f(i);
    partial[b] = s;
  }
  double total = 0.0;
  for (double s : partial) total += s;
  return total;
}

/// Maximum of f(i) over [0, n) (max is exact, so any order gives the same bits).
template <class F>
double parallel_max(std::size_t n, F&& f, double init = 0.0) {
  double m = init;
#pragma omp parallel for schedule(static) reduction(max : m)
  for (std::size_t i = 0; i < n; ++i) m = std::max(m, f(i));
  return m;
}

}  // namespace dp
