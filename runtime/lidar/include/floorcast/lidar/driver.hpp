#pragma once
// The RPLIDAR A1 driver over io::ByteStream: GET_INFO, GET_HEALTH, RESET, SCAN, STOP, the motor
// by DTR, and io::ScanSource handing out whole revolutions. The same driver runs on the real
// serial port, on the simulator's pseudo-terminal and on an in-memory FakeLink.
//
// Health: the protocol document's "protection stop" is status 2 (error); the device then
// refuses to scan until it is reset. start_scan() checks the health first; on an error it
// reports, resets, and checks again, and only a second error is thrown to the caller.
#include <cstdint>
#include <functional>
#include <string>

#include "floorcast/io/byte_stream.hpp"
#include "floorcast/io/clock.hpp"
#include "floorcast/io/scan.hpp"
#include "floorcast/lidar/protocol.hpp"
#include "floorcast/lidar/scan_assembler.hpp"

namespace floorcast::lidar {

struct DriverOptions {
  std::size_t max_beams = 4096;
  // How long a response descriptor may take (the A1 answers within milliseconds).
  core::Duration response_timeout = std::chrono::milliseconds(1000);
  // After RESET the A1 reboots and prints a banner; the protocol document asks for a wait
  // before the next request (the SDK waits 2 ms, real units need longer to boot).
  core::Duration reset_settle = std::chrono::milliseconds(600);
  // No revolution for this long while scanning: the device fell silent (a protection stop
  // while spinning, a lost SCAN). The driver says so, stops, and the next call starts the scan
  // again through the health check (and its reset). An A1 revolution takes ~0.18 s.
  core::Duration scan_silence = std::chrono::milliseconds(1000);
  // After STOP "wait at least 1 ms before sending another request" (protocol document).
  core::Duration stop_settle = std::chrono::milliseconds(20);
  // The motor line: called with true to stop the A1's motor (DTR set) and false to run it
  // (DTR cleared), as the Slamtec SDK does. Empty: no motor control (a pty; an A2/A3).
  std::function<void(bool dtr)> set_dtr;
  // Where the driver says what it did on its own (a reset after a health error).
  std::function<void(const std::string&)> report;
};

class RplidarDriver final : public io::ScanSource {
 public:
  RplidarDriver(io::ByteStream& port, const io::Clock& clock, DriverOptions options = {});
  // Stops scanning and the motor; never throws.
  ~RplidarDriver() override;
  RplidarDriver(const RplidarDriver&) = delete;
  RplidarDriver& operator=(const RplidarDriver&) = delete;

  DeviceInfo get_info();
  Health get_health();
  // RESET, then waits reset_settle and discards the boot banner.
  void reset();
  // The health, after one reset when it was an error; throws when it still is.
  Health ensure_healthy();
  // ensure_healthy(), motor on, SCAN, its descriptor checked.
  void start_scan();
  // STOP, motor off; what was still in flight is discarded.
  void stop();
  bool scanning() const { return scanning_; }

  // Starts scanning when not yet scanning. Each revolution once, stamped with the clock when
  // its closing start flag arrived; no allocation per scan once `out` has been filled once.
  // After scan_silence without a revolution it stops and returns false; the next call restarts.
  bool next(core::TimePoint deadline, io::Scan& out) override;

  const NodeParser& parser() const { return parser_; }
  const ScanAssembler& assembler() const { return assembler_; }

 private:
  void send(Command c);
  Descriptor read_descriptor(Command c);
  void read_exact(std::span<std::uint8_t> into, core::TimePoint deadline, const char* what);
  void discard_input(core::Duration quiet);
  void say(const std::string& s) const;

  io::ByteStream& port_;
  const io::Clock& clock_;
  DriverOptions options_;
  NodeParser parser_;
  ScanAssembler assembler_;
  bool scanning_ = false;
  std::uint32_t sequence_ = 0;
  core::TimePoint last_revolution_;
};

}  // namespace floorcast::lidar
