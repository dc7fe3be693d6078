#include "pool/run_pool.hpp"

#include <algorithm>
#include <chrono>

#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

namespace granlab::daemon {

ExecutorFactory pool_executor(int workers) {
  return [workers](const ExecutorHosts& hosts) {
    return std::make_unique<RunPool>(workers, hosts.execute);
  };
}

RunPool::RunPool(int workers, Execute execute) : execute_(std::move(execute)) {
  for (int i = 0; i < std::max(1, workers); ++i) threads_.emplace_back([this] { work(); });
}

RunPool::~RunPool() {
  stop();
}

void RunPool::push(const RunTask& task) {
  {
    std::lock_guard lock(mutex_);
    queue_.push_back(task);
  }
  ready_.notify_one();
}

void RunPool::cancel_job(std::int64_t job_id) {
  std::lock_guard lock(mutex_);
  std::erase_if(queue_, [&](const RunTask& t) { return t.job_id == job_id; });
  for (auto& [id, r] : running_)
    if (r.job_id == job_id) r.cancel->store(true);
}

void RunPool::stop() {
  {
    std::lock_guard lock(mutex_);
    if (stopping_.exchange(true) && threads_.empty()) return;
    for (auto& [id, r] : running_) r.cancel->store(true);
  }
  ready_.notify_all();
  for (auto& t : threads_)
    if (t.joinable()) t.join();
}

std::size_t RunPool::queued() const {
  std::lock_guard lock(mutex_);
  return queue_.size();
}

double RunPool::busy_seconds() const {
  return double(busy_ns_.load()) * 1e-9;
}

void RunPool::work() {
  // Engines are batch work: below the HTTP threads in the scheduler, so a server whose every
  // worker computes still answers at once. Linux applies nice per thread.
  setpriority(PRIO_PROCESS, pid_t(syscall(SYS_gettid)), kWorkerNice);
  for (;;) {
    RunTask task;
    std::shared_ptr<std::atomic<bool>> cancel = std::make_shared<std::atomic<bool>>(false);
    {
      std::unique_lock lock(mutex_);
      ready_.wait(lock, [&] { return stopping_.load() || !queue_.empty(); });
      if (stopping_.load()) return;
      task = queue_.front();
      queue_.pop_front();
      running_[task.run_id] = {task.job_id, cancel};
    }
    ++busy_;
    const auto t0 = std::chrono::steady_clock::now();
    try {
      execute_(task, *cancel);
    } catch (...) {
      // execute_ reports its own failures; a worker must never die of one.
    }
    busy_ns_ +=
        std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now() - t0)
            .count();
    --busy_;
    std::lock_guard lock(mutex_);
    running_.erase(task.run_id);
  }
}

}  // namespace granlab::daemon
