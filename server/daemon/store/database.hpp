// The daemon's SQLite file: one writer connection (serialised by a mutex: SQLite allows one
// writer at a time anyway, and a queue of our own would only hide the wait) and a pool of
// reader connections, which WAL mode lets read while the writer writes. Every statement is
// prepared once per connection and reused.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include <SQLiteCpp/Database.h>
#include <SQLiteCpp/Exception.h>
#include <SQLiteCpp/Statement.h>
#include <sqlite3.h>

namespace granlab::daemon {

// Bytes bound as a BLOB (a std::string is bound as TEXT).
struct Blob {
  const std::string& bytes;
};

class Connection {
 public:
  Connection(const std::string& path, bool writer);
  // The statement for this SQL text, reset and with its bindings cleared.
  SQLite::Statement& prepared(const std::string& sql);
  // A statement that returns no rows, its ? bound to `args` in order, run once; the rows it
  // changed. The one way the stores write a row, so no store repeats the bind-and-run lines.
  template <typename... Args>
  int execute(const std::string& sql, const Args&... args) {
    SQLite::Statement& q = prepared(sql);
    int index = 0;
    (bind_one(q, ++index, args), ...);
    return q.exec();
  }
  SQLite::Database& db() { return db_; }
  // The bare sqlite3 statement for hot loops (the samples insert): SQLiteCpp's per-call
  // checks cost a fifth of a row. Reset by the caller; finalized with the connection.
  sqlite3_stmt* raw_statement(const std::string& sql);
  // Resets every statement: a statement stepped but not reset keeps its read transaction
  // open, and the connection would go on seeing that old snapshot.
  void release();

 private:
  template <typename T>
  static void bind_one(SQLite::Statement& q, int index, const T& v) {
    q.bind(index, v);
  }
  static void bind_one(SQLite::Statement& q, int index, const Blob& b) {
    q.bind(index, b.bytes.data(), int(b.bytes.size()));
  }
  SQLite::Database db_;
  std::unordered_map<std::string, std::unique_ptr<SQLite::Statement>> statements_;
  struct Finalize {
    void operator()(sqlite3_stmt* s) const;
  };
  std::unordered_map<std::string, std::unique_ptr<sqlite3_stmt, Finalize>> raw_statements_;
};

// Why the database file (or, before it exists, its directory) cannot be written, as
// " (path: reason; what to do)"; "" when it can.
std::string unwritable_reason(const std::string& path);

// Test hook: called at named points inside write transactions; a test makes it throw to
// check that a failed transaction leaves nothing half-written.
using FaultHook = std::function<void(const char* point)>;

class Database {
 public:
  // Opens (creating if needed) and migrates the schema. Throws std::runtime_error with the
  // path when the file cannot be opened or was written by a newer granlabd.
  explicit Database(std::string path);
  const std::string& path() const { return path_; }

  // fn(Connection&) inside one IMMEDIATE transaction on the writer; commits when fn returns,
  // rolls back when it throws (and rethrows).
  // A write that fails for want of storage (disk full, read-only file, I/O error) marks the
  // database degraded (storage_problem) until a write succeeds again.
  template <typename Fn>
  auto write(Fn&& fn) {
    std::lock_guard lock(write_mutex_);
    try {
      Transaction tx(*writer_);
      fault_point("write:begin");
      if constexpr (std::is_void_v<decltype(fn(*writer_))>) {
        fn(*writer_);
        tx.commit();
        note_write_ok();
      } else {
        auto r = fn(*writer_);
        tx.commit();
        note_write_ok();
        return r;
      }
    } catch (const SQLite::Exception& e) {
      note_write_failure(e);
      throw;
    }
  }

  // Why writes fail, while they do: health reports it and submissions are refused with it.
  struct StorageProblem {
    std::string error;  // SQLite's words ("database or disk is full")
    std::string since;  // UTC, ISO 8601
  };
  std::optional<StorageProblem> storage_problem() const;
  // While degraded: true when storage works again, which clears the problem. Checked at most
  // every 0.5 s: the file system has kRecoveryMargin free and a real write succeeds. A
  // successful write alone does not clear it: a small one fits in the write-ahead log's
  // space of the transaction that failed, while the next batch of samples would not.
  bool probe_storage();
  static constexpr std::uint64_t kRecoveryMargin = 8ull << 20;  // bytes

  // fn(Connection&) on a reader connection borrowed from the pool.
  template <typename Fn>
  auto read(Fn&& fn) {
    reads_.fetch_add(1, std::memory_order_relaxed);
    Lease lease(*this);
    return fn(*lease.connection);
  }
  // read() calls since the database was opened: /metrics shows it, tests count with it.
  std::int64_t reads() const { return reads_.load(std::memory_order_relaxed); }

  // Safe to change while other threads write (a test turns a fault on and off mid-run).
  void set_fault_hook(FaultHook hook) {
    std::lock_guard lock(hook_mutex_);
    fault_hook_ = hook ? std::make_shared<FaultHook>(std::move(hook)) : nullptr;
  }
  void fault_point(const char* point) const {
    std::shared_ptr<FaultHook> hook;
    {
      std::lock_guard lock(hook_mutex_);
      hook = fault_hook_;
    }
    if (hook) (*hook)(point);
  }

 private:
  struct Transaction {
    explicit Transaction(Connection& c);
    ~Transaction();
    void commit();
    Connection& c;
    bool done = false;
  };
  struct Lease {
    explicit Lease(Database& d);
    ~Lease();
    Database& d;
    std::unique_ptr<Connection> connection;
  };

  std::string path_;
  std::mutex write_mutex_;
  std::unique_ptr<Connection> writer_;
  std::mutex pool_mutex_;
  std::vector<std::unique_ptr<Connection>> idle_readers_;
  mutable std::mutex hook_mutex_;
  std::shared_ptr<FaultHook> fault_hook_;
  std::atomic<std::int64_t> reads_{0};

  void note_write_ok() {}  // see probe_storage: only the probe ends a storage problem
  void note_write_failure(const SQLite::Exception& e);
  void clear_storage_problem();
  std::atomic<bool> degraded_{false};
  mutable std::mutex problem_mutex_;
  std::optional<StorageProblem> problem_;
  std::chrono::steady_clock::time_point last_probe_{};
};

}  // namespace granlab::daemon
