#pragma once
// Ink colours of a CAD print as a user names them: "#00ff00" (or "00ff00"), a comma-separated
// list for several (map-tools grid --ink, building.yaml `ink`). Shared by map-tools and the
// manifest so both accept and refuse the same text.
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "floorcast/core/error.hpp"

namespace floorcast::core {

struct InkColour {
  std::uint8_t r = 0, g = 0, b = 0;
  std::string hex() const {
    char s[8];
    std::snprintf(s, sizeof s, "#%02x%02x%02x", r, g, b);
    return s;
  }
  friend bool operator==(const InkColour&, const InkColour&) = default;
};

inline InkColour parse_ink_colour(const std::string& text, const std::string& what) {
  std::size_t i = 0;
  while (i < text.size() && text[i] == ' ') ++i;
  std::size_t j = text.size();
  while (j > i && text[j - 1] == ' ') --j;
  std::string s = text.substr(i, j - i);
  if (!s.empty() && s[0] == '#') s.erase(0, 1);
  auto hex = [](char c) {
    return c >= '0' && c <= '9'   ? c - '0'
           : c >= 'a' && c <= 'f' ? c - 'a' + 10
           : c >= 'A' && c <= 'F' ? c - 'A' + 10
                                  : -1;
  };
  bool ok = s.size() == 6;
  for (char c : s) ok = ok && hex(c) >= 0;
  if (!ok)
    fail(what, ": '", text, "' is not a colour: expected #rrggbb (six hex digits, e.g. #00ff00)");
  auto byte = [&](std::size_t k) { return std::uint8_t(hex(s[k]) * 16 + hex(s[k + 1])); };
  return {byte(0), byte(2), byte(4)};
}

// "#00ff00,#ff0000": at least one colour, no repeats, none white (white is the paper).
inline std::vector<InkColour> parse_ink_list(const std::string& text, const std::string& what) {
  std::vector<InkColour> out;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = text.find(',', start);
    const InkColour c = parse_ink_colour(text.substr(start, comma - start), what);
    if (c == InkColour{255, 255, 255}) fail(what, ": #ffffff is the paper, not an ink");
    for (const InkColour& o : out)
      if (o == c) fail(what, ": colour ", c.hex(), " is given twice");
    out.push_back(c);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}

}  // namespace floorcast::core
