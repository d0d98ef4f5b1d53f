#include "floorcast/report/csv.hpp"

#include <charconv>
#include <cmath>

#include "floorcast/core/error.hpp"
#include "floorcast/core/file_io.hpp"

namespace floorcast::report {
namespace {

std::string join(const std::vector<std::string>& columns) {
  std::string s;
  for (std::size_t i = 0; i < columns.size(); ++i) s += (i ? "," : "") + columns[i];
  return s;
}

std::string_view strip_cr(std::string_view s) {
  if (!s.empty() && s.back() == '\r') s.remove_suffix(1);
  return s;
}

}  // namespace

CsvReader::CsvReader(const std::filesystem::path& path, std::vector<std::string> columns,
                     bool last_column_takes_rest, std::size_t max_bytes)
    : name_(path.string()),
      text_(core::read_file(path, max_bytes)),
      columns_(std::move(columns)),
      rest_(last_column_takes_rest) {
  const std::string header = join(columns_);
  const std::size_t end = std::min(text_.find('\n'), text_.size());
  const std::string_view first = strip_cr(std::string_view(text_).substr(0, end));
  if (text_.empty()) core::fail(name_, ": empty file (expected the header ", header, ")");
  if (first != header)
    core::fail(name_, ":1: header is '", std::string(first), "', expected '", header, "'");
  pos_ = end + 1;
  line_ = 1;
}

bool CsvReader::next() {
  while (pos_ < text_.size()) {
    const std::size_t end = std::min(text_.find('\n', pos_), text_.size());
    row_ = strip_cr(std::string_view(text_).substr(pos_, end - pos_));
    pos_ = end + 1;
    ++line_;
    if (row_.find_first_not_of(" \t") == std::string_view::npos) continue;
    starts_.clear();
    fields_.clear();
    std::size_t at = 0;
    for (std::size_t c = 0; c < columns_.size(); ++c) {
      const bool last = c + 1 == columns_.size();
      std::size_t comma = row_.find(',', at);
      if (last && rest_) comma = std::string_view::npos;
      if (!last && comma == std::string_view::npos)
        core::fail(name_, ":", line_, ":", row_.size() + 1, ": only ", c + 1, " of the ",
                   columns_.size(), " fields (", join(columns_), ")");
      if (last && comma != std::string_view::npos)
        core::fail(name_, ":", line_, ":", comma + 1, ": more than ", columns_.size(), " fields (",
                   join(columns_), ")");
      const std::size_t stop = last ? row_.size() : comma;
      starts_.push_back(at);
      fields_.push_back(row_.substr(at, stop - at));
      at = stop + 1;
    }
    return true;
  }
  return false;
}

std::string_view CsvReader::field(std::size_t column) const {
  if (column >= fields_.size()) core::fail(name_, ": no field ", column, " (a reader's bug)");
  return fields_[column];
}

void CsvReader::fail_at(std::size_t column, std::string_view what) const {
  const std::size_t col = column < starts_.size() ? starts_[column] + 1 : 1;
  core::fail(name_, ":", line_, ":", col, ": ",
             column < columns_.size() ? columns_[column] : std::string("?"), ": ",
             std::string(what));
}

double CsvReader::number(std::size_t column, double lo, double hi) const {
  const std::string_view f = field(column);
  double v = 0;
  const auto [p, ec] = std::from_chars(f.data(), f.data() + f.size(), v);
  if (f.empty() || ec != std::errc() || p != f.data() + f.size() || !std::isfinite(v))
    fail_at(column, core::str_cat("expected a number, got '", std::string(f), "'"));
  if (v < lo || v > hi)
    fail_at(column, core::str_cat("expected a number in [", lo, ", ", hi, "], got ", v));
  return v;
}

int CsvReader::integer(std::size_t column, int lo, int hi) const {
  const std::string_view f = field(column);
  long v = 0;
  const auto [p, ec] = std::from_chars(f.data(), f.data() + f.size(), v);
  if (f.empty() || ec != std::errc() || p != f.data() + f.size())
    fail_at(column, core::str_cat("expected an integer, got '", std::string(f), "'"));
  if (v < lo || v > hi)
    fail_at(column, core::str_cat("expected an integer in [", lo, ", ", hi, "], got ", v));
  return int(v);
}

bool CsvReader::flag(std::size_t column) const {
  const std::string_view f = field(column);
  if (f != "0" && f != "1")
    fail_at(column, core::str_cat("expected 0 or 1, got '", std::string(f), "'"));
  return f == "1";
}

}  // namespace floorcast::report
