// A numeric CSV table with a header row, parsed from text (the caller reads the file), with
// columns found by name: how the analysis commands take a lab's measured data.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace granlab {

class CsvTable {
 public:
  // Throws InvalidInput naming `<source>:<line>` and the column for a malformed cell, a row
  // of the wrong length, an empty table or a repeated column name. Blank lines and lines
  // starting with '#' are skipped; cells may be quoted; "nan" is read as NaN (and refused
  // later by the analysis that meets it, with the column and row named).
  static CsvTable parse(const std::string& text, const std::string& source);

  bool has(const std::string& column) const;
  // Throws InvalidInput naming the missing column and listing the ones present.
  const std::vector<double>& column(const std::string& name) const;
  // The first of `names` present, or nullopt.
  std::optional<std::string> first_of(const std::vector<std::string>& names) const;
  const std::vector<std::string>& header() const { return header_; }
  size_t rows() const { return columns_.empty() ? 0 : columns_.front().size(); }
  const std::string& source() const { return source_; }

 private:
  std::string source_;
  std::vector<std::string> header_;
  std::vector<std::vector<double>> columns_;
};

}  // namespace granlab
