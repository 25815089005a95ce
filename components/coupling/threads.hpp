#pragma once
// How many OpenMP threads a coupling loop over n particles uses. An explicit request (> 0) is
// honoured (at most one thread per particle); 0 means omp_get_max_threads(), but only with at
// least min_per_thread particles per thread: for small clouds a parallel region costs more than
// it saves (on a loaded 2-core machine the spinning workers made a 1440-particle test 8x slower).
// The count depends only on the request, n and the OpenMP setting, so a run is deterministic.
#include <omp.h>

#include <algorithm>
#include <cstddef>

namespace vb::gas {

inline int coupling_threads(int requested, std::size_t n, std::size_t min_per_thread = 10000) {
  if (requested > 0) return int(std::max<std::size_t>(1, std::min<std::size_t>(std::size_t(requested), n)));
  const std::size_t most = std::max<std::size_t>(1, n / min_per_thread);
  return int(std::max<std::size_t>(1, std::min<std::size_t>(std::size_t(std::max(1, omp_get_max_threads())), most)));
}

}  // namespace vb::gas
