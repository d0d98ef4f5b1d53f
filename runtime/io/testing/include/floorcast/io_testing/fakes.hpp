#pragma once
// Fakes of the robot seams for tests (STYLE.md §12): a clock the test advances, an in-memory
// byte pipe, a scripted scan source and a base that records what it was told.
#include <deque>
#include <memory>
#include <mutex>
#include <vector>

#include "floorcast/io/base.hpp"
#include "floorcast/io/byte_stream.hpp"
#include "floorcast/io/clock.hpp"
#include "floorcast/io/scan.hpp"

namespace floorcast::io::testing {

class FakeClock final : public Clock {
 public:
  explicit FakeClock(core::TimePoint start = core::TimePoint{}) : now_(start) {}
  core::TimePoint now() const override { return now_; }
  void advance(core::Duration d) { now_ += d; }
  void set(core::TimePoint t) { now_ = t; }

 private:
  core::TimePoint now_;
};

// One direction of bytes, shared by the two ends of a FakeLink.
struct FakeChannel {
  std::mutex mutex;
  std::deque<std::uint8_t> bytes;
  bool closed = false;
};

// One end of an in-memory, full-duplex link: what one end writes, the other reads. read()
// returns what is buffered without waiting (a FakeClock cannot pass the deadline by itself);
// closing either end makes both throw StreamClosedError, like a vanished serial port.
class FakeStream final : public ByteStream {
 public:
  FakeStream(std::shared_ptr<FakeChannel> in, std::shared_ptr<FakeChannel> out)
      : in_(std::move(in)), out_(std::move(out)) {}
  std::size_t read(std::span<std::uint8_t> into, core::TimePoint) override {
    std::lock_guard lock(in_->mutex);
    if (in_->closed && in_->bytes.empty()) throw StreamClosedError("fake stream: closed");
    std::size_t n = 0;
    while (n < into.size() && !in_->bytes.empty()) {
      into[n++] = in_->bytes.front();
      in_->bytes.pop_front();
    }
    return n;
  }
  void write(std::span<const std::uint8_t> bytes) override {
    std::lock_guard lock(out_->mutex);
    if (out_->closed) throw StreamClosedError("fake stream: closed");
    out_->bytes.insert(out_->bytes.end(), bytes.begin(), bytes.end());
  }
  void close() {
    for (auto* c : {in_.get(), out_.get()}) {
      std::lock_guard lock(c->mutex);
      c->closed = true;
    }
  }

 private:
  std::shared_ptr<FakeChannel> in_, out_;
};

struct FakeLink {
  FakeLink()
      : a_to_b(std::make_shared<FakeChannel>()),
        b_to_a(std::make_shared<FakeChannel>()),
        a(b_to_a, a_to_b),
        b(a_to_b, b_to_a) {}
  std::shared_ptr<FakeChannel> a_to_b, b_to_a;
  FakeStream a, b;
};

// Hands out the queued scans in order, one per next(); false when the queue is empty.
class FakeScanSource final : public ScanSource {
 public:
  void push(Scan s) { queue_.push_back(std::move(s)); }
  bool next(core::TimePoint, Scan& out) override {
    if (queue_.empty()) return false;
    const Scan& s = queue_.front();
    out.clear();
    for (std::size_t i = 0; i < s.size(); ++i)
      out.push(s.bearing_rad[i], s.range_m[i], s.quality[i]);
    out.stamp = s.stamp;
    out.sequence = s.sequence;
    out.uniform = s.uniform;
    queue_.pop_front();
    return true;
  }

 private:
  std::deque<Scan> queue_;
};

// A base whose state the test sets and which records every drive command.
class FakeBase final : public BaseSource, public DriveSink {
 public:
  BaseState state;
  std::vector<DriveCommand> commands;
  BaseState poll() override { return state; }
  void drive(const DriveCommand& c) override { commands.push_back(c); }
};

}  // namespace floorcast::io::testing
