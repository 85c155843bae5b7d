// SPDX-License-Identifier: MIT
#include "host/core/thread_pool.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <exception>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

namespace vrc::host {

namespace {

// One ParallelFor's shared state.
struct Job {
  const std::function<void(uint32_t)>* body = nullptr;
  const std::function<void(uint32_t)>* done = nullptr;
  uint32_t count = 0;
  std::atomic<uint32_t> next{0};
  std::atomic<uint32_t> finished{0};
  uint32_t reported = 0;  // the last count `done` was given (caller only)
  std::mutex mu;
  std::exception_ptr failure;

  // Takes indices until none are left; `caller` reports progress.
  void Work(bool caller) {
    try {
      for (;;) {
        const uint32_t i = next.fetch_add(1);
        if (i >= count) break;
        (*body)(i);
        const uint32_t d = finished.fetch_add(1) + 1;
        if (caller && done && *done) {
          (*done)(d);
          reported = d;
        }
      }
    } catch (...) {
      next = count;
      std::lock_guard<std::mutex> lock(mu);
      if (!failure) failure = std::current_exception();
    }
  }
};

// Workers sleep on a condition variable between jobs; after one they spin a
// little first, since renders often come back to back (a benchmark, an
// analysis sweep) and a futex wake-up costs tens of microseconds here.
class ThreadPool {
 public:
  static ThreadPool& Shared() {
    // Never destroyed: workers may still be waiting when the process exits.
    static ThreadPool* pool = new ThreadPool;
    return *pool;
  }

  // At least `helpers` workers, started (not waited for).
  void Start(int helpers) {
    std::lock_guard<std::mutex> lock(mu_);
    StartLocked(helpers);
  }

  // ThreadsAwake's: at least `helpers` workers, kept awake between jobs
  // until Release (those asleep woken).
  void Hold(int helpers) {
    {
      std::lock_guard<std::mutex> lock(mu_);
      StartLocked(helpers);
      awake_.fetch_add(1, std::memory_order_relaxed);
      ++poke_;
    }
    wake_.notify_all();
  }
  void Release() { awake_.fetch_sub(1, std::memory_order_relaxed); }

  // False when the pool is busy with another caller's job.
  bool TryRun(Job& job, int helpers) {
    std::unique_lock<std::mutex> submit(submit_, std::try_to_lock);
    if (!submit.owns_lock()) return false;
    {
      std::lock_guard<std::mutex> lock(mu_);
      StartLocked(helpers);
      job_ = &job;
      helpers_ = helpers;
      generation_.fetch_add(1, std::memory_order_release);
    }
    wake_.notify_all();
    job.Work(true);
    // No index is left: close the job, so that a helper that has not come
    // yet (asleep, or its core taken by another process) stays out of it,
    // and wait only for those inside.
    {
      std::lock_guard<std::mutex> lock(mu_);
      job_ = nullptr;
    }
    if (!SpinUntil(
            [this] { return inside_.load(std::memory_order_acquire) == 0; },
            std::chrono::microseconds(50))) {
      std::unique_lock<std::mutex> lock(mu_);
      idle_.wait(lock, [this] { return inside_.load() == 0; });
    }
    return true;
  }

 private:
  // Polls `ready` for up to `limit`; whether it became true. It busy-waits
  // rather than yielding: on a loaded machine a yield hands the core to
  // another process for a whole time slice, and a blocked thread (what
  // follows a failed spin) leaves its core idle, so that the scheduler can
  // move a preempted helper there.
  template <typename Pred>
  static bool SpinUntil(Pred ready, std::chrono::microseconds limit) {
    const auto end = std::chrono::steady_clock::now() + limit;
    for (;;) {
      for (int i = 0; i < 64; ++i) {
        if (ready()) return true;
        Pause();
      }
      if (std::chrono::steady_clock::now() > end) return ready();
    }
  }

  // Keeps a store from being optimised away.
  static void Touch(const void* p) { asm volatile("" : : "r"(p) : "memory"); }

  static void Pause() {
#if defined(__x86_64__) || defined(__i386__)
    __builtin_ia32_pause();
#endif
  }

  void StartLocked(int helpers) {
    while (static_cast<int>(workers_.size()) < helpers) {
      const int id = static_cast<int>(workers_.size());
      workers_.emplace_back([this, id] { Loop(id); });
    }
  }

