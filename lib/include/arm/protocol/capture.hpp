// Input formats of captured serial traffic and the streaming decoder behind arm-packet-decode:
//
//   binary        the raw bytes
//   hex           hex text: any whitespace or commas, optional 0x, '#' comments; "FFFF03" runs ok;
//                 a line may end in t=MS (a timed packet line, time_field.hpp), printed before
//                 the packet that starts the line as a socat timestamp is
//   socat         `socat -x [-v]` dumps: "> 2026/12/13 08:58:07.000125038  length=13 from=0 to=12"
//                 headers, then hex lines (" ff ff 01 ..." with the -v ASCII column after column
//                 49) and "--" separators; `socat -v` alone prints text in which every
//                 non-printable byte is '.', so such dumps are decoded with a warning
//   interceptty   one byte a line: "< 0x54 (T)" (program to device), "> \t0x4b (K)" (device to
//                 program), with -T a "[SSSSSSSS:UUUUUU]" timestamp before it; with -e EOL a line
//                 of bytes "< 54(T):0d([CR]):0a([LF])"; or interceptty-nicedump's "<  54 0d 0a
//                 | T" (capture.cpp, "interceptty", says where each form comes from)
//
// Directions: socat's '>' (left address to right) and interceptty's '<' (program to device) are
// taken as host-to-device; `swap_direction` flips both for captures wired the other way round.
#pragma once

#include <fmt/format.h>

#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "arm/protocol/framer.hpp"
#include "arm/protocol/packet_text.hpp"
#include "arm/protocol/protocol_witness.hpp"

namespace arm::capture {

enum class Format : uint8_t { binary, hex, socat, interceptty, auto_detect };
std::string_view to_string(Format f);
std::optional<Format> format_from_string(std::string_view s);  //!< bin|binary|hex|socat|interceptty|auto

//! Guesses the format from the first bytes of a capture: socat headers, interceptty lines (even
//! with bytes above 127 shown as themselves), hex text, else binary.
Format detect(std::span<const uint8_t> head);

//! What one line of a text capture holds.
struct Line {
    enum class Type : uint8_t { data, header, skip, error };
    Type type = Type::skip;
    text::Direction direction = text::Direction::unknown;  //!< data / header
    std::string_view timestamp;  //!< header: as written (a view into the line)
    std::vector<uint8_t> bytes;  //!< data
    std::string error;           //!< error: what is wrong (what was expected)
    bool lossy = false;          //!< socat -v text: some bytes could not be recovered
    std::optional<double> t_ms;  //!< hex: the line's t=MS [ms]
};

//! Line parsers (pure; `out` is reused between calls to avoid allocation).
void parse_hex_line(std::string_view line, Line& out);
void parse_socat_line(std::string_view line, Line& out);
void parse_interceptty_line(std::string_view line, Line& out);

//! The streaming decoder: bytes of a capture in (any chunking), one line per packet or junk span
//! out. Constant memory: one framer per direction, a line buffer capped at kMaxLine, and a small
//! ring that maps stream offsets to the timestamps of socat blocks.
class Decoder {
public:
    static constexpr size_t kMaxLine = 1 << 16;
    //! Called for a bad input line: line number (1-based) and message.
    using ErrorSink = std::function<void(long line, const std::string& message)>;

    Decoder(Format format, stream::Protocols protocols, text::Options options,
            bool swap_direction = false, ErrorSink on_error = {});
    void feed(std::span<const uint8_t> data, fmt::memory_buffer& out);
    void finish(fmt::memory_buffer& out);
    //! --input auto: decides the format now from what is held (at least one whole line) instead
    //! of waiting for 4 KiB, for a person typing or pasting at a terminal.
    void detect_now(fmt::memory_buffer& out);
    //! After finish(), when the protocols were narrowed to one and the capture looks like the
    //! other's (ProtocolWitness): the warning, naming `stream` and `chosen_by` ("--model dc-arm").
    std::optional<std::string> protocol_warning(std::string_view stream, std::string_view chosen_by) const;
    //! The --stats summary.
    void stats(fmt::memory_buffer& out) const;
    Format format() const { return format_; }  //!< after auto-detection: the detected one
    stream::Protocols protocols() const { return protocols_; }
    long bad_lines() const { return bad_lines_; }

private:
    struct Side {
        explicit Side(stream::Protocols p) : framer(p) {}
        stream::Framer framer;
        // (stream offset where a block starts, index into stamps_) for timestamp lookup; for hex,
        // a block is a timed line.
        std::array<uint64_t, 256> block_offset{};
        std::array<uint16_t, 256> block_stamp{};
        size_t blocks = 0;
    };
    void feed_text(std::span<const uint8_t> data, fmt::memory_buffer& out);
    void line(std::string_view l, fmt::memory_buffer& out);
    void bytes(text::Direction d, std::span<const uint8_t> b, fmt::memory_buffer& out);
    void drain(Side& s, text::Direction d, fmt::memory_buffer& out);
    void decide_format(fmt::memory_buffer& out);
    std::string_view stamp_at(const Side& s, uint64_t offset) const;
    void note_line_time(Side& s, double t_ms);
    std::string_view line_time_at(const Side& s, uint64_t offset) const;
    Side& side(text::Direction d);

    Format format_;
    stream::Protocols protocols_;
    bool swap_;
    ErrorSink on_error_;
    text::Printer printer_;
    Side to_device_, from_device_, unknown_;
    std::optional<stream::ProtocolWitness> witness_;  //!< when protocols_ is one protocol
    std::vector<uint8_t> head_;  //!< auto: bytes held until the format is known
    std::string partial_;        //!< text: the unfinished last line
    bool skipping_long_line_ = false;
    long line_no_ = 0, bad_lines_ = 0;
    Line parsed_;
    // Timestamps of recent socat blocks (a ring of 256 strings).
    std::array<std::string, 256> stamps_;
    uint16_t next_stamp_ = 0;
    std::string_view current_stamp_;
    text::Direction current_dir_ = text::Direction::unknown;
    bool warned_lossy_ = false;
};

}  // namespace arm::capture
