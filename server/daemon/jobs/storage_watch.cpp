#include "jobs/storage_watch.hpp"

#include <spdlog/spdlog.h>

namespace granlab::daemon {

StorageWatch::StorageWatch(Database& db, Resume resume)
    : db_(db), resume_(std::move(resume)), thread_([this] { loop(); }) {}

StorageWatch::~StorageWatch() {
  stop();
}

void StorageWatch::park(const RunTask& task) {
  std::lock_guard lock(mutex_);
  parked_.push_back(task);
  wake_.notify_all();
}

std::size_t StorageWatch::parked() const {
  std::lock_guard lock(mutex_);
  return parked_.size();
}

void StorageWatch::stop() {
  {
    std::lock_guard lock(mutex_);
    if (stopping_) return;
    stopping_ = true;
    wake_.notify_all();
  }
  if (thread_.joinable()) thread_.join();
}

void StorageWatch::loop() {
  std::unique_lock lock(mutex_);
  while (!stopping_) {
    if (parked_.empty()) {
      wake_.wait(lock, [&] { return stopping_ || !parked_.empty(); });
      continue;
    }
    wake_.wait_for(lock, std::chrono::seconds(1), [&] { return stopping_; });
    if (stopping_) break;
    lock.unlock();
    const bool writable = db_.probe_storage();
    lock.lock();
    if (!writable || stopping_) continue;
    std::vector<RunTask> back = std::move(parked_);
    parked_.clear();
    lock.unlock();
    spdlog::info("the database can be written again: {} runs go on from their checkpoints",
                 back.size());
    for (const RunTask& t : back) {
      try {
        resume_(t);
      } catch (const std::exception& e) {  // writes failed again: wait for the next probe
        spdlog::warn("job={} run={} waits again: {}", t.job_id, t.run_id, e.what());
        park(t);
      }
    }
    lock.lock();
  }
}

}  // namespace granlab::daemon
