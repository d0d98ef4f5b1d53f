#pragma once
// What the console's endpoints say, apart from HTTP (docs/console.md "API"): the site and a
// status as JSON, the operator's request parsed from JSON, a module's map as PNG, and the
// listening address. The server (server.hpp) only routes to these.
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "floorcast/artifacts/occupancy_grid.hpp"
#include "floorcast/console/site.hpp"
#include "floorcast/robot/status.hpp"

namespace floorcast::console {

// GET /api/site.
std::string site_json(const Site& site);

// GET /api/status and each SSE `status` event: `s` and the total_ms of the newest published
// cycles, oldest first (the page's cycle-time plot).
std::string status_json(const robot::Status& s, std::span<const double> recent_total_ms);

// POST /api/request: {"kind": "set_start"|"global"|"set_goal"|"stop"|"resume", "module": N,
// "x": m, "y": m, "theta": rad}. set_start needs module, x, y, theta; set_goal module, x, y;
// global module; stop and resume nothing (a module is ignored). The module must be in the
// site and x, y inside its grid. Throws core::Error naming the member that is wrong.
robot::Request parse_request(std::string_view body, const Site& site);

// The grid as an image, one pixel per cell (free white, occupied black, unknown grey), image
// row 0 the grid's top row; a grid wider or taller than kMaxMapSide cells is reduced by the
// smallest integer factor that fits, a block occupied when any of its cells is.
inline constexpr int kMaxMapSide = 4096;
std::vector<std::uint8_t> map_png(const artifacts::OccupancyGrid& grid);

// "HOST:PORT": HOST an IPv4 literal, "localhost" (127.0.0.1) or an IPv6 literal in brackets;
// PORT 0..65535 (0: any free port, for tests). Throws naming what is wrong.
struct Address {
  std::string host;  // numeric, as bound (brackets removed)
  int port = 0;
  bool loopback() const;  // 127.0.0.0/8 or ::1
};
Address parse_address(std::string_view text);

}  // namespace floorcast::console
