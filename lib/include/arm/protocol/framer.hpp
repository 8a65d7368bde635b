// Streaming framer for captured or live serial traffic: Dynamixel 1.0, Dynamixel 2.0 and DC
// protocol packets mixed with garbage. Feed chunks of any size; pull frames and junk spans, each with its offset
// in the stream. The resynchronisation rule is docs/dc-protocol.md's: at each offset look for FF FF
// (or 05 when the DC protocol is enabled; FF FF FD 00 starts a Protocol 2.0 candidate, which no
// 1.0 or DC packet can: their LEN is never 0) and accept the candidate only when its length, field
// ranges and checksum all hold; otherwise skip one byte, which becomes junk.
//
// Memory is constant (one carry buffer of the largest packet plus a junk preview); a packet
// split across chunks is reassembled in the carry buffer. The framer never reads past the
// chunk it was given, and its output does not depend on how the stream was cut into chunks.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "arm/protocol/dc.hpp"
#include "arm/protocol/dxl.hpp"
#include "arm/protocol/dxl2.hpp"

namespace arm::stream {

//! Which protocols' packets are accepted (bits: Dynamixel 1.0, DC, Dynamixel 2.0). `both` is
//! the two FF FF protocols of one header (1.0 and DC), `all` every one.
enum class Protocols : uint8_t { dynamixel = 1, dc = 2, both = 3, dynamixel2 = 4, all = 7 };
//! Whether `p` includes every protocol of `bit`.
constexpr bool includes(Protocols p, Protocols bit) { return (uint8_t(p) & uint8_t(bit)) == uint8_t(bit); }

//! Readings of an accepted frame that hold (a bit set). FF FF frames may hold several: e.g. a
//! DC READ request `FF FF 03 02 01 F9` is also a Dynamixel PING, and any instruction whose code
//! has bit 7 clear also reads as a status packet; the direction decides (packet_text.hpp).
enum Reading : uint8_t {
    kDxlInstruction = 0x01,
    kDxlStatus = 0x02,
    kDcRequest = 0x04,  //!< joint WRITE or READ
    kDcStatus = 0x08,
    kDcArm = 0x10,      //!< 05 ... arm packet
    //! FF FF FD 00 with a good CRC-16, a LEN within 3..1017, an id (0..252, 254) and the body
    //! stuffed (no FF FF FD not followed by FD; a combined fast-read reply is never stuffed).
    kDxl2Instruction = 0x20,  //!< an instruction code of dxl2::Instruction
    kDxl2Status = 0x40,       //!< instruction 0x55 with its error byte
};

//! Why a candidate at a header byte was not accepted (the first one in a junk span is kept).
enum class Reject : uint8_t {
    none,
    bad_checksum,  //!< framing held, checksum did not
    bad_fields,    //!< framing and checksum held, but no protocol accepts the fields (or 2.0 stuffing)
    truncated,     //!< the stream ended inside the candidate
};
std::string_view to_string(Reject r);

inline constexpr size_t kJunkPreview = 16;  //!< junk bytes kept for display
inline constexpr size_t kMaxFrame = dxl2::kMaxPacketSize;  //!< the longest of the protocols' packets [bytes]

struct Event {
    enum class Type : uint8_t { frame, junk };
    Type type = Type::frame;
    uint64_t offset = 0;  //!< stream offset of the first byte
    uint64_t size = 0;    //!< bytes in the frame / junk span
    uint8_t readings = 0;  //!< frames: Reading bits
    //! Frames: the whole packet. Junk: the first min(size, kJunkPreview) bytes. Valid until the
    //! next call of next() or feed().
    std::span<const uint8_t> bytes;
    // Junk only: the first rejected candidate inside the span, if any.
    Reject reject = Reject::none;
    uint64_t reject_offset = 0;
    uint16_t reject_checksum = 0;  //!< bad_checksum: the checksum received (2.0: the CRC-16)
    uint16_t reject_expected = 0;  //!< bad_checksum: what the bytes add up to
};

//! Verdict on a candidate packet starting at bytes[0].
struct Candidate {
    enum class Verdict : uint8_t { accept, reject, need_more, not_a_header };
    Verdict verdict = Verdict::not_a_header;
    size_t size = 0;        //!< accept: packet size; reject with a known frame size: that size
    uint8_t readings = 0;   //!< accept
    Reject reason = Reject::none;  //!< reject
    uint16_t checksum = 0, expected = 0;  //!< 1.0 and DC: a byte; 2.0: the CRC-16
};
//! The rule applied at one offset; `at_end` turns need_more into a truncated reject.
Candidate evaluate(std::span<const uint8_t> bytes, Protocols protocols, bool at_end);

class Framer {
public:
    explicit Framer(Protocols protocols = Protocols::both);
    //! Gives the next chunk; it must stay valid until next() returns false. Call only after
    //! next() returned false (all events of the previous chunk taken).
    void feed(std::span<const uint8_t> chunk);
    //! Marks the end of the stream: the remaining bytes are resolved (as frames or junk).
    void finish();
    //! The next event, or false when more input (or finish()) is needed.
    bool next(Event& ev);
    //! Bytes given so far.
    uint64_t fed() const { return fed_; }
    Protocols protocols() const { return protocols_; }
    //! Candidates rejected so far for a bad checksum / out-of-range fields / truncation (every
    //! one, not only the first of each junk span).
    uint64_t rejected(Reject why) const { return rejected_[size_t(why)]; }

private:
    enum class Step : uint8_t { frame, need_more, drained };
    bool step(Event& ev);
    Step step_carried(Event& ev);
    bool step_chunk(Event& ev);
    bool emit_frame(Event& ev, const uint8_t* p, size_t size, uint8_t readings, uint64_t offset,
                    bool copy);
    void add_junk(const uint8_t* p, size_t n, uint64_t offset);
    void note_reject(const Candidate& c, uint64_t offset);
    bool take_junk(Event& ev);

    Protocols protocols_;
    std::array<bool, 256> header_byte_{};
    // Unresolved bytes carried over from earlier chunks (a candidate cut by a chunk boundary).
    std::array<uint8_t, kMaxFrame + 8> carry_{};
    size_t carry_len_ = 0;
    uint64_t carry_offset_ = 0;  //!< stream offset of carry_[0]
    // How many of the carried bytes (at its end) were copied from the current chunk: once only
    // those are left, the framer reads them in place again (chunk_[pos_ - carry_len_ ...]).
    // 0 after feed() and finish(): the previous chunk may no longer exist.
    size_t carry_from_chunk_ = 0;
    const uint8_t* chunk_ = nullptr;
    size_t chunk_len_ = 0, pos_ = 0;
    uint64_t chunk_offset_ = 0;  //!< stream offset of chunk_[0]
    uint64_t fed_ = 0;
    bool finished_ = false;
    // The junk run not yet reported.
    uint64_t junk_start_ = 0, junk_len_ = 0;
    std::array<uint8_t, kJunkPreview> junk_preview_{};
    Reject junk_reject_ = Reject::none;
    uint64_t junk_reject_offset_ = 0;
    uint16_t junk_reject_checksum_ = 0, junk_reject_expected_ = 0;
    std::array<uint64_t, 4> rejected_{};
    // A frame found after a junk run: reported right after the junk.
    bool pending_frame_ = false;
    Event pending_{};
    std::array<uint8_t, kMaxFrame + 8> frame_copy_{};
};

}  // namespace arm::stream
