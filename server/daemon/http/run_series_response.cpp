// GET /v1/runs/{id}/series: a run's samples as JSON columns or CSV. A run served from the
// cache has no samples of its own: the series is the source run's, and says so.
#include <charconv>
#include <cstdio>
#include <sstream>

#include "http/api_handler.hpp"
#include "http/problem_response.hpp"

namespace granlab::daemon {

namespace {
std::vector<std::string> split_list(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream in(s);
  std::string item;
  while (std::getline(in, item, ','))
    if (!item.empty()) out.push_back(item);
  return out;
}
}  // namespace

HttpResponse ApiHandler::run_series(std::int64_t id, const RequestTarget& t) {
  std::vector<FieldError> errors;
  SeriesQuery q;
  std::string format = "json";
  const auto& known = series_columns();
  std::string known_list;
  for (const auto& c : known) known_list += (known_list.empty() ? "" : ",") + c;
  for (const auto& [key, v] : t.query) {
    if (key == "quantity") {
      for (const auto& c : split_list(v)) {
        if (std::find(known.begin(), known.end(), c) == known.end())
          errors.push_back(
              {"quantity", "\"" + c + "\"", "a comma-separated list of " + known_list});
        else if (std::find(q.columns.begin(), q.columns.end(), c) == q.columns.end())
          q.columns.push_back(c);  // each once: at most one prepared statement per column set
      }
    } else if (key == "every") {
      std::int64_t n = 0;
      if (!parse_integer(v, n) || n < 1 || n > 1000000000)
        errors.push_back({"every", "\"" + v + "\"", "an integer >= 1 (every N-th sample)"});
      else
        q.every = n;
    } else if (key == "format") {
      if (v != "json" && v != "csv") errors.push_back({"format", "\"" + v + "\"", "json or csv"});
      format = v;
    } else {
      errors.push_back({key, "\"" + v + "\"", "not a parameter here (quantity, every, format)"});
    }
  }
  if (!errors.empty()) return validation_problem(400, "bad query parameter", errors);
  if (q.columns.empty()) q.columns = {"time", "e_kin", "t_gran"};

  const auto run = jobs_.run(id);
  if (!run) return problem(404, "no such run", "there is no run " + std::to_string(id));
  q.run_id = run->cached_from.value_or(run->id);
  const auto source = q.run_id == run->id ? run : jobs_.run(q.run_id);
  if (source && !source->samples_pruned.empty())
    return problem(410, "samples pruned",
                   "the samples of run " + std::to_string(source->id) + " were pruned at " +
                       source->samples_pruned +
                       " (granlab prune); its results, cycle means, cost and frames are kept");
  const SeriesTable table = series_.read(q);

  HttpResponse r;
  if (format == "csv") {
    r.content_type = "text/csv";
    std::string out;
    for (std::size_t i = 0; i < table.columns.size(); ++i) out += (i ? "," : "") + table.columns[i];
    out += '\n';
    // The shortest text that reads back to the same double (std::to_chars): the values of the
    // JSON reply, bit for bit, in ~2/3 the bytes and a fraction of printf's time.
    out.reserve(out.size() + table.rows.size() * table.columns.size() * 20);
    char buf[40];
    for (const auto& row : table.rows) {
      for (std::size_t i = 0; i < row.size(); ++i) {
        char* p = buf;
        if (i) *p++ = ',';
        p = std::to_chars(p, buf + sizeof buf, row[i]).ptr;
        out.append(buf, p);
      }
      out += '\n';
    }
    r.body = std::move(out);
  } else {
    nlohmann::json cols = nlohmann::json::object();
    for (std::size_t i = 0; i < table.columns.size(); ++i) {
      // Counts stay integers in JSON ("step": 120, not 120.0).
      const bool integral = table.columns[i] == "step" || table.columns[i] == "cycle" ||
                            table.columns[i] == "contacts";
      nlohmann::json c = nlohmann::json::array();
      for (const auto& row : table.rows)
        c.push_back(integral ? nlohmann::json(std::int64_t(row[i])) : nlohmann::json(row[i]));
      cols[table.columns[i]] = std::move(c);
    }
    r.body = nlohmann::json{
        {"run_id", run->id},
        {"source_run_id", q.run_id},
        {"every", q.every},
        {"count", table.rows.size()},
        {"columns",
         cols}}.dump();
  }
  if (q.run_id != run->id) r.headers.emplace_back("X-Granlab-Source-Run", std::to_string(q.run_id));
  return r;
}

}  // namespace granlab::daemon
