// The engine workers: a fixed pool of threads taking runs from one FIFO queue. Only these
// threads run engines; HTTP threads only enqueue and read. Each running run has its own
// cancel flag, which the engine polls every few thousand steps.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <unordered_map>
#include <vector>

#include "executor/run_executor.hpp"

namespace granlab::daemon {

class RunPool final : public RunExecutor {
 public:
  static constexpr int kWorkerNice = 10;
  // execute(task, cancel) runs on a worker thread; `cancel` turns true on cancel or stop().
  using Execute = std::function<void(const RunTask&, const std::atomic<bool>& cancel)>;
  RunPool(int workers, Execute execute);
  ~RunPool() override;
  RunPool(const RunPool&) = delete;
  RunPool& operator=(const RunPool&) = delete;

  void push(const RunTask& task) override;
  // Drops the job's queued runs and raises the cancel flag of its running ones.
  void cancel_job(std::int64_t job_id) override;
  // Stops taking runs, cancels the running ones and waits for their workers to return.
  void stop() override;
  bool stopping() const override { return stopping_.load(); }

  const char* kind() const override { return "local"; }
  std::string describe() const override { return std::to_string(workers()) + " workers"; }
  int workers() const override { return int(threads_.size()); }
  std::size_t queued() const override;
  int busy() const override { return busy_.load(); }
  double busy_seconds() const override;

 private:
  void work();

  Execute execute_;
  mutable std::mutex mutex_;
  std::condition_variable ready_;
  std::deque<RunTask> queue_;
  struct Running {
    std::int64_t job_id;
    std::shared_ptr<std::atomic<bool>> cancel;
  };
  std::unordered_map<std::int64_t, Running> running_;  // by run id
  std::atomic<bool> stopping_{false};
  std::atomic<int> busy_{0};
  std::atomic<std::int64_t> busy_ns_{0};
  std::vector<std::thread> threads_;
};

// The factory for `executor: local`: `workers` threads of this process run the job service's
// execute().
ExecutorFactory pool_executor(int workers);

}  // namespace granlab::daemon
