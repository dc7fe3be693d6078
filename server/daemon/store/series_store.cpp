#include "store/series_store.hpp"

#include <algorithm>

namespace granlab::daemon {

const std::vector<std::string>& series_columns() {
  static const std::vector<std::string> cols = {"step",    "time",    "cycle",  "e_kin",
                                                "t_gran",  "e_rot",   "vx_mean", "vy_mean",
                                                "y_mean",  "contacts"};
  return cols;
}

namespace {

// Rows per INSERT statement: one statement execution per row costs more than the row itself.
constexpr std::size_t kRowsPerInsert = 64;
constexpr int kColumns = 11;

std::string insert_sql(std::size_t rows) {
  std::string sql =
      "INSERT INTO samples (run_id, step, time, cycle, e_kin, t_gran, e_rot, vx_mean, vy_mean, "
      "y_mean, contacts) VALUES ";
  for (std::size_t i = 0; i < rows; ++i) sql += i ? ", (?,?,?,?,?,?,?,?,?,?,?)" : "(?,?,?,?,?,?,?,?,?,?,?)";
  return sql;
}

void bind_sample(SQLite::Statement& q, int base, std::int64_t run_id, const Sample& s) {
  q.bind(base + 1, run_id);
  q.bind(base + 2, s.step);
  q.bind(base + 3, s.time);
  q.bind(base + 4, s.cycle);
  q.bind(base + 5, s.e_kin);
  q.bind(base + 6, s.t_gran);
  q.bind(base + 7, s.e_rot);
  q.bind(base + 8, s.vx_mean);
  q.bind(base + 9, s.vy_mean);
  q.bind(base + 10, s.y_mean);
  q.bind(base + 11, s.contacts);
}

}  // namespace

void SeriesStore::append(std::int64_t run_id, std::span<const Sample> samples) {
  if (samples.empty()) return;
  static const std::string many = insert_sql(kRowsPerInsert), one = insert_sql(1);
  db_.write([&](Connection& c) {
    std::size_t i = 0;
    for (; i + kRowsPerInsert <= samples.size(); i += kRowsPerInsert) {
      auto& q = c.prepared(many);
      for (std::size_t k = 0; k < kRowsPerInsert; ++k)
        bind_sample(q, int(k) * kColumns, run_id, samples[i + k]);
      q.exec();
    }
    for (; i < samples.size(); ++i) {
      auto& q = c.prepared(one);
      bind_sample(q, 0, run_id, samples[i]);
      q.exec();
    }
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
  sql += " FROM samples WHERE run_id = ? ORDER BY step";
  db_.read([&](Connection& c) {
    auto& q = c.prepared(sql);
    q.bind(1, query.run_id);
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

std::int64_t SeriesStore::count(std::int64_t run_id) {
  return db_.read([&](Connection& c) {
    auto& q = c.prepared("SELECT count(*) FROM samples WHERE run_id = ?");
    q.bind(1, run_id);
    q.executeStep();
    return q.getColumn(0).getInt64();
  });
}

StoreSampleSink::StoreSampleSink(SeriesStore& store, std::int64_t run_id, std::size_t batch)
    : store_(store), run_id_(run_id), batch_(batch) {
  buffer_.reserve(batch_);
}

void StoreSampleSink::on_sample(const Sample& s) {
  buffer_.push_back(s);
  if (buffer_.size() >= batch_) flush();
}

void StoreSampleSink::flush() {
  store_.append(run_id_, buffer_);
  buffer_.clear();
}

}  // namespace granlab::daemon
