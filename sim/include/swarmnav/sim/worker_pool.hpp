#pragma once
// A thread pool that runs ParallelFor's fork-joins (parallel_for.hpp): what the runners hand the
// sim's per-tick loops (indoor: sensing, agents, world checks; outdoor: the vehicles' integration).
#include "swarmnav/sim/parallel_for.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <thread>
#include <vector>

namespace swarmnav::sim {

// Fork-join over [0, n) in C fixed chunks, chunk c = [n c / C, n (c+1) / C), C = kChunksPerThread
// x threads. The threads (the caller and the workers) take chunks from a shared counter, so a
// thread that is slow or descheduled (the machine is shared) holds up at most the chunk it is in,
// and uneven work evens out. Which thread computes a chunk never changes what is computed, and
// the sim reduces per-chunk results in chunk order, so results are identical for any thread count.
// A worker that finishes spins for a short while before it sleeps on the condition variable: the
// next fork-join of the tick usually comes within that time, and waking a sleeping thread costs
// far more than the spin.
class WorkerPool final : public ParallelFor {
 public:
  using Chunk = ParallelFor::Chunk;  // (chunk, begin, end)

  explicit WorkerPool(int threads)
      : threads_(std::max(1, threads)), chunks_(threads_ == 1 ? 1 : kChunksPerThread * threads_) {
    for (int t = 1; t < threads_; ++t) workers_.emplace_back([this] { loop(); });
  }
  ~WorkerPool() {
    {
      std::lock_guard<std::mutex> lock(mu_);
      stop_.store(true, std::memory_order_relaxed);
      ticket_.fetch_add(kGenerationOne, std::memory_order_release);
    }
    cv_.notify_all();
    for (auto& w : workers_) w.join();
  }
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  int threads() const { return threads_; }
  int chunks() const override { return chunks_; }
  void run(std::size_t n, const Chunk& f, std::size_t min_parallel) override { run_chunks(n, f, min_parallel); }

  /// f(c, n c / C, n (c+1) / C) for every chunk c in [0, C = chunks()); serial (one chunk 0 =
  /// [0, n)) when n < min_parallel or there is one thread.
  void run_chunks(std::size_t n, const Chunk& f, std::size_t min_parallel) {
    if (threads_ == 1 || n < min_parallel) {
      f(0, 0, n);
      return;
    }
    job_ = &f;
    n_ = n;
    grab_ = n >= kSmallJob ? 1 : chunks_ / threads_;
    done_.store(0, std::memory_order_relaxed);
    // New generation, chunk counter 0: publishes job_ and n_ to the workers that take a chunk.
    const std::uint64_t gen = (ticket_.load(std::memory_order_relaxed) >> kChunkBits) + 1;
    ticket_.store(gen << kChunkBits, std::memory_order_seq_cst);  // seq_cst: ordered before the sleepers_ load
    if (sleepers_.load(std::memory_order_seq_cst) > 0) {
      std::lock_guard<std::mutex> lock(mu_);
      cv_.notify_all();
    }
    work(gen);
    // Wait for the chunks other threads took (usually the last one or two).
    for (unsigned spins = 0; done_.load(std::memory_order_acquire) < chunks_; ++spins) {
      if (spins < 4096) pause();
      else std::this_thread::yield();
    }
    job_ = nullptr;
  }

 private:
  static constexpr int kChunksPerThread = 8;
  static constexpr std::size_t kSmallJob = 512;  // items; below this each thread takes its share at once
  static constexpr int kChunkBits = 16;          // ticket = generation << kChunkBits | next chunk
  static constexpr std::uint64_t kGenerationOne = std::uint64_t{1} << kChunkBits;
  static constexpr std::uint64_t kChunkMask = kGenerationOne - 1;
  static constexpr auto kSpin = std::chrono::microseconds(300);

  static void pause() {
#if defined(__x86_64__) || defined(__i386__)
    __builtin_ia32_pause();
#endif
  }

  // Takes chunks of generation gen until none is left (or a newer generation started): one at a
  // time for large jobs (balance), a thread's share at once for small ones (fewer hand-offs of
  // the counter's cache line between the cores, which cost more than the chunks themselves).
  void work(std::uint64_t gen) {
    std::uint64_t t = ticket_.load(std::memory_order_acquire);
    for (;;) {
      if ((t >> kChunkBits) != gen || static_cast<int>(t & kChunkMask) >= chunks_) return;
      const int first = static_cast<int>(t & kChunkMask);
      const int take = std::min(grab_, chunks_ - first);
      if (!ticket_.compare_exchange_weak(t, t + static_cast<std::uint64_t>(take), std::memory_order_acq_rel,
                                         std::memory_order_acquire))
        continue;
      // The chunks are ours and unfinished, so the caller is still in run_chunks for gen: job_,
      // n_ and grab_ are this generation's.
      const std::size_t C = static_cast<std::size_t>(chunks_);
      for (int k = 0; k < take; ++k) {
        const std::size_t c = static_cast<std::size_t>(first + k);
        (*job_)(static_cast<int>(c), n_ * c / C, n_ * (c + 1) / C);
      }
      done_.fetch_add(take, std::memory_order_release);
      t = ticket_.load(std::memory_order_acquire);
    }
  }

  void loop() {
    std::uint64_t seen = 0;  // the generation at construction (a job may start before this thread)
    for (;;) {
      std::uint64_t gen = ticket_.load(std::memory_order_acquire) >> kChunkBits;
      if (gen == seen) {
        // Spin a little, then sleep until a new generation.
        const auto until = std::chrono::steady_clock::now() + kSpin;
        for (unsigned spins = 0; gen == seen; ++spins) {
          pause();
          gen = ticket_.load(std::memory_order_acquire) >> kChunkBits;
          if ((spins & 63u) == 63u) {
            // On a busy machine let a runnable thread (the caller's, another process) go first.
            std::this_thread::yield();
            if (std::chrono::steady_clock::now() > until) break;
          }
        }
        if (gen == seen) {
          std::unique_lock<std::mutex> lock(mu_);
          sleepers_.fetch_add(1, std::memory_order_seq_cst);
          cv_.wait(lock, [&] {
            gen = ticket_.load(std::memory_order_acquire) >> kChunkBits;
            return gen != seen || stop_.load(std::memory_order_relaxed);
          });
          sleepers_.fetch_sub(1, std::memory_order_seq_cst);
        }
      }
      if (stop_.load(std::memory_order_relaxed)) return;
      seen = gen;
      work(gen);
    }
  }

  int threads_;
  int chunks_;
  std::vector<std::thread> workers_;
  std::mutex mu_;
  std::condition_variable cv_;
  std::atomic<std::uint64_t> ticket_{0};
  std::atomic<int> done_{0};
  std::atomic<int> sleepers_{0};
  std::atomic<bool> stop_{false};
  const Chunk* job_ = nullptr;
  std::size_t n_ = 0;
  int grab_ = 1;  // chunks taken at once
};

}  // namespace swarmnav::sim
