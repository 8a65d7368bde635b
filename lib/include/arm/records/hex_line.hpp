// A line of hex text read as bytes: "ff ff 01 04 02 24 02 d2", "0xFF,0xFF", "FFFF01" (runs of
// pairs), '#' comments. The one hex reader of arm-send's --input hex and the hex capture format.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

namespace arm::records {

//! The value of one hex digit, or -1.
constexpr int hex_digit(char c) {
    return c >= '0' && c <= '9' ? c - '0'
           : c >= 'a' && c <= 'f' ? c - 'a' + 10
           : c >= 'A' && c <= 'F' ? c - 'A' + 10
                                  : -1;
}

//! Appends bytes as hex pairs separated by spaces ("FF FF 01"; lower case: "ff ff 01") to any
//! buffer with push_back: the one hex writer of the printers and the tools.
template <class Buffer>
void append_hex_bytes(Buffer& out, std::span<const uint8_t> bytes, bool upper = true) {
    const char* digits = upper ? "0123456789ABCDEF" : "0123456789abcdef";
    for (size_t i = 0; i < bytes.size(); ++i) {
        if (i) out.push_back(' ');
        out.push_back(digits[bytes[i] >> 4]);
        out.push_back(digits[bytes[i] & 15]);
    }
}

//! A token that is not whole hex bytes.
struct HexError {
    std::string_view token;   //!< as written
    std::string_view digits;  //!< without its 0x prefix
};

//! Appends the bytes of every token of `line` to `out`, or stops at the first token that is not
//! an even number of hex digits (after an optional 0x) and returns it; `out` then holds the
//! bytes of the tokens before it.
std::optional<HexError> append_hex_line(std::string_view line, std::vector<uint8_t>& out);

}  // namespace arm::records

#include <deque>
#include <string>

namespace arm::records {

//! Hex text arriving in pieces of any size (a pipe read as it comes), one line at a time: the
//! bytes of each complete line; a bad token stops it with "line N: 'TOK' is not hex bytes".
//! A line may end in a `t=MS` field (time_field.hpp): its time is kept with the stream offset
//! of the line's first byte, for the packet that starts there (time_at).
class HexTextReader {
public:
    //! Appends the bytes of every line `text` completes; false with `error` set at a bad token.
    bool feed(std::string_view text, std::vector<uint8_t>& out, std::string& error);
    //! At the end of the text: the bytes of a last line without a newline.
    bool finish(std::vector<uint8_t>& out, std::string& error);
    //! The time of the line whose bytes start at stream offset `offset` (the bytes of every line
    //! so far counted from 0), if that line had one. Offsets must be asked in increasing order:
    //! the times of lines before `offset` are dropped.
    std::optional<double> time_at(uint64_t offset);

private:
    bool line(std::string_view text, std::vector<uint8_t>& out, std::string& error);

    struct LineTime {
        uint64_t offset;  //!< stream offset of the line's first byte
        double t_ms;
    };
    std::string partial_;  //!< the line not yet ended
    long line_number_ = 0;
    uint64_t bytes_ = 0;   //!< bytes of every line so far
    std::deque<LineTime> times_;  //!< of the lines whose packets were not yet asked for
};

}  // namespace arm::records
