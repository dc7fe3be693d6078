#include "store/database.hpp"

#include <chrono>

#include <sys/statvfs.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include <spdlog/spdlog.h>

#include <filesystem>
#include <stdexcept>

#include "store/job_types.hpp"
#include "store/schema.hpp"

namespace granlab::daemon {

Connection::Connection(const std::string& path, bool writer)
    : db_(path, (writer ? SQLite::OPEN_READWRITE | SQLite::OPEN_CREATE : SQLite::OPEN_READONLY) |
                    SQLite::OPEN_NOMUTEX) {
  // A reader may meet the writer's checkpoint; wait rather than fail.
  db_.setBusyTimeout(10000);
  if (writer) {
    // 16 KiB pages: faster sample appends than 4 KiB, without reading 64 KiB for every small job
    // lookup (docs/PERFORMANCE.md, series ingest). Takes effect only when the file is created.
    db_.exec("PRAGMA page_size = 16384");
    // Pruned samples give their pages back (store/sample_pruning.hpp). Like the page size it
    // takes effect only as the file is created; an older file is switched by Database.
    db_.exec("PRAGMA auto_vacuum = INCREMENTAL");
    db_.exec("PRAGMA journal_mode = WAL");
    // In WAL mode NORMAL is durable against process crashes (a power loss can drop the last
    // commits, never corrupt the file): the trade every service on SQLite makes.
    db_.exec("PRAGMA synchronous = NORMAL");
  }
  db_.exec("PRAGMA foreign_keys = ON");
}

SQLite::Statement& Connection::prepared(const std::string& sql) {
  auto it = statements_.find(sql);
  if (it == statements_.end())
    it = statements_.emplace(sql, std::make_unique<SQLite::Statement>(db_, sql)).first;
  SQLite::Statement& s = *it->second;
  s.reset();
  s.clearBindings();
  return s;
}

void Connection::Finalize::operator()(sqlite3_stmt* s) const {
  sqlite3_finalize(s);
}

sqlite3_stmt* Connection::raw_statement(const std::string& sql) {
  auto it = raw_statements_.find(sql);
  if (it == raw_statements_.end()) {
    sqlite3_stmt* s = nullptr;
    if (sqlite3_prepare_v3(db_.getHandle(), sql.c_str(), int(sql.size()), SQLITE_PREPARE_PERSISTENT,
                           &s, nullptr) != SQLITE_OK)
      throw std::runtime_error(std::string("prepare: ") + sqlite3_errmsg(db_.getHandle()));
    it = raw_statements_.emplace(sql, std::unique_ptr<sqlite3_stmt, Finalize>(s)).first;
  }
  return it->second.get();
}

void Connection::release() {
  // tryReset: reset() throws when the statement's last step failed, and release() runs in
  // destructors (a throw there would end the process).
  for (auto& [sql, s] : statements_) s->tryReset();
  for (auto& [sql, s] : raw_statements_) sqlite3_reset(s.get());
}

Database::Transaction::Transaction(Connection& conn) : c(conn) {
  c.prepared("BEGIN IMMEDIATE").exec();
}
void Database::Transaction::commit() {
  c.release();
  c.prepared("COMMIT").exec();
  done = true;
}
Database::Transaction::~Transaction() {
  if (done) return;
  c.release();
  // Whatever failed, the writer must leave the transaction, or every later BEGIN fails.
  sqlite3* h = c.db().getHandle();
  if (!sqlite3_get_autocommit(h)) sqlite3_exec(h, "ROLLBACK", nullptr, nullptr, nullptr);
}

Database::Lease::Lease(Database& db) : d(db) {
  {
    std::lock_guard lock(d.pool_mutex_);
    if (!d.idle_readers_.empty()) {
      connection = std::move(d.idle_readers_.back());
      d.idle_readers_.pop_back();
    }
  }
  if (!connection) connection = std::make_unique<Connection>(d.path_, false);
}
Database::Lease::~Lease() {
  connection->release();
  std::lock_guard lock(d.pool_mutex_);
  d.idle_readers_.push_back(std::move(connection));
}

Database::Database(std::string path) : path_(std::move(path)) {
  const auto dir = std::filesystem::path(path_).parent_path();
  try {
    if (!dir.empty()) std::filesystem::create_directories(dir);
    writer_ = std::make_unique<Connection>(path_, true);
  } catch (const std::exception& e) {
    throw std::runtime_error("cannot open database " + path_ + ": " + e.what() +
                             unwritable_reason(path_));
  }
  SQLite::Database& w = writer_->db();
  migrate(w, path_);
  // A file created before incremental auto-vacuum (Connection) is switched once, by a VACUUM.
  if (w.execAndGet("PRAGMA auto_vacuum").getInt() != 2) {
    const auto t0 = std::chrono::steady_clock::now();
    w.exec("PRAGMA auto_vacuum = INCREMENTAL");
    w.exec("VACUUM");
    spdlog::info("database {}: incremental auto-vacuum switched on (a VACUUM, once): {:.1f} s",
                 path_,
                 std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
}

std::string unwritable_reason(const std::string& path) {
  // SQLite says only "unable to open database file"; the file system says why.
  std::filesystem::path p(path);
  if (!std::filesystem::exists(p)) p = p.parent_path().empty() ? "." : p.parent_path();
  if (::access(p.c_str(), W_OK) == 0) return "";
  const int err = errno;
  std::string out = " (" + p.string() + ": " + std::strerror(err);
  if (err == EROFS) out += "; remount it read-write or give --database a writable path";
  return out + ")";
}

namespace {

// The failures that are the storage's, not the statement's: they pass when space returns or
// the file becomes writable again.
bool is_storage_failure(int code) {
  switch (code & 0xff) {
    case SQLITE_FULL:
    case SQLITE_IOERR:
    case SQLITE_READONLY:
    case SQLITE_CANTOPEN:
    case SQLITE_NOMEM:
    case SQLITE_BUSY:  // another process holds the file's write lock
      return true;
    default:
      return false;
  }
}

}  // namespace

void Database::note_write_failure(const SQLite::Exception& e) {
  if (!is_storage_failure(e.getErrorCode())) return;
  std::lock_guard lock(problem_mutex_);
  if (!problem_) {
    problem_ = StorageProblem{e.what(), utc_now()};
    spdlog::error("database {}: writes fail ({}); new work is refused until they succeed again",
                  path_, e.what());
  }
  degraded_.store(true, std::memory_order_relaxed);
}

void Database::clear_storage_problem() {
  std::lock_guard lock(problem_mutex_);
  if (problem_)
    spdlog::info("database {}: writes succeed again (failing since {})", path_, problem_->since);
  problem_.reset();
  degraded_.store(false, std::memory_order_relaxed);
}

std::optional<Database::StorageProblem> Database::storage_problem() const {
  if (!degraded_.load(std::memory_order_relaxed)) return std::nullopt;
  std::lock_guard lock(problem_mutex_);
  return problem_;
}

bool Database::probe_storage() {
  if (!degraded_.load(std::memory_order_relaxed)) return true;
  {
    std::lock_guard lock(problem_mutex_);
    const auto now = std::chrono::steady_clock::now();
    if (now - last_probe_ < std::chrono::milliseconds(500)) return false;
    last_probe_ = now;
  }
  const auto dir = std::filesystem::absolute(path_).parent_path();
  struct statvfs fs {};
  if (::statvfs(dir.c_str(), &fs) == 0 &&
      std::uint64_t(fs.f_bavail) * std::uint64_t(fs.f_frsize) < kRecoveryMargin)
    return false;
  try {
    // A real page write (SQLite writes an unchanged row too): a read-only file still fails it.
    write([](Connection& c) { c.prepared("UPDATE schema_version SET version = version").exec(); });
  } catch (const std::exception&) {
    return false;
  }
  clear_storage_problem();
  return true;
}

}  // namespace granlab::daemon
