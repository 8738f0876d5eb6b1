// Chunked parallel loops for the particle updates, on OpenMP.
//
// run(n, chunk, f) calls f(begin, end, chunk_index, thread_index) for the chunks
// [c chunk, min(n, (c+1) chunk)) of [0, n), distributed one chunk at a time
// (schedule(dynamic, 1)), so a thread that is descheduled on a shared core holds up only the
// chunk it is running. Results do not depend on the thread count or on which thread ran a
// chunk as long as each index writes only its own outputs (gather loops) and reductions are
// combined per chunk in chunk order (see solver.cpp). The loops need OMP_WAIT_POLICY=PASSIVE on
// shared machines (tools.env): spinning threads collapsed throughput there.
#pragma once
#include <omp.h>

#include <algorithm>
#include <cstddef>

namespace slidechain::sph {

class WorkPool {
 public:
  // threads <= 0: omp_get_max_threads() (OMP_NUM_THREADS)
  explicit WorkPool(int threads = 0) : threads_(threads > 0 ? threads : omp_get_max_threads()) {}

  int threads() const { return threads_; }
  static size_t chunks(size_t n, size_t chunk) { return chunk == 0 ? 1 : (n + chunk - 1) / chunk; }

  template <class F>
  void run(size_t n, size_t chunk, F&& f) const {
    if (n == 0) return;
    if (chunk == 0) chunk = n;
    const long nc = static_cast<long>(chunks(n, chunk));
    if (nc == 1 || threads_ == 1) {
      for (long c = 0; c < nc; ++c)
        f(c * chunk, std::min(n, (c + 1) * chunk), static_cast<size_t>(c), 0);
      return;
    }
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads_)
    for (long c = 0; c < nc; ++c)
      f(c * chunk, std::min(n, (c + 1) * chunk), static_cast<size_t>(c), omp_get_thread_num());
  }

 private:
  int threads_;
};

// The step's loops (solver.cpp, the Verlet lists of neighbours.cpp) run on a WorkPool in chunks
// claimed one at a time: 64 particles of a loop over neighbours (~10 us of work), 4096 elements
// of a streaming loop (shorter loops run on the calling thread alone). Every particle writes
// only its own results (gather) and reductions are combined per chunk in chunk order, so the
// output does not depend on the thread count or on which thread ran which chunk.
constexpr size_t kChunk = 64;
constexpr size_t kStream = 4096;

}  // namespace slidechain::sph
