// Runs whose store failed (disk full, read-only file system) wait here, not in the failed
// state: their work up to the last checkpoint is in the database, and it can go on. A thread
// probes the database once a second while any wait, and hands them back once writes succeed
// again: no restart needed.
#pragma once

#include <condition_variable>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

#include "executor/run_executor.hpp"
#include "store/database.hpp"

namespace granlab::daemon {

class StorageWatch {
 public:
  using Resume = std::function<void(const RunTask&)>;
  StorageWatch(Database& db, Resume resume);
  ~StorageWatch();
  void park(const RunTask& task);
  std::size_t parked() const;
  void stop();  // before what `resume` uses goes away

 private:
  void loop();
  Database& db_;
  Resume resume_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::vector<RunTask> parked_;
  bool stopping_ = false;
  std::thread thread_;
};

}  // namespace granlab::daemon
