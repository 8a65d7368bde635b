// The frame both Protocol 1.0 and the DC joint protocol use: FF FF ID LEN <LEN - 2 bytes> CKS,
// CKS the inverted sum of ID .. last parameter (thesis Table 4.1; the DC protocol took the frame
// over, docs/dc-protocol.md). One check of it, which dxl::parse_frame and the DC decoder map to
// their own error names; the protocols differ only in the LEN range and in whether ID FF is
// refused (Dynamixel: no servo has it; the DC decoder leaves it to the ID rules).
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

#include "arm/protocol/checksum.hpp"

namespace arm::protocol {

inline constexpr uint8_t kFfHeader = 0xFF;

enum class FfFrame : uint8_t { ok, need_more, bad_header, bad_id, bad_length, bad_checksum };

struct FfFrameCheck {
    FfFrame status = FfFrame::bad_header;
    size_t size = 0;                //!< LEN + 4, set once LEN is read and in range
    uint8_t expected_checksum = 0;  //!< set once the whole packet is there
};

struct FfFrameRule {
    uint8_t min_length;  //!< smallest LEN (INSTR/ERR plus parameters)
    uint8_t max_length;
    bool refuse_id_ff;   //!< ID FF is a header byte, never an ID
};

//! Never reads past `b`: a prefix of a possible frame gives need_more.
constexpr FfFrameCheck check_ff_frame(std::span<const uint8_t> b, FfFrameRule rule) {
    FfFrameCheck c;
    const size_t n = b.size();
    if (n < 1 || b[0] != kFfHeader || (n >= 2 && b[1] != kFfHeader)) return c;
    c.status = FfFrame::need_more;
    if (rule.refuse_id_ff) {
        if (n < 3) return c;
        if (b[2] == kFfHeader) {
            c.status = FfFrame::bad_id;
            return c;
        }
    }
    if (n < 4) return c;
    const uint8_t len = b[3];
    if (len < rule.min_length || len > rule.max_length) {
        c.status = FfFrame::bad_length;
        return c;
    }
    c.size = size_t(len) + 4;
    if (n < c.size) return c;
    c.expected_checksum = inverted_sum(b.subspan(2, c.size - 3));
    c.status = c.expected_checksum == b[c.size - 1] ? FfFrame::ok : FfFrame::bad_checksum;
    return c;
}

}  // namespace arm::protocol
