#pragma once
// A fork-join executor the sim's per-tick loops (sensing, world checks) can be handed so that a
// runner with a thread pool spreads them over its threads. The sim knows nothing of threads: it
// splits its work into chunks by a fixed static partition and reduces the chunks' results in chunk
// order, so what is computed never depends on the number of chunks or on which thread ran one.
#include <cstddef>
#include <functional>

namespace swarmnav::sim {

class ParallelFor {
 public:
  /// f(chunk, begin, end) over [0, n).
  using Chunk = std::function<void(int, std::size_t, std::size_t)>;

  virtual ~ParallelFor() = default;
  /// Number of chunks a run() may use, >= 1 (the runner's pool uses several per thread, handed
  /// out to whichever thread is free, so chunks run in any order on any thread).
  virtual int chunks() const = 0;
  /// Calls f(t, n t / T, n (t + 1) / T) for every chunk t in [0, T = chunks()), possibly
  /// concurrently, and returns when every call has returned; with n < min_parallel (or one chunk)
  /// it calls f(0, 0, n) alone on the calling thread. f must not throw.
  virtual void run(std::size_t n, const Chunk& f, std::size_t min_parallel) = 0;
};

}  // namespace swarmnav::sim
