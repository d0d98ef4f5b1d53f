#pragma once
// The console's JSON: a small writer (RFC 8259) for what the server sends, and a strict,
// bounded reader of the flat request objects it receives. No JSON library: the writer is a
// string builder with comma bookkeeping, and the requests are one level of string and number
// fields, so a reader that refuses everything else is shorter than a dependency and easier to
// test for its refusals.
#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace floorcast::console {

class JsonWriter {
 public:
  JsonWriter& begin_object();
  JsonWriter& end_object();
  JsonWriter& begin_array();
  JsonWriter& end_array();
  // The next member's name (inside an object only).
  JsonWriter& key(std::string_view name);
  JsonWriter& value(std::string_view s);
  JsonWriter& value(const char* s) { return value(std::string_view(s)); }
  JsonWriter& value(bool b);
  JsonWriter& value(int v) { return value(std::int64_t{v}); }
  JsonWriter& value(std::int64_t v);
  JsonWriter& value(std::uint64_t v);
  // Seven significant digits (0.1 mm at 1 km, far below a 5 cm cell); NaN and infinities,
  // which JSON cannot carry, become null.
  JsonWriter& value(double v);
  JsonWriter& null();

  // The text so far; complete once every begin_* has its end_*.
  const std::string& str() const { return out_; }
  std::string take() { return std::move(out_); }

 private:
  void before_value();
  std::string out_;
  std::vector<bool> first_;  // per open container: no member written yet
  bool after_key_ = false;
};

// A JSON string literal with the escapes RFC 8259 §7 requires (quotes, backslash, controls).
void append_json_string(std::string& out, std::string_view s);

// A flat JSON object: member name -> string or number. Anything else (nesting, arrays, true,
// false, null, duplicate names, trailing bytes, more than kMaxMembers members, a body over
// kMaxBytes) is refused with a core::Error naming the byte offset or the member.
struct FlatObject {
  static constexpr std::size_t kMaxBytes = 4096;
  static constexpr std::size_t kMaxMembers = 16;
  std::map<std::string, std::variant<std::string, double>, std::less<>> members;
};
FlatObject parse_flat_object(std::string_view text);

}  // namespace floorcast::console
