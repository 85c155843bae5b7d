#include "host/serve/jobs.h"

#include <new>
#include <string>
#include <utility>
#include <vector>

#include "host/serve/request.h"

namespace vrc::host::serve {

const char* StateName(JobState s) {
  switch (s) {
    case JobState::kRunning:
      return "running";
    case JobState::kDone:
      return "done";
    case JobState::kError:
      return "error";
    case JobState::kCancelled:
      return "cancelled";
  }
  return "?";
}

JobTable::~JobTable() { CancelAll(); }

void JobTable::CancelAll() {
  std::vector<std::shared_ptr<Job>> all;
  {
    std::lock_guard<std::mutex> l(mu_);
    for (auto& [id, j] : jobs_) all.push_back(j);
  }
  for (auto& j : all) j->cancel = true;
  for (auto& j : all) {
    if (j->thread.joinable()) j->thread.join();
  }
}

std::shared_ptr<Job> JobTable::Start(const std::string& kind,
                                     std::function<void(Job&)> work) {
  auto job = std::make_shared<Job>();
  job->kind = kind;
  job->observer = observer_;
  std::lock_guard<std::mutex> l(mu_);
  int running = 0;
  for (const auto& [id, j] : jobs_) {
    std::lock_guard<std::mutex> jl(j->mu);
    if (j->state == JobState::kRunning) ++running;
  }
  if (running >= max_running_) {
    throw HttpError(429, "too many jobs running (" + std::to_string(running) +
                             "): wait for one to finish or cancel it");
  }
  // Forget the oldest finished jobs beyond the limit.
  while (static_cast<int>(jobs_.size()) >= max_kept_) {
    auto victim = jobs_.end();
    for (auto it = jobs_.begin(); it != jobs_.end(); ++it) {
      std::lock_guard<std::mutex> jl(it->second->mu);
      if (it->second->state != JobState::kRunning) {
        victim = it;
        break;
      }
    }
    if (victim == jobs_.end()) break;
    if (victim->second->thread.joinable()) victim->second->thread.join();
    jobs_.erase(victim);
  }
  job->id = next_++;
  jobs_[job->id] = job;
  Job* raw = job.get();
  job->thread = std::thread([raw, work = std::move(work)]() {
    JobState end = JobState::kDone;
    std::string message;
    try {
      work(*raw);
    } catch (const Cancelled&) {
      end = JobState::kCancelled;
      message = "cancelled";
    } catch (const std::bad_alloc&) {
      end = JobState::kError;
      message = "out of memory";
    } catch (const std::exception& e) {
      end = JobState::kError;
      message = e.what();
    } catch (...) {
      end = JobState::kError;
      message = "unknown failure";
    }
    {
      std::lock_guard<std::mutex> jl(raw->mu);
      if (end == JobState::kDone) raw->progress = 1;
      raw->state = end;
      raw->message = message;
      raw->stage.clear();
    }
    raw->ended.notify_all();
  });
  return job;
}

std::shared_ptr<Job> JobTable::Find(int64_t id) {
  std::lock_guard<std::mutex> l(mu_);
  auto it = jobs_.find(id);
  if (it == jobs_.end()) {
    throw HttpError(404,
                    "parameter 'id' '" + std::to_string(id) + "': no such job",
                    "id", std::to_string(id));
  }
  return it->second;
}

int JobTable::Running() const {
  std::lock_guard<std::mutex> l(mu_);
  int n = 0;
  for (const auto& [id, j] : jobs_) {
    std::lock_guard<std::mutex> jl(j->mu);
    if (j->state == JobState::kRunning) ++n;
  }
  return n;
}

int JobTable::Kept() const {
  std::lock_guard<std::mutex> l(mu_);
  return static_cast<int>(jobs_.size());
}

}  // namespace vrc::host::serve
