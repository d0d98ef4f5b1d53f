#pragma once
// The map console (docs/console.md): a small HTTP server inside the robot's process, over the
// run loop's StatusBoard and the building's Site. It serves the page (embedded in the binary),
// the site, the maps, the latest status, a Server-Sent Events stream of statuses and the
// operator's requests, from its own threads; the loop never waits for it (status.hpp).
#include <chrono>
#include <cstddef>
#include <memory>
#include <string>

#include "floorcast/console/api.hpp"
#include "floorcast/console/site.hpp"
#include "floorcast/robot/status.hpp"

namespace floorcast::console {

struct ServerOptions {
  // SSE events at most this often: ~5 Hz is smooth for a robot at 0.3 m/s and costs a browser
  // far less than the loop's publishing rate would.
  std::chrono::milliseconds min_event_interval{200};
  std::size_t max_streams = 4;      // open /api/events streams; more get 503
  std::size_t recent_cycles = 200;  // total_ms values kept for the cycle-time plot
  // A comment line on an idle event stream this often, so a browser that went away is noticed
  // (the second write after it left fails) and frees its stream slot within a few seconds: a
  // page reloaded a few times in a row must not find every slot held by its dead predecessors.
  std::chrono::milliseconds keep_alive{2'000};
};

class Server {
 public:
  // Binds `address` and starts serving. Throws core::Error naming the address when it cannot
  // be bound (the port taken, or the address not this machine's). Binds any address it is
  // given: the loopback-only policy is start()'s.
  Server(robot::StatusBoard& board, Site site, const Address& address, ServerOptions options = {});
  // Stops serving: open event streams end (within ~100 ms), threads are joined.
  ~Server();
  Server(const Server&) = delete;
  Server& operator=(const Server&) = delete;

  int port() const;         // the bound port (useful after binding port 0)
  std::string url() const;  // http://HOST:PORT/

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// What `floorcast run --http ADDRESS [--http-allow-remote]` calls: parses ADDRESS, refuses an
// address that is not loopback unless `allow_remote` (the console can drive the robot and has
// no authentication), and starts a Server. The Site is copied.
std::unique_ptr<Server> start(robot::StatusBoard& board, const Site& site,
                              const std::string& address, bool allow_remote);

}  // namespace floorcast::console
