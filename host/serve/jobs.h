// The viewer's jobs: renders, compares and analyses on threads of their
// own, bounded in number, cancelled through their progress reports, kept for
// their results until newer ones push them out.
#ifndef VRC_HOST_SERVE_JOBS_H_
#define VRC_HOST_SERVE_JOBS_H_

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>

#include "host/engines/renderer.h"

namespace vrc::host::serve {

using json = nlohmann::json;

// Thrown out of an engine's progress callback to stop a cancelled job.
struct Cancelled {};

enum class JobState { kRunning, kDone, kError, kCancelled };

const char* StateName(JobState s);

// One job: a render, compare or analysis running on its own thread.
struct Job {
  int64_t id = 0;
  std::string kind;
  std::atomic<double> progress{0};
  std::atomic<bool> cancel{false};
  std::chrono::steady_clock::time_point started =
      std::chrono::steady_clock::now();

  std::mutex mu;  // guards everything below
  JobState state = JobState::kRunning;
  std::string stage;  // what it is doing now
  std::string message;
  json result;
  std::string png;   // the image (render) or plot (analysis)
  AccumImage accum;  // render: the accumulators when fixed point
  bool has_accum = false;
  std::thread thread;
  std::condition_variable ended;  // notified when state leaves kRunning

  std::function<void(const std::string&, double)> observer;

  // For RenderParams::progress: records the fraction, stops when cancelled.
  void Step(double fraction) {
    progress = fraction;
    if (observer) observer(kind, fraction);
    if (cancel) throw Cancelled();
  }
  void CheckCancel() const {
    if (cancel) throw Cancelled();
  }
  // Waits at most `ms` for the job to end; call with `mu` held by `l`.
  void WaitEnd(std::unique_lock<std::mutex>& l, int64_t ms) {
    ended.wait_for(l, std::chrono::milliseconds(ms),
                   [this] { return state != JobState::kRunning; });
  }
  void SetStage(const std::string& s) {
    std::lock_guard<std::mutex> l(mu);
    stage = s;
  }
};

// The jobs of one server.
class JobTable {
 public:
  using Observer = std::function<void(const std::string&, double)>;
  JobTable(int max_running, int max_kept, Observer observer)
      : max_running_(max_running),
        max_kept_(max_kept),
        observer_(std::move(observer)) {}
  ~JobTable();  // CancelAll()
  // Cancels every job and waits for their threads.
  void CancelAll();
  JobTable(const JobTable&) = delete;
  JobTable& operator=(const JobTable&) = delete;

  // Starts `work` as a job of `kind`; throws HttpError 429 when
  // max_running jobs are running already.
  std::shared_ptr<Job> Start(const std::string& kind,
                             std::function<void(Job&)> work);
  // Throws HttpError 404 when there is no job `id`.
  std::shared_ptr<Job> Find(int64_t id);
  int Running() const;
  int Kept() const;

 private:
  const int max_running_, max_kept_;
  const Observer observer_;
  mutable std::mutex mu_;
  std::map<int64_t, std::shared_ptr<Job>> jobs_;
  int64_t next_ = 1;
};

}  // namespace vrc::host::serve

#endif  // VRC_HOST_SERVE_JOBS_H_
