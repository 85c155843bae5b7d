// SPDX-License-Identifier: MIT
// A process-wide pool of worker threads for the software engines. A 128^3
// render takes about a millisecond, so starting threads for every render
// would cost as much as the work it shares out; the pool's threads are
// started once and wait between jobs.
#ifndef VRC_HOST_CORE_THREAD_POOL_H_
#define VRC_HOST_CORE_THREAD_POOL_H_

#include <cstdint>
#include <functional>

namespace vrc::host {

// Runs body(i) for every i in [0, count) on up to `threads` threads, the
// calling thread among them, handing out indices one at a time from a shared
// counter so that the work stays balanced. After each index the calling
// thread itself finishes, `done` (may be empty) is called on it with the
// number of indices finished so far by all threads, and once more with
// `count` at the end if the last call did not have it. The first exception a
// body or `done` throws stops the handing out; it is rethrown here once every
// thread that took part has left the job. Returns as soon as no index is
// left and those threads are done: a pool thread that comes late (asleep,
// or its core taken by another process) is not waited for. Safe to call from
// several threads at once and from inside a body (such calls get threads of
// their own).
void ParallelFor(uint32_t count, int threads,
                 const std::function<void(uint32_t)>& body,
                 const std::function<void(uint32_t)>& done = {});

// Starts the pool's threads for ParallelFor calls on up to `threads`
// threads (0: all cores) without waiting for them, so that a caller that
// has work of its own to do first (a render building its tables) does not
// pay for their start later: a fresh process's first render. Nothing when
// they are running already or one thread is asked for.
void StartThreads(int threads);

// While one of these lives (a render, or a command about to render), the
// pool's threads (started for `threads`, as StartThreads does) wait for the
// next job awake (spinning, past the first 200 us yielding between short
// spins) instead of falling asleep 200 us after the last one, for at most
// kAwakeLimitMs at a time; one asleep when it is made is
// woken to do so. A fresh process's render builds its tables on one thread
// between its parallel loops, and a second thread that fell asleep there (or
// before, while the volume was read) was woken for the bands only after a
// wake-up whose cost on a virtual machine, its idle core halted, may be
// that of the whole render (docs/NUMERICS.md, "Skipping that pays and two
// threads that help"). Nested and concurrent holds are fine; one thread
// asked for holds nothing.
class ThreadsAwake {
 public:
  static constexpr int kAwakeLimitMs = 50;
  explicit ThreadsAwake(int threads);
  ~ThreadsAwake();
  ThreadsAwake(const ThreadsAwake&) = delete;
  ThreadsAwake& operator=(const ThreadsAwake&) = delete;

 private:
  bool held_ = false;
};

// The number of threads `threads` means: itself when positive, else all cores.
int ResolveThreads(int threads);

}  // namespace vrc::host

#endif  // VRC_HOST_CORE_THREAD_POOL_H_
