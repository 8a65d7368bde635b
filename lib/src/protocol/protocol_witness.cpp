#include "arm/protocol/protocol_witness.hpp"

#include <fmt/format.h>

namespace arm::stream {

namespace {

constexpr uint8_t kDxlReadings = kDxlInstruction | kDxlStatus;
constexpr uint8_t kDcReadings = kDcRequest | kDcStatus | kDcArm;
constexpr uint8_t kDxl2Readings = kDxl2Instruction | kDxl2Status;
constexpr uint8_t kRequests = kDxlInstruction | kDcRequest | kDcArm | kDxl2Instruction;
constexpr uint8_t kStatuses = kDxlStatus | kDcStatus | kDxl2Status;

// The three protocols in foreign_by_'s order.
constexpr Protocols kEach[3] = {Protocols::dynamixel, Protocols::dc, Protocols::dynamixel2};

uint8_t readings_of(Protocols p) {
    return p == Protocols::dc ? kDcReadings : p == Protocols::dynamixel2 ? kDxl2Readings : kDxlReadings;
}

std::string_view name_of(Protocols p) {
    return p == Protocols::dc ? "the DC protocol" : p == Protocols::dynamixel2 ? "Dynamixel 2.0" : "Dynamixel 1.0";
}

std::string_view option_of(Protocols p) {
    return p == Protocols::dc ? "--protocol dc" : p == Protocols::dynamixel2 ? "--protocol dxl2" : "--protocol dxl1";
}

// The protocol a foreign frame is counted for: 2.0 when it reads so, else 1.0 when it reads so
// (a frame 1.0 and DC both read is more often 1.0), else DC.
size_t foreign_index(uint8_t other) {
    if (other & kDxl2Readings) return 2;
    if (other & kDxlReadings) return 0;
    return 1;
}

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
    const uint8_t other = fits & ~readings_of(chosen_);
    const bool dxl2 = (ev.readings & kDxl2Readings) != 0;
    const uint8_t id = ev.bytes[0] == 0xFF ? ev.bytes[2] : 0;  // arm packets (05 ...) name no one id
    if (d == text::Direction::unknown && ev.bytes[0] == 0xFF && !dxl2) {
        // Unknown direction: a chosen-protocol status is only one when it answers a request.
        const bool request = own & kRequests;
        if (!request && !asked_[id]) own = 0;
        asked_[id] = request;
    }
    if (other && !own) {
        ++foreign_;
        ++foreign_by_[foreign_index(other)];
    }
    if (own && !other) ++own_;
}

std::optional<std::string> ProtocolWitness::warning(std::string_view stream, std::string_view chosen_by) const {
    if (!mismatch()) return std::nullopt;
    size_t most = 0;
    for (size_t i = 1; i < foreign_by_.size(); ++i)
        if (foreign_by_[i] > foreign_by_[most]) most = i;
    const Protocols other = kEach[most];
    return fmt::format("warning: {} of {} packets on {} read as {}, not as {} ({}); decode them with {}",
                       foreign_, frames_, stream, name_of(other), name_of(chosen_), chosen_by,
                       option_of(other));
}

}  // namespace arm::stream
