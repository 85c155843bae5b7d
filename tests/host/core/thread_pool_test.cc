// SPDX-License-Identifier: MIT
#include "host/core/thread_pool.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <mutex>
#include <set>
#include <stdexcept>
#include <thread>
#include <vector>

namespace vrc::host {
namespace {

TEST(ThreadPool, RunsEveryIndexOnce) {
  for (int threads : {1, 2, 3, 7}) {
    for (uint32_t count : {0u, 1u, 5u, 1000u}) {
      std::vector<std::atomic<int>> hits(count);
      ParallelFor(count, threads, [&](uint32_t i) { ++hits[i]; });
      for (uint32_t i = 0; i < count; ++i) {
        ASSERT_EQ(hits[i].load(), 1) << "threads " << threads << " index " << i;
      }
    }
  }
}

TEST(ThreadPool, SharesTheWorkOut) {
  // Work that waits for a second thread to arrive: one thread alone would
  // have all indices; two must each take some.
  std::mutex mu;
  std::set<std::thread::id> ids;
  std::atomic<int> started{0};
  ParallelFor(2, 2, [&](uint32_t) {
    ++started;
    for (int spin = 0; started < 2 && spin < 2000000; ++spin)
      std::this_thread::yield();
    std::lock_guard<std::mutex> lock(mu);
    ids.insert(std::this_thread::get_id());
  });
  EXPECT_EQ(ids.size(), 2u);
}

// Threads started ahead of a job (StartThreads, no job yet) take part in
// the next one: the pool then has a helper waiting when it comes, and the
// job's indices all run once.
TEST(ThreadPool, ThreadsStartedAheadJoinTheNextJob) {
  StartThreads(1);  // nothing to start
  StartThreads(3);
  StartThreads(3);  // running already: nothing more
  std::this_thread::sleep_for(std::chrono::milliseconds(5));
  std::mutex mu;
  std::set<std::thread::id> ids;
  std::atomic<int> started{0};
  std::vector<std::atomic<int>> hits(3);
  ParallelFor(3, 3, [&](uint32_t i) {
    ++hits[i];
    ++started;
    for (int spin = 0; started < 3 && spin < 2000000; ++spin)
      std::this_thread::yield();
    std::lock_guard<std::mutex> lock(mu);
    ids.insert(std::this_thread::get_id());
  });
  for (int i = 0; i < 3; ++i) EXPECT_EQ(hits[i].load(), 1) << "index " << i;
  EXPECT_GE(ids.size(), 2u);
}

// All of `n` threads inside one job at once: each index waits (up to some
// seconds) for the others to start. The distinct threads seen.
size_t ThreadsInOneJob(int n) {
  std::mutex mu;
  std::set<std::thread::id> ids;
  std::atomic<int> started{0};
  ParallelFor(n, n, [&](uint32_t) {
    ++started;
    const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(5);
    while (started < n && std::chrono::steady_clock::now() < end) std::this_thread::yield();
    std::lock_guard<std::mutex> lock(mu);
    ids.insert(std::this_thread::get_id());
  });
  return ids.size();
}

// ThreadsAwake: held, the pool's threads join every job however long the
// gap before it (shorter and longer than their spin, and than the hold's
// limit), also where the hold was made while they slept, nested holds and
// a one-thread hold included; released, they still join (woken from sleep).
TEST(ThreadPool, ThreadsHeldAwakeJoinEveryJob) {
  {
    const ThreadsAwake none(1);  // holds nothing
    EXPECT_EQ(ThreadsInOneJob(3), 3u);
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(5));  // all asleep
  {
    const ThreadsAwake awake(3);
    for (const int gap_us : {0, 100, 1000, 5000, 1000 * (ThreadsAwake::kAwakeLimitMs + 20)}) {
      std::this_thread::sleep_for(std::chrono::microseconds(gap_us));
      EXPECT_EQ(ThreadsInOneJob(3), 3u) << "after " << gap_us << " us";
      const ThreadsAwake nested(2);
      EXPECT_EQ(ThreadsInOneJob(2), 2u) << "nested, after " << gap_us << " us";
    }
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(5));
  EXPECT_EQ(ThreadsInOneJob(3), 3u) << "released";
  // A hold that starts more threads than the pool had.
  const ThreadsAwake more(5);
  EXPECT_EQ(ThreadsInOneJob(5), 5u);
}

TEST(ThreadPool, ReportsProgressOnTheCaller) {
  const std::thread::id caller = std::this_thread::get_id();
  std::vector<uint32_t> seen;
  bool elsewhere = false;
  ParallelFor(
      200, 2, [](uint32_t) {},
      [&](uint32_t done) {
        if (std::this_thread::get_id() != caller) elsewhere = true;
        seen.push_back(done);
      });
  EXPECT_FALSE(elsewhere);
  ASSERT_FALSE(seen.empty());
  for (size_t i = 1; i < seen.size(); ++i) EXPECT_LT(seen[i - 1], seen[i]);
  EXPECT_EQ(seen.back(), 200u);  // ends full whoever ran the last index
}

TEST(ThreadPool, RethrowsTheFirstFailureAndStops) {
  std::atomic<uint32_t> ran{0};
  EXPECT_THROW(ParallelFor(100000, 2,
                           [&](uint32_t i) {
                             ++ran;
                             if (i == 10) throw std::runtime_error("index 10");
                             // Work that takes time (2 s for all of it on one
                             // thread), so that the other thread cannot finish
                             // everything while the failing one waits for a
                             // core on a loaded machine.
                             std::this_thread::sleep_for(std::chrono::microseconds(20));
                           }),
               std::runtime_error);
  EXPECT_LT(ran.load(), 100000u);
  // The pool still works afterwards.
  std::atomic<uint32_t> after{0};
  ParallelFor(64, 2, [&](uint32_t) { ++after; });
  EXPECT_EQ(after.load(), 64u);
}

TEST(ThreadPool, NestedAndConcurrentCallsComplete) {
  std::atomic<uint32_t> inner{0};
  auto job = [&] {
    ParallelFor(8, 2, [&](uint32_t) {
      ParallelFor(16, 2, [&](uint32_t) { ++inner; });
    });
  };
  std::thread other(job);
  job();
  other.join();
  EXPECT_EQ(inner.load(), 2u * 8 * 16);
}

}  // namespace
}  // namespace vrc::host
