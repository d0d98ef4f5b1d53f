#include "floorcast/maptools/polyline_csv.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <map>

#include "floorcast/core/error.hpp"
#include "floorcast/core/file_io.hpp"
#include "floorcast/core/limits.hpp"
#include "floorcast/core/units.hpp"
#include "floorcast/maptools/bounds.hpp"

namespace floorcast::maptools {
namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t' || s.front() == '"'))
    s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r' || s.back() == '"'))
    s.remove_suffix(1);
  return s;
}

std::vector<std::string_view> split(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t start = 0;
  for (std::size_t i = 0; i <= line.size(); ++i)
    if (i == line.size() || line[i] == ',' || line[i] == ';') {
      out.push_back(trim(line.substr(start, i - start)));
      start = i + 1;
    }
  return out;
}

bool is_number(std::string_view f) {
  double v;
  const auto [end, ec] = std::from_chars(f.data(), f.data() + f.size(), v);
  return end != f.data() && (ec == std::errc() || ec == std::errc::result_out_of_range);
}

std::string lower(std::string_view s) {
  std::string out(s);
  std::transform(out.begin(), out.end(), out.begin(),
                 [](unsigned char c) { return char(std::tolower(c)); });
  return out;
}

class Reader {
 public:
  Reader(const std::string& name, std::string_view default_unit, bool explicit_unit)
      : name_(name), unit_(default_unit), explicit_(explicit_unit) {
    core::unit_scale_m(unit_, name_);  // validates the unit itself
  }

  // A number with an optional unit suffix, in metres.
  double number(std::string_view field, int line, const char* what) {
    double v = 0;
    const auto [end, ec] = std::from_chars(field.data(), field.data() + field.size(), v);
    if (end == field.data() || ec != std::errc())
      core::fail(name_, ":", line, ": field '", what, "' is not a number: '", field, "'");
    if (!std::isfinite(v))
      core::fail(name_, ":", line, ": field '", what, "' is not finite: '", field, "'");
    std::string_view suffix = trim(field.substr(std::size_t(end - field.data())));
    if (!suffix.empty()) {
      if (suffix != "mm" && suffix != "cm" && suffix != "m")
        core::fail(name_, ":", line, ": field '", what, "' has unknown unit '", suffix,
                   "' (expected mm, cm or m)");
      if (suffix_seen_.empty()) {
        if (explicit_ && suffix != unit_)
          core::fail(name_, ":", line, ": mixed units: '", field, "' is in ", suffix,
                     " but the units are ", unit_);
        suffix_seen_ = std::string(suffix);
        suffix_line_ = line;
        unit_ = suffix_seen_;
      } else if (suffix != suffix_seen_) {
        core::fail(name_, ":", line, ": mixed units: '", field, "' is in ", suffix, " but line ",
                   suffix_line_, " used ", suffix_seen_);
      }
    } else if (!suffix_seen_.empty()) {
      core::fail(name_, ":", line, ": mixed units: '", field, "' has no unit but line ",
                 suffix_line_, " used ", suffix_seen_);
    }
    return v;
  }
  // Applied once the whole file is read (a suffix on a later line sets the unit for all).
  double scale() const { return core::unit_scale_m(unit_, name_); }
  const std::string& unit() const { return unit_; }

 private:
  std::string name_;
  std::string unit_;
  bool explicit_;
  std::string suffix_seen_;
  int suffix_line_ = 0;
};

}  // namespace

