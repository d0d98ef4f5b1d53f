#pragma once
// ByteStream: the seam below both device drivers (DESIGN.md "Seams"). A serial port, a
// pseudo-terminal and the in-memory fake all move bytes this way, so the Open Interface and
// RPLIDAR drivers are tested on the same calls they use on the robot.
#include <cstddef>
#include <cstdint>
#include <span>

#include "floorcast/core/error.hpp"
#include "floorcast/core/time.hpp"

namespace floorcast::io {

// The stream is gone (EIO, ENODEV, hang-up, closed peer): the driver closes it and reconnects.
class StreamClosedError : public core::Error {
 public:
  using core::Error::Error;
};

class ByteStream {
 public:
  virtual ~ByteStream() = default;
  // Reads what is available into `into`, waiting until at least one byte arrived or the
  // stream's clock reaches `deadline`; returns the byte count (0: the deadline passed). Throws
  // StreamClosedError when the other side is gone.
  virtual std::size_t read(std::span<std::uint8_t> into, core::TimePoint deadline) = 0;
  // Writes all of `bytes` (blocking while the device's buffer is full). Throws
  // StreamClosedError when the other side is gone.
  virtual void write(std::span<const std::uint8_t> bytes) = 0;
};

}  // namespace floorcast::io
