#include "analysis/csv_table.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <sstream>

#include "scene/field_error.hpp"

namespace granlab {
namespace {

std::string trim(const std::string& s) {
  const size_t a = s.find_first_not_of(" \t\r");
  if (a == std::string::npos) return "";
  const size_t b = s.find_last_not_of(" \t\r");
  std::string t = s.substr(a, b - a + 1);
  if (t.size() >= 2 && t.front() == '"' && t.back() == '"') t = t.substr(1, t.size() - 2);
  return t;
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  bool quoted = false;
  for (char c : line) {
    if (c == '"') quoted = !quoted;
    if (c == ',' && !quoted) {
      cells.push_back(trim(cell));
      cell.clear();
    } else {
      cell += c;
    }
  }
  cells.push_back(trim(cell));
  return cells;
}

bool parse_number(const std::string& s, double& out) {
  std::string lower = s;
  std::transform(lower.begin(), lower.end(), lower.begin(), ::tolower);
  if (lower == "nan") {
    out = std::numeric_limits<double>::quiet_NaN();
    return true;
  }
  if (s.empty()) return false;
  char* end = nullptr;
  errno = 0;
  out = std::strtod(s.c_str(), &end);
  return end == s.c_str() + s.size() && errno != ERANGE;
}

}  // namespace

CsvTable CsvTable::parse(const std::string& text, const std::string& source) {
  CsvTable t;
  t.source_ = source;
  std::istringstream in(text);
  std::string line;
  int line_no = 0;
  std::vector<FieldError> bad;
  while (std::getline(in, line)) {
    ++line_no;
    const std::string stripped = trim(line);
    if (stripped.empty() || stripped[0] == '#') continue;
    std::vector<std::string> cells = split(line);
    const std::string where = source + ":" + std::to_string(line_no);
    if (t.header_.empty()) {
      t.header_ = cells;
      for (size_t i = 0; i < cells.size(); ++i)
        for (size_t k = 0; k < i; ++k)
          if (cells[i] == cells[k])
            bad.push_back({where, "\"" + cells[i] + "\"", "each column name once"});
      t.columns_.assign(cells.size(), {});
      continue;
    }
    if (cells.size() != t.header_.size()) {
      bad.push_back({where, std::to_string(cells.size()) + " cells",
                     std::to_string(t.header_.size()) + " cells, one per header column"});
      continue;
    }
    for (size_t i = 0; i < cells.size(); ++i) {
      double v = 0;
      if (!parse_number(cells[i], v))
        bad.push_back({where + " column " + t.header_[i], "\"" + cells[i] + "\"", "a number"});
      t.columns_[i].push_back(v);
    }
    if (bad.size() > 20) break;
  }
  if (t.header_.empty()) bad.push_back({source, "empty", "a header row and data rows"});
  if (!bad.empty()) throw InvalidInput(std::move(bad));
  return t;
}

bool CsvTable::has(const std::string& c) const {
  return std::find(header_.begin(), header_.end(), c) != header_.end();
}

const std::vector<double>& CsvTable::column(const std::string& name) const {
  const auto it = std::find(header_.begin(), header_.end(), name);
  if (it == header_.end()) {
    std::string present;
    for (const std::string& h : header_) present += (present.empty() ? "" : ", ") + h;
    throw InvalidInput({{source_ + " column " + name, "missing",
                         "a column named " + name + " (present: " + present + ")"}});
  }
  return columns_[size_t(it - header_.begin())];
}

std::optional<std::string> CsvTable::first_of(const std::vector<std::string>& names) const {
  for (const std::string& n : names)
    if (has(n)) return n;
  return std::nullopt;
}

}  // namespace granlab
