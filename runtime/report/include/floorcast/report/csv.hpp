#pragma once
// The run's CSV files (telemetry, estimate, truth, events) read back for people: every field
// checked, and every error names the file, the line, the column (1-based characters) and the
// field, e.g. "run.csv:12:31: total_ms: expected a number >= 0, got 'abc'".
#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace floorcast::report {

class CsvReader {
 public:
  // Reads the whole file (refusing one over max_bytes before allocating) and checks that its
  // first line is exactly `columns` joined by commas. `last_column_takes_rest`: the last field
  // is the rest of the line, commas included (free text such as an event's detail).
  CsvReader(const std::filesystem::path& path, std::vector<std::string> columns,
            bool last_column_takes_rest = false, std::size_t max_bytes = std::size_t{1} << 30);

  // Moves to the next non-blank line; false at the end. Throws unless it has one field per
  // column.
  bool next();
  std::size_t line() const { return line_; }
  const std::string& name() const { return name_; }

  std::string_view field(std::size_t column) const;  // raw text
  bool empty(std::size_t column) const { return field(column).empty(); }
  // A finite number (the whole field, no spaces) within [lo, hi].
  double number(std::size_t column, double lo = -1e300, double hi = 1e300) const;
  // An integer within [lo, hi].
  int integer(std::size_t column, int lo, int hi) const;
  // "0" or "1".
  bool flag(std::size_t column) const;

  // Throws floorcast::core::Error: "<file>:<line>:<col>: <column name>: <what>".
  [[noreturn]] void fail_at(std::size_t column, std::string_view what) const;

 private:
  std::string name_;
  std::string text_;
  std::vector<std::string> columns_;
  bool rest_;
  std::size_t pos_ = 0, line_ = 0;
  std::string_view row_;
  std::vector<std::size_t> starts_;  // field offsets within row_
  std::vector<std::string_view> fields_;
};

}  // namespace floorcast::report
