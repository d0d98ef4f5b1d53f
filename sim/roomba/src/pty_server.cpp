#include "floorcast/sim_roomba/pty_server.hpp"

#include <array>
#include <vector>

namespace floorcast::sim_roomba {

namespace {
constexpr core::Duration kSlice = std::chrono::milliseconds(2);
}

PtyServer::PtyServer(const io::Clock& clock, std::string link, roomba::WheelGeometry wheels)
    : clock_(clock), link_(std::move(link)), device_(wheels) {
  pty_ = std::make_unique<io::Pty>(clock_);
  if (!link_.empty()) pty_->link(link_);
  thread_ = std::thread([this] { run(); });
}

PtyServer::~PtyServer() {
  quit_ = true;
  if (thread_.joinable()) thread_.join();
}

std::string PtyServer::port() const {
  std::lock_guard lock(mutex_);
  return link_.empty() ? pty_->slave_path() : link_;
}

void PtyServer::kill_port(core::Duration down_for) {
  std::lock_guard lock(mutex_);
  pty_->close();
  dead_ = true;
  revive_at_ = clock_.now() + down_for;
}

void PtyServer::run() {
  std::array<std::uint8_t, 512> buf{};
  std::vector<std::uint8_t> out;
  while (!quit_) {
    const core::TimePoint now = clock_.now();
    bool dead;
    {
      std::lock_guard lock(mutex_);
      if (dead_ && now >= revive_at_) {
        pty_ = std::make_unique<io::Pty>(clock_);
        if (!link_.empty()) pty_->link(link_);
        dead_ = false;
      }
      dead = dead_;
    }
    if (dead) {
      io::sleep_until(clock_, now + kSlice);
      continue;
    }
    // The master is only closed under the lock by kill_port(); reading outside it would race
    // with that, so read without waiting under the lock and sleep outside.
    std::size_t n = 0;
    out.clear();
    {
      std::lock_guard lock(mutex_);
      if (!dead_) {
        n = pty_->read(buf, now);
        device_.receive(std::span(buf).first(n), now, out);
        device_.advance(now, out);
        if (!out.empty()) pty_->write(out);
      }
    }
    if (n == 0) io::sleep_until(clock_, now + kSlice);
  }
}

}  // namespace floorcast::sim_roomba