PolylineCsv parse_polyline_csv(std::string_view text, const std::string& name,
                               std::string_view default_unit, bool unit_is_explicit) {
  Reader rd(name, default_unit, unit_is_explicit);
  PolylineCsv out;
  // A UTF-8 byte-order mark (spreadsheet exports on Windows write one) is not part of the header.
  if (text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);
  std::vector<std::pair<int, std::string_view>> lines;
  {
    int n = 0;
    std::size_t start = 0;
    for (std::size_t i = 0; i <= text.size(); ++i)
      if (i == text.size() || text[i] == '\n') {
        ++n;
        lines.emplace_back(n, text.substr(start, i - start));
        start = i + 1;
      }
  }
  // The header, if any, is the first non-blank line whose first field is not a number.
  std::size_t first = 0;
  while (first < lines.size() && trim(lines[first].second).empty()) ++first;
  if (first == lines.size()) core::fail(name, ": no polyline rows");
  int ix = 0, iy = 1, iid = -1, ibulge = -1;
  std::size_t body = first;
  const auto head = split(lines[first].second);
  if (!is_number(head[0])) {
    body = first + 1;
    for (std::size_t k = 0; k < head.size(); ++k) {
      const std::string h = lower(head[k]);
      if (h == "polyline" || h == "id" || h == "polyline_id")
        iid = int(k);
      else if (h == "x" || h.rfind("x ", 0) == 0 || h.rfind("x[", 0) == 0)
        ix = int(k);
      else if (h == "y" || h.rfind("y ", 0) == 0 || h.rfind("y[", 0) == 0)
        iy = int(k);
      else if (h == "bulge")
        ibulge = int(k);
      else if (h != "z" && h.rfind("z ", 0) != 0 && h.rfind("z[", 0) != 0)
        core::fail(name, ":", lines[first].first, ": unknown column '", head[k],
                   "' (expected x, y, z, or polyline, x, y, z, bulge)");
    }
    if (ibulge >= 0 && iid < 0)
      core::fail(name, ":", lines[first].first, ": a bulge column needs a polyline id column");
    out.keyed = iid >= 0;
  }
  const int needed = std::max({ix, iy, iid, ibulge}) + 1;

  std::map<std::string, std::size_t> index;  // keyed: id -> position in out.polylines
  bool start_new = true;
  for (std::size_t li = body; li < lines.size(); ++li) {
    const auto [line_no, raw] = lines[li];
    if (trim(raw).empty()) {
      start_new = true;  // plain form: a blank line ends a polyline
      continue;
    }
    const auto f = split(raw);
    if (int(f.size()) < needed)
      core::fail(name, ":", line_no, ": ", f.size(), " fields, expected at least ", needed);
    if (!out.keyed && f.size() > 3)
      core::fail(name, ":", line_no, ": ", f.size(), " fields, expected x,y or x,y,z");
    Polyline* pl;
    if (out.keyed) {
      const std::string id(f[std::size_t(iid)]);
      if (id.empty()) core::fail(name, ":", line_no, ": empty polyline id");
      auto it = index.find(id);
      if (it == index.end()) {
        it = index.emplace(id, out.polylines.size()).first;
        out.polylines.push_back({id, {}, {}, {}});
      }
      pl = &out.polylines[it->second];
    } else {
      if (start_new)
        out.polylines.push_back({std::to_string(out.polylines.size() + 1), {}, {}, {}});
      start_new = false;
      pl = &out.polylines.back();
    }
    const double x = rd.number(f[std::size_t(ix)], line_no, "x");
    const double y = rd.number(f[std::size_t(iy)], line_no, "y");
    if (f.size() > 2 && !out.keyed) rd.number(f[2], line_no, "z");  // validated, unused
    double bulge = 0;
    if (ibulge >= 0 && !f[std::size_t(ibulge)].empty()) {
      bulge = 0;
      const auto b = f[std::size_t(ibulge)];
      const auto [end, ec] = std::from_chars(b.data(), b.data() + b.size(), bulge);
      if (end != b.data() + b.size() || ec != std::errc() || !std::isfinite(bulge))
        core::fail(name, ":", line_no, ": field 'bulge' is not a finite number: '", b, "'");
      bounds::kBulge.check(bulge, core::str_cat(name, ":", line_no, ": field 'bulge' (",
                                                "tan of a quarter of the arc's angle: 1 is a "
                                                "semicircle)"));
    }
    pl->points.push_back({x, y});
    pl->bulges.push_back(bulge);
    pl->lines.push_back(line_no);
  }
  const double s = rd.scale();
  for (Polyline& pl : out.polylines)
    for (std::size_t k = 0; k < pl.points.size(); ++k) {
      core::Vec2& v = pl.points[k];
      v = s * v;
      // In metres, after the unit: a coordinate of 1e300 (or a bit flip) must not become a mesh.
      const std::string where = core::str_cat(name, ":", pl.lines[k], ": polyline ", pl.id);
      core::limits::kCoordinate.check(v.x, where + " x");
      core::limits::kCoordinate.check(v.y, where + " y");
    }
  out.unit = rd.unit();
  if (out.polylines.empty()) core::fail(name, ": no polyline rows");
  return out;
}

PolylineCsv read_polyline_csv(const std::filesystem::path& path, std::string_view default_unit,
                              bool unit_is_explicit) {
  return parse_polyline_csv(core::read_file(path, std::size_t{256} << 20), path.string(),
                            default_unit, unit_is_explicit);
}

std::string format_polyline_csv(const std::vector<Polyline>& polylines) {
  std::string out = "polyline,x,y\n";
  for (const Polyline& pl : polylines)
    for (const core::Vec2& v : pl.points) out += core::str_cat(pl.id, ",", v.x, ",", v.y, "\n");
  return out;
}

}  // namespace floorcast::maptools
