#include "udev_rules.hpp"

#include <fstream>

namespace floorcast::app {
namespace {

namespace fs = std::filesystem;

std::string first_line(const fs::path& p) {
  std::ifstream in(p);
  std::string s;
  std::getline(in, s);
  return s;
}

const PackagedRule* packaged_rule(const UsbIdentity& id) {
  for (const auto& r : kPackagedRules)
    if (id.vendor == r.vendor && id.product == r.product) return &r;
  return nullptr;
}

}  // namespace

UsbIdentity usb_identity(const fs::path& port, const fs::path& sysfs) {
  std::error_code ec;
  const fs::path real = fs::canonical(port, ec);
  if (ec) return {};
  const fs::path dev = fs::canonical(sysfs / "class" / "tty" / real.filename() / "device", ec);
  if (ec) return {};
  const fs::path root = fs::canonical(sysfs, ec);
  for (fs::path p = dev; p.has_parent_path() && p != p.root_path() && p != root;
       p = p.parent_path())
    if (fs::exists(p / "idVendor", ec))
      return {first_line(p / "idVendor"), first_line(p / "idProduct"), first_line(p / "serial")};
  return {};
}

std::string udev_rule(const UsbIdentity& id, std::string_view name) {
  std::string rule = "SUBSYSTEM==\"tty\", ATTRS{idVendor}==\"" + id.vendor +
                     "\", ATTRS{idProduct}==\"" + id.product + "\"";
  if (!id.serial.empty()) rule += ", ATTRS{serial}==\"" + id.serial + "\"";
  return rule + ", SYMLINK+=\"" + std::string(name) +
         "\", GROUP=\"dialout\", MODE=\"0660\", ENV{ID_MM_DEVICE_IGNORE}=\"1\"";
}

std::string udev_advice(std::span<const FoundDevice> found) {
  std::string out, lines;
  bool any_uncovered = false, shared = false;
  for (const auto& d : found) {
    if (d.id.empty()) continue;
    const PackagedRule* r = packaged_rule(d.id);
    if (r && d.name == r->name) {
      out += d.port + ": /dev/" + d.name + " by the package's rule for usb " + d.id.vendor + ":" +
             d.id.product + " (" + kPackagedRulesFile + ")\n";
    } else {
      any_uncovered = true;
      out +=
          d.port + ": usb " + d.id.vendor + ":" + d.id.product +
          (r ? " is named /dev/" + std::string(r->name) + " by the package's rule, but it is the "
             : " has no packaged rule; it is the ") +
          d.name + ": it needs the rule below\n";
    }
    for (const auto& e : found)
      if (&e != &d && e.id.vendor == d.id.vendor && e.id.product == d.id.product) shared = true;
    lines += udev_rule(d.id, d.name) + "\n";
  }
  if (lines.empty()) return out;
  out += any_uncovered || shared
             ? "\nWrite these lines to " + std::string(kLocalRulesFile) +
                   " (it replaces the packaged file of that name, so keep one line per device),"
                   " then `udevadm control --reload && udevadm trigger`:\n"
             : "\nTo pin them to these adapters' serial numbers instead (a second adapter of the "
               "same kind), write these lines to " +
                   std::string(kLocalRulesFile) +
                   " (it replaces the packaged file), then `udevadm control --reload && udevadm "
                   "trigger`:\n";
  return out + lines;
}

}  // namespace floorcast::app
