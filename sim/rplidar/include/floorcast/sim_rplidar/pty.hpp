#pragma once
// The device end of a pseudo-terminal: what a simulator writes here, a driver reads from
// path() as from a serial port. The slave side is held open too, so the master never sees EIO
// between two clients, and it is put in raw mode, so no byte is echoed or translated.
// write() never blocks: what the slave's buffer cannot take is dropped and counted, as a UART
// keeps sending whether anyone reads or not.
#include <cstdint>
#include <filesystem>

#include "floorcast/io/byte_stream.hpp"
#include "floorcast/io/clock.hpp"

namespace floorcast::sim_rplidar {

class PtyDevice final : public io::ByteStream {
 public:
  explicit PtyDevice(const io::Clock& clock);
  ~PtyDevice() override;
  PtyDevice(const PtyDevice&) = delete;
  PtyDevice& operator=(const PtyDevice&) = delete;

  const std::filesystem::path& path() const { return path_; }
  std::size_t read(std::span<std::uint8_t> into, core::TimePoint deadline) override;
  void write(std::span<const std::uint8_t> bytes) override;
  // The device vanishes: both ends close; the client's next read sees EIO / hang-up.
  void close();
  std::uint64_t dropped_bytes() const { return dropped_; }

 private:
  const io::Clock& clock_;
  int master_ = -1, slave_ = -1;
  std::filesystem::path path_;
  std::uint64_t dropped_ = 0;
};

}  // namespace floorcast::sim_rplidar
