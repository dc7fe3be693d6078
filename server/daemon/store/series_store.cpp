#include "store/series_store.hpp"

#include <algorithm>

namespace granlab::daemon {

const std::vector<std::string>& series_columns() {
  static const std::vector<std::string> cols = {"step",   "time",    "cycle",   "e_kin",
                                                "t_gran", "e_rot",   "vx_mean", "vy_mean",
                                                "y_mean", "contacts"};
  return cols;
}

void SeriesStore::append(std::int64_t run_id, std::int64_t first, std::span<const Sample> samples,
                         const std::function<void(Connection&)>& also) {
  if (samples.empty() && !also) return;
  if (first + std::int64_t(samples.size()) > kMaxSamplesPerRun)
    throw std::runtime_error("run " + std::to_string(run_id) + " has more than 2^32 samples");
  db_.write([&](Connection& c) {
    sqlite3_stmt* q = c.raw_statement(
        "INSERT INTO samples (id, run_id, step, time, cycle, e_kin, t_gran, e_rot, vx_mean, "
        "vy_mean, y_mean, contacts) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
    std::int64_t id = sample_id(run_id, first);
    for (const Sample& s : samples) {
      sqlite3_bind_int64(q, 1, id++);
      sqlite3_bind_int64(q, 2, run_id);
      sqlite3_bind_int64(q, 3, s.step);
      sqlite3_bind_double(q, 4, s.time);
      sqlite3_bind_int(q, 5, s.cycle);
      sqlite3_bind_double(q, 6, s.e_kin);
      sqlite3_bind_double(q, 7, s.t_gran);
      sqlite3_bind_double(q, 8, s.e_rot);
      sqlite3_bind_double(q, 9, s.vx_mean);
      sqlite3_bind_double(q, 10, s.vy_mean);
      sqlite3_bind_double(q, 11, s.y_mean);
      sqlite3_bind_int64(q, 12, s.contacts);
      const int rc = sqlite3_step(q);
      sqlite3_reset(q);
      if (rc != SQLITE_DONE)  // as SQLite's own error, so the database sees a full disk
        throw SQLite::Exception("storing samples of run " + std::to_string(run_id) + ": " +
                                    sqlite3_errmsg(c.db().getHandle()),
                                rc);
    }
    if (also) also(c);
  });
}

SeriesTable SeriesStore::read(const SeriesQuery& query) {
  SeriesTable t;
  t.columns.push_back("step");
  for (const auto& c : query.columns)
    if (c != "step") t.columns.push_back(c);
  // Column names come from the fixed list (checked by the caller), never from the request
  // text itself, so the SQL is one of a small set of prepared statements.
  std::string sql = "SELECT ";
  for (std::size_t i = 0; i < t.columns.size(); ++i) {
    const auto& known = series_columns();
    if (std::find(known.begin(), known.end(), t.columns[i]) == known.end())
      throw std::invalid_argument("unknown series column " + t.columns[i]);
    sql += (i ? ", " : "") + t.columns[i];
  }
  sql += " FROM samples WHERE id BETWEEN ? AND ? ORDER BY id";
  db_.read([&](Connection& c) {
    // Not cached: the column list comes from the request, and caching every combination a
    // client asks for would grow each reader connection without bound.
    SQLite::Statement q(c.db(), sql);
    q.bind(1, sample_id(query.run_id, 0));
    q.bind(2, sample_id(query.run_id, kMaxSamplesPerRun - 1));
    std::int64_t k = 0;
    const int n = int(t.columns.size());
    while (q.executeStep()) {
      if (k++ % query.every != 0) continue;
      std::vector<double> row(n);
      for (int i = 0; i < n; ++i) row[i] = q.getColumn(i).getDouble();
      t.rows.push_back(std::move(row));
    }
  });
  return t;
}

std::vector<Sample> SeriesStore::samples(std::int64_t run_id, std::int64_t first,
                                         std::int64_t count) {
  std::vector<Sample> out;
  if (count <= 0) return out;
  db_.read([&](Connection& c) {
    auto& q = c.prepared(
        "SELECT step, time, cycle, e_kin, t_gran, e_rot, vx_mean, vy_mean, y_mean, contacts "
        "FROM samples WHERE id BETWEEN ? AND ? ORDER BY id");
    q.bind(1, sample_id(run_id, first));
    q.bind(2, sample_id(run_id, first + count - 1));
    while (q.executeStep()) {
      Sample s;
      s.step = q.getColumn(0).getInt64();
      s.time = q.getColumn(1).getDouble();
      s.cycle = q.getColumn(2).getInt();
      s.e_kin = q.getColumn(3).getDouble();
      s.t_gran = q.getColumn(4).getDouble();
      s.e_rot = q.getColumn(5).getDouble();
      s.vx_mean = q.getColumn(6).getDouble();
      s.vy_mean = q.getColumn(7).getDouble();
      s.y_mean = q.getColumn(8).getDouble();
      s.contacts = q.getColumn(9).getInt64();
      out.push_back(s);
    }
    q.reset();
  });
  return out;
}

std::int64_t SeriesStore::count(std::int64_t run_id) {
  return db_.read([&](Connection& c) {
    auto& q = c.prepared("SELECT count(*) FROM samples WHERE id BETWEEN ? AND ?");
    q.bind(1, sample_id(run_id, 0));
    q.bind(2, sample_id(run_id, kMaxSamplesPerRun - 1));
    q.executeStep();
    return q.getColumn(0).getInt64();
  });
}

void SeriesStore::erase(std::int64_t run_id) {
  db_.write([&](Connection& c) {
    c.execute("DELETE FROM samples WHERE id BETWEEN ? AND ?", sample_id(run_id, 0),
              sample_id(run_id, kMaxSamplesPerRun - 1));
  });
}

StoreSampleSink::StoreSampleSink(SeriesStore& store, std::int64_t run_id, std::size_t batch,
                                 std::int64_t first)
    : store_(store), run_id_(run_id), batch_(batch), written_(first) {
  buffer_.reserve(batch_);
}

void StoreSampleSink::on_sample(const Sample& s) {
  buffer_.push_back(s);
  if (buffer_.size() >= batch_) flush();
}

void StoreSampleSink::flush(const std::function<void(Connection&)>& also) {
  store_.append(run_id_, written_, buffer_, also);
  written_ += std::int64_t(buffer_.size());
  buffer_.clear();
}

}  // namespace granlab::daemon
