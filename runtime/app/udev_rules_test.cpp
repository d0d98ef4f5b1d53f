// The USB identity behind a tty, read from a fake sysfs tree laid out as Linux lays out a USB
// serial adapter; the rule lines; the advice; and the packaged rules file against kPackagedRules.
#include "udev_rules.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>

#include "floorcast/testing/testing.hpp"

namespace floorcast::app {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::Not;

// sysfs/class/tty/TTY/device -> the adapter's interface (usb-serial: .../1-2:1.0/ttyUSB0), whose
// parent is the USB device with idVendor, idProduct and (if given) serial.
void fake_usb_tty(const fs::path& sysfs, const std::string& tty, const UsbIdentity& id,
                  const std::string& bus_port) {
  const fs::path usb = sysfs / "devices/pci0000:00/0000:00:14.0/usb1" / bus_port;
  const fs::path iface = usb / (bus_port + ":1.0") / tty;
  fs::create_directories(iface / "tty" / tty);
  testing::write_text(usb / "idVendor", id.vendor + "\n");
  testing::write_text(usb / "idProduct", id.product + "\n");
  if (!id.serial.empty()) testing::write_text(usb / "serial", id.serial + "\n");
  fs::create_directories(sysfs / "class/tty" / tty);
  fs::create_directory_symlink(iface, sysfs / "class/tty" / tty / "device");
}

TEST(UdevRules, ReadsTheAdapterBehindATty) {
  testing::TempDir dir;
  const fs::path sysfs = dir / "sys";
  fake_usb_tty(sysfs, "ttyUSB0", {"0403", "6015", "DN026ABC"}, "1-2");
  fake_usb_tty(sysfs, "ttyUSB1", {"10c4", "ea60", ""}, "1-3");
  testing::write_text(dir / "ttyUSB0", "");
  testing::write_text(dir / "ttyUSB1", "");
  fs::create_symlink(dir / "ttyUSB0", dir / "roomba");  // as udev's /dev/roomba

  const UsbIdentity a = usb_identity(dir / "roomba", sysfs);
  EXPECT_EQ(a.vendor, "0403");
  EXPECT_EQ(a.product, "6015");
  EXPECT_EQ(a.serial, "DN026ABC");
  const UsbIdentity b = usb_identity(dir / "ttyUSB1", sysfs);
  EXPECT_EQ(b.vendor, "10c4");
  EXPECT_EQ(b.serial, "");
  testing::write_text(dir / "ttyS0", "");
  EXPECT_TRUE(usb_identity(dir / "ttyS0", sysfs).empty());    // not in sysfs: not USB
  EXPECT_TRUE(usb_identity(dir / "missing", sysfs).empty());  // no such port
}

TEST(UdevRules, ARuleLineNamesTheDeviceAndItsGroup) {
  EXPECT_EQ(udev_rule({"0403", "6015", "DN026ABC"}, "roomba"),
            "SUBSYSTEM==\"tty\", ATTRS{idVendor}==\"0403\", ATTRS{idProduct}==\"6015\", "
            "ATTRS{serial}==\"DN026ABC\", SYMLINK+=\"roomba\", GROUP=\"dialout\", "
            "MODE=\"0660\", ENV{ID_MM_DEVICE_IGNORE}=\"1\"");
}

TEST(UdevRules, TheAdviceSaysWhatThePackageAlreadyNames) {
  const std::vector<FoundDevice> packaged{{"/dev/ttyUSB0", "roomba", {"0403", "6015", "A1"}},
                                          {"/dev/ttyUSB1", "rplidar", {"10c4", "ea60", "B2"}}};
  const std::string a = udev_advice(packaged);
  EXPECT_THAT(a, HasSubstr("/dev/ttyUSB0: /dev/roomba by the package's rule for usb 0403:6015"));
  EXPECT_THAT(a, HasSubstr("/dev/ttyUSB1: /dev/rplidar by the package's rule"));
  EXPECT_THAT(a, HasSubstr("To pin them to these adapters' serial numbers instead"));
  EXPECT_THAT(a, HasSubstr(udev_rule({"0403", "6015", "A1"}, "roomba")));

  // An older FT232R Roomba cable has no packaged rule.
  const std::vector<FoundDevice> other{{"/dev/ttyUSB0", "roomba", {"0403", "6001", "X"}}};
  const std::string b = udev_advice(other);
  EXPECT_THAT(b, HasSubstr("usb 0403:6001 has no packaged rule; it is the roomba"));
  EXPECT_THAT(b, HasSubstr("Write these lines to /etc/udev/rules.d/60-floorcast.rules"));
  EXPECT_THAT(b, Not(HasSubstr("To pin them")));

  // A Roomba behind a CP2102 would get /dev/rplidar from the packaged rule.
  const std::vector<FoundDevice> swapped{{"/dev/ttyUSB0", "roomba", {"10c4", "ea60", ""}}};
  EXPECT_THAT(udev_advice(swapped),
              HasSubstr("is named /dev/rplidar by the package's rule, but it is the roomba"));
  EXPECT_EQ(udev_advice({}), "");
}

TEST(UdevRules, ThePackagedFileHoldsExactlyThePackagedRules) {
  std::ifstream in(FLOORCAST_UDEV_RULES);
  ASSERT_TRUE(in) << FLOORCAST_UDEV_RULES;
  std::vector<std::string> rules;
  for (std::string line; std::getline(in, line);)
    if (!line.empty() && line[0] != '#') rules.push_back(line);
  std::vector<std::string> expected;
  for (const auto& r : kPackagedRules)
    expected.push_back(udev_rule({r.vendor, r.product, ""}, r.name));
  EXPECT_EQ(rules, expected);
}

}  // namespace
}  // namespace floorcast::app
