// Whether a capture decoded as one protocol holds another's packets (Dynamixel 1.0, Dynamixel
// 2.0, the DC protocol). The DC protocol and
// Dynamixel 1.0 share the FF FF header, the checksum and the ID LEN CODE layout
// (docs/dc-protocol.md section 3), so Dynamixel traffic decoded with --model dc-arm (or DC
// traffic with the --model of a Dynamixel arm) decodes into confident nonsense with checksum=ok.
// The witness frames the same bytes with both protocols and sorts each frame by the protocols
// that read it as what it must be in its direction:
//
//   to the device      a request: a Dynamixel instruction, a DC joint request or a DC arm packet
//   from the device    a status packet of either protocol
//   unknown direction  any reading; a status that answers no request of the chosen protocol
//                      (none to its id since its last reply) is not the chosen protocol's
//
// A frame only other protocols read is foreign, one only the chosen reads is own, one both
// read says nothing (a DC READ is also a Dynamixel PING). When foreign frames outnumber own ones
// the capture is most likely of the other protocol that read the most of them. Protocol 2.0
// frames tell their direction by their instruction byte (0x55 = status), so the rule for
// statuses of unknown direction is 1.0's and DC's only.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "arm/protocol/framer.hpp"
#include "arm/protocol/packet_text.hpp"

namespace arm::stream {

class ProtocolWitness {
public:
    //! `chosen`: the protocol the capture is decoded as (dynamixel, dynamixel2 or dc).
    explicit ProtocolWitness(Protocols chosen);
    void feed(text::Direction d, std::span<const uint8_t> bytes);
    void finish();
    uint64_t frames() const { return frames_; }    //!< frames either protocol accepts
    uint64_t foreign() const { return foreign_; }  //!< frames only the other protocol reads
    uint64_t own() const { return own_; }          //!< frames only the chosen protocol reads
    //! The capture is most likely of the other protocol: some foreign frames, more than own ones.
    bool mismatch() const { return foreign_ > 0 && foreign_ > own_; }
    //! When mismatch(): "N of M packets on STREAM read as OTHER, not as CHOSEN (CHOSEN_BY); decode
    //! them with --protocol P", `chosen_by` naming the option that chose ("--model dc-arm"), OTHER
    //! the protocol that read the most foreign frames.
    std::optional<std::string> warning(std::string_view stream, std::string_view chosen_by) const;

private:
    void drain(text::Direction d, Framer& f);
    void classify(text::Direction d, const Event& ev);

    Protocols chosen_;
    //! Every protocol; unknown, to_device, from_device (Direction's order).
    std::array<Framer, 3> framers_{Framer(Protocols::all), Framer(Protocols::all), Framer(Protocols::all)};
    std::array<bool, 256> asked_{};  //!< unknown direction: a chosen-protocol request to this id awaits its reply
    uint64_t frames_ = 0, foreign_ = 0, own_ = 0;
    std::array<uint64_t, 3> foreign_by_{};  //!< foreign frames by protocol: 1.0, DC, 2.0
};

}  // namespace arm::stream
