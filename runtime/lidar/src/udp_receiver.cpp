#include "floorcast/lidar/udp_receiver.hpp"

#include <algorithm>
#include <cstring>

#include "floorcast/core/error.hpp"
#include "floorcast/io/clock.hpp"

namespace floorcast::lidar {
namespace {

// Serial-number arithmetic (RFC 1982): a is newer than b when (a - b) mod 2^32 is in (0, 2^31).
bool newer(std::uint32_t a, std::uint32_t b) { return std::int32_t(a - b) > 0; }

}  // namespace

UdpScanReceiver::UdpScanReceiver(const io::Clock& clock, ReceiverOptions options)
    : clock_(clock),
      options_(options),
      socket_(options.bind),
      datagram_(kMaxDatagramSize + 1),
      ready_(options.max_beams) {
  if (options_.max_beams == 0 || options_.max_beams > kMaxScanBeams)
    core::fail("UDP scan receiver: max_beams ", options_.max_beams, " (expected 1..", kMaxScanBeams,
               ")");
  if (options_.max_age <= core::Duration::zero())
    core::fail("UDP scan receiver: max_age must be positive");
  for (auto& s : slots_) s.scan.reserve(options_.max_beams);
}

bool UdpScanReceiver::newer_than_delivered(std::uint32_t sequence) const {
  if (ready_sequence_ && !newer(sequence, *ready_sequence_)) return false;
  return !delivered_ || newer(sequence, *delivered_);
}

core::Duration UdpScanReceiver::offset() const {
  if (offset_now_ && offset_prev_) return std::min(*offset_now_, *offset_prev_);
  return offset_now_ ? *offset_now_ : *offset_prev_;
}

void UdpScanReceiver::new_session(std::uint32_t session) {
  session_ = session;
  delivered_.reset();
  ready_sequence_.reset();
  have_ready_ = false;
  offset_now_.reset();
  offset_prev_.reset();
  offset_count_ = 0;
  for (auto& s : slots_) s.used = false;
  ++stats_.sessions;
}

void UdpScanReceiver::accept_datagram(std::span<const std::uint8_t> bytes, io::UdpEndpoint from) {
  ++stats_.datagrams;
  const auto& allowed = options_.allowed_sender;
  if ((allowed.address != 0 && from.address != allowed.address) ||
      (allowed.port != 0 && from.port != allowed.port)) {
    ++stats_.foreign;
    return;
  }
  const ParsedPacket p = parse_scan_datagram(bytes);
  switch (p.status) {
    case PacketStatus::Ok:
      break;
    case PacketStatus::BadSize:
      ++stats_.bad_size;
      return;
    case PacketStatus::BadMagic:
      ++stats_.bad_magic;
      return;
    case PacketStatus::BadVersion:
      ++stats_.bad_version;
      return;
    case PacketStatus::BadCrc:
      ++stats_.bad_crc;
      return;
    case PacketStatus::BadLayout:
      ++stats_.bad_layout;
      return;
  }
  const ScanPacketHeader& h = p.header;
  if (h.beam_count > options_.max_beams) {
    ++stats_.too_many_beams;
    return;
  }
  if (!session_ || *session_ != h.session) new_session(h.session);
  if (!newer_than_delivered(h.sequence)) {
    ++stats_.old;
    return;
  }
  Slot* slot = nullptr;
  for (auto& s : slots_)
    if (s.used && s.sequence == h.sequence) slot = &s;
  if (slot && (slot->beam_count != h.beam_count || slot->device_time_ns != h.device_time_ns)) {
    ++stats_.bad_layout;  // the same revolution described twice differently: keep the first
    return;
  }
  if (!slot) {
    for (auto& s : slots_)
      if (!s.used) slot = &s;
    if (!slot) {  // all busy: give up the oldest incomplete revolution
      slot = &slots_[0];
      for (auto& s : slots_)
        if (newer(slot->sequence, s.sequence)) slot = &s;
      ++stats_.abandoned;
    }
    slot->used = true;
    slot->sequence = h.sequence;
    slot->device_time_ns = h.device_time_ns;
    slot->beam_count = h.beam_count;
    slot->fragment_count = h.fragment_count;
    slot->received = 0;
    slot->have.reset();
    slot->scan.bearing_rad.resize(h.beam_count);  // within the reserved capacity
    slot->scan.range_m.resize(h.beam_count);
    slot->scan.quality.resize(h.beam_count);
  }
  if (slot->have[h.fragment_index]) {
    ++stats_.duplicates;
    return;
  }
  ++stats_.accepted;
  slot->have[h.fragment_index] = true;
  ++slot->received;
  const std::size_t k = h.fragment_beams;
  for (std::size_t i = 0; i < k; ++i) {
    slot->scan.bearing_rad[h.first_beam + i] = load_f32(p.bearings.data() + 4 * i);
    slot->scan.range_m[h.first_beam + i] = load_f32(p.ranges.data() + 4 * i);
  }
  std::memcpy(slot->scan.quality.data() + h.first_beam, p.qualities.data(), k);
  if (slot->received == slot->fragment_count) complete(*slot);
}

void UdpScanReceiver::complete(Slot& slot) {
  slot.used = false;
  const core::TimePoint now = clock_.now();
  const core::Duration seen = now - core::TimePoint(core::Duration(slot.device_time_ns));
  offset_now_ = offset_now_ ? std::min(*offset_now_, seen) : seen;
  if (++offset_count_ == kOffsetWindow) {
    offset_prev_ = offset_now_;
    offset_now_.reset();
    offset_count_ = 0;
  }
  // Incomplete revolutions older than this one will never be handed out: give them up.
  for (auto& s : slots_)
    if (s.used && newer(slot.sequence, s.sequence)) {
      s.used = false;
      ++stats_.abandoned;
    }
  const core::TimePoint stamp = core::TimePoint(core::Duration(slot.device_time_ns)) + offset();
  if (now - stamp > options_.max_age) {
    ++stats_.stale;
    return;
  }
  if (have_ready_) ++stats_.old;  // a complete one superseded before anyone took it
  std::swap(ready_.bearing_rad, slot.scan.bearing_rad);
  std::swap(ready_.range_m, slot.scan.range_m);
  std::swap(ready_.quality, slot.scan.quality);
  ready_.stamp = stamp;
  ready_.sequence = slot.sequence;
  ready_sequence_ = slot.sequence;
  have_ready_ = true;
}

void UdpScanReceiver::drain() {
  while (const auto d = socket_.receive(datagram_, core::Duration::zero()))
    accept_datagram(std::span(datagram_).first(std::min(d->size, datagram_.size())), d->from);
}

bool UdpScanReceiver::next(core::TimePoint deadline, io::Scan& out) {
  for (;;) {
    drain();
    if (have_ready_ && clock_.now() - ready_.stamp > options_.max_age) {
      have_ready_ = false;
      ++stats_.stale;
    }
    if (have_ready_) {
      have_ready_ = false;
      std::swap(out.bearing_rad, ready_.bearing_rad);
      std::swap(out.range_m, ready_.range_m);
      std::swap(out.quality, ready_.quality);
      out.stamp = ready_.stamp;
      out.sequence = ready_.sequence;
      delivered_ = ready_.sequence;
      ready_sequence_.reset();
      ready_.clear();
      ready_.reserve(options_.max_beams);
      ++stats_.delivered;
      return true;
    }
    const core::Duration wait = io::real_wait(clock_, deadline);
    if (wait <= core::Duration::zero()) return false;
    const auto d = socket_.receive(datagram_, wait);
    if (!d) return false;
    accept_datagram(std::span(datagram_).first(std::min(d->size, datagram_.size())), d->from);
  }
}

}  // namespace floorcast::lidar
