#include "arm/protocol/protocol_witness.hpp"

#include <fmt/format.h>

namespace arm::stream {

namespace {

constexpr uint8_t kDxlReadings = kDxlInstruction | kDxlStatus;
constexpr uint8_t kDcReadings = kDcRequest | kDcStatus | kDcArm;
constexpr uint8_t kRequests = kDxlInstruction | kDcRequest | kDcArm;
constexpr uint8_t kStatuses = kDxlStatus | kDcStatus;

uint8_t readings_of(Protocols p) { return p == Protocols::dc ? kDcReadings : kDxlReadings; }

std::string_view name_of(Protocols p) { return p == Protocols::dc ? "the DC protocol" : "Dynamixel 1.0"; }

std::string_view option_of(Protocols p) { return p == Protocols::dc ? "--protocol dc" : "--protocol dxl"; }

Protocols other_than(Protocols p) { return p == Protocols::dc ? Protocols::dynamixel : Protocols::dc; }

// The readings a frame may have in its direction (header comment of protocol_witness.hpp).
uint8_t readings_in(text::Direction d) {
    return d == text::Direction::to_device     ? kRequests
           : d == text::Direction::from_device ? kStatuses
                                               : uint8_t(kRequests | kStatuses);
}

}  // namespace

ProtocolWitness::ProtocolWitness(Protocols chosen) : chosen_(chosen) {}

void ProtocolWitness::feed(text::Direction d, std::span<const uint8_t> bytes) {
    Framer& f = framers_[size_t(d)];
    f.feed(bytes);
    drain(d, f);
}

void ProtocolWitness::finish() {
    for (size_t i = 0; i < framers_.size(); ++i) {
        framers_[i].finish();
        drain(text::Direction(i), framers_[i]);
    }
}

void ProtocolWitness::drain(text::Direction d, Framer& f) {
    Event ev;
    while (f.next(ev))
        if (ev.type == Event::Type::frame) classify(d, ev);
}

void ProtocolWitness::classify(text::Direction d, const Event& ev) {
    ++frames_;
    const uint8_t fits = ev.readings & readings_in(d);
    uint8_t own = fits & readings_of(chosen_);
    const uint8_t other = fits & readings_of(other_than(chosen_));
    const uint8_t id = ev.bytes[0] == 0xFF ? ev.bytes[2] : 0;  // arm packets (05 ...) name no one id
    if (d == text::Direction::unknown && ev.bytes[0] == 0xFF) {
        // Unknown direction: a chosen-protocol status is only one when it answers a request.
        const bool request = own & kRequests;
        if (!request && !asked_[id]) own = 0;
        asked_[id] = request;
    }
    if (other && !own) ++foreign_;
    if (own && !other) ++own_;
}

std::optional<std::string> ProtocolWitness::warning(std::string_view stream, std::string_view chosen_by) const {
    if (!mismatch()) return std::nullopt;
    const Protocols other = other_than(chosen_);
    return fmt::format("warning: {} of {} packets on {} read as {}, not as {} ({}); decode them with {}",
                       foreign_, frames_, stream, name_of(other), name_of(chosen_), chosen_by,
                       option_of(other));
}

}  // namespace arm::stream
