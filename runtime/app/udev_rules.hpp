#pragma once
// Stable device names for the robot's two serial adapters (issue 17; docs/hardware.md#udev):
// the USB identity behind a tty (read from sysfs), the udev rule line that names it /dev/roomba
// or /dev/rplidar, and what `floorcast ports` advises about the rules the floorcast-runtime
// package installs (packaging/udev/60-floorcast.rules, which kPackagedRules must match: a
// test reads that file).
#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace floorcast::app {

struct UsbIdentity {
  std::string vendor, product, serial;  // four hex digits each; serial may be empty
  bool empty() const { return vendor.empty(); }
};

// The USB adapter behind `port` (a /dev node or a link to one): SYSFS/class/tty/NAME/device,
// then up its parents to the one with idVendor (the interface directories sit below the
// device). Empty when the port is not on USB (a pty, a built-in UART). `sysfs` is /sys except
// in tests.
UsbIdentity usb_identity(const std::filesystem::path& port,
                         const std::filesystem::path& sysfs = "/sys");

// One rule line naming the tty /dev/NAME, readable by dialout, and telling ModemManager to
// leave it alone (it otherwise sends AT probes to every new USB serial port, which the Roomba
// takes as Open Interface bytes). With the serial number when `id` has one.
std::string udev_rule(const UsbIdentity& id, std::string_view name);

// The adapters the package names by vendor:product alone (docs/hardware.md): the Roomba's
// Create 2 cable (FTDI FT231X) and the RPLIDAR A1's CP2102.
struct PackagedRule {
  const char* vendor;
  const char* product;
  const char* name;
  const char* what;
};
inline constexpr PackagedRule kPackagedRules[] = {
    {"0403", "6015", "roomba", "Roomba: iRobot Create 2 cable, FTDI FT231X"},
    {"10c4", "ea60", "rplidar", "RPLIDAR A1: Silicon Labs CP2102 adapter"},
};
inline constexpr const char* kPackagedRulesFile = "/lib/udev/rules.d/60-floorcast.rules";
inline constexpr const char* kLocalRulesFile = "/etc/udev/rules.d/60-floorcast.rules";

// A port `floorcast ports` identified: name is "roomba" or "rplidar".
struct FoundDevice {
  std::string port, name;
  UsbIdentity id;
};

// What `floorcast ports` prints after its table: for each identified USB device, whether the
// packaged rules already give it its name, and the rule lines (pinned to serial numbers) to
// write to kLocalRulesFile when they do not, or when two adapters share one identity.
std::string udev_advice(std::span<const FoundDevice> found);

}  // namespace floorcast::app