  void Loop(int id) {
    // A new thread's first allocation sets up its own malloc arena and
    // faults its first pages in: done here, while the caller that started
    // it (StartThreads) is still building its tables, not in its first job.
    {
      std::vector<char> warm(size_t{1} << 16);
      for (size_t i = 0; i < warm.size(); i += 4096) warm[i] = 1;
      Touch(warm.data());
    }
    uint64_t seen = 0, poked = 0;
    bool awake_spins = false;
    for (;;) {
      // Spin for a moment (while a ThreadsAwake lives, up to its limit),
      // then sleep until the next job or hold.
      const auto fresh = [&] { return generation_.load(std::memory_order_acquire) != seen; };
      const auto until = std::chrono::steady_clock::now() +
                         std::chrono::milliseconds(ThreadsAwake::kAwakeLimitMs);
      // Held, between spins it yields: on a quiet machine nothing else
      // wants the core (it stays awake, not halted), on a loaded one the
      // others' work goes first.
      while (!SpinUntil(fresh, std::chrono::microseconds(awake_spins ? 20 : 200)) &&
             awake_.load(std::memory_order_relaxed) > 0 &&
             std::chrono::steady_clock::now() < until) {
        awake_spins = true;
        std::this_thread::yield();
      }
      awake_spins = false;
      Job* job = nullptr;
      {
        std::unique_lock<std::mutex> lock(mu_);
        wake_.wait(lock, [&] { return generation_.load() != seen || poke_ != poked; });
        poked = poke_;
        if (generation_.load() == seen) continue;  // a hold's wake: spin again
        seen = generation_.load();
        if (id < helpers_ && job_ != nullptr) {
          job = job_;
          inside_.fetch_add(1);
        }
      }
      if (job == nullptr) continue;
      job->Work(false);
      if (inside_.fetch_sub(1, std::memory_order_acq_rel) == 1) {
        std::lock_guard<std::mutex> lock(mu_);
        idle_.notify_all();
      }
    }
  }

  std::mutex submit_;  // one job at a time
  std::mutex mu_;
  std::condition_variable wake_, idle_;
  std::atomic<uint64_t> generation_{0};
  std::atomic<int> inside_{0};  // helpers inside the current job
  std::atomic<int> awake_{0};   // ThreadsAwake holds alive
  uint64_t poke_ = 0;           // bumped by each hold (under mu_)
  Job* job_ = nullptr;          // the open job, null once closed
  int helpers_ = 0;
  std::vector<std::thread> workers_;
};

}  // namespace

void StartThreads(int threads) {
  const int n = std::min(ResolveThreads(threads), 256);
  if (n > 1) ThreadPool::Shared().Start(n - 1);
}

ThreadsAwake::ThreadsAwake(int threads) {
  const int n = std::min(ResolveThreads(threads), 256);
  if (n <= 1) return;
  ThreadPool::Shared().Hold(n - 1);
  held_ = true;
}

ThreadsAwake::~ThreadsAwake() {
  if (held_) ThreadPool::Shared().Release();
}

int ResolveThreads(int threads) {
  if (threads > 0) return threads;
  return std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
}

void ParallelFor(uint32_t count, int threads,
                 const std::function<void(uint32_t)>& body,
                 const std::function<void(uint32_t)>& done) {
  if (count == 0) return;
  // More threads than indices would only wait; a cap keeps a typo in
  // --threads from starting thousands.
  const int n = static_cast<int>(std::min<int64_t>(
      std::min<int64_t>(ResolveThreads(threads), count), 256));
  Job job;
  job.body = &body;
  job.done = &done;
  job.count = count;
  if (n <= 1) {
    job.Work(true);
  } else if (!ThreadPool::Shared().TryRun(job, n - 1)) {
    // The pool serves another caller (or this is a body's own call): threads
    // of this job's own, as before the pool.
    std::vector<std::thread> extra;
    for (int t = 1; t < n; ++t) extra.emplace_back([&job] { job.Work(false); });
    job.Work(true);
    for (std::thread& t : extra) t.join();
  }
  if (job.failure) std::rethrow_exception(job.failure);
  // The helpers may have finished the last indices: the caller reports the
  // whole count once, so that a progress bar always ends full.
  if (done && job.reported < count) done(count);
}

}  // namespace vrc::host
