// Packets as one line of text (or one JSON object): what arm-packet-decode prints, and what
// arm-send prints for replies ("decoded as arm-packet-decode would"). The printer keeps the
// conversation state that tells replies from requests when the capture has no direction
// (docs/dc-protocol.md section 8), annotates status packets with the registers the preceding
// READ asked for, and counts what it saw for --stats.
#pragma once

#include <fmt/format.h>

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>

#include "arm/model/model.hpp"
#include "arm/protocol/dxl2_text.hpp"
#include "arm/protocol/framer.hpp"
#include "arm/registry/servo_model.hpp"

namespace arm::text {

//! Which way a packet travelled: host to device (requests) or device to host (status / replies).
enum class Direction : uint8_t { unknown, to_device, from_device };

struct Options {
    bool json = false;
    bool rad = false;       //!< joint angles in radians
    int precision = 3;      //!< decimals of joint angles (docs/cli.md default)
    const Model* model = nullptr;  //!< ids as joints, positions as joint angles
    //! Protocol 2.0: the registry servo whose table names registers and units; nullptr = the
    //! servo a PING reply named for the id, else addresses and bytes. (1.0 packets are named
    //! from the RX-64's table, control_table.hpp.)
    const registry::ServoModel* servo = nullptr;
    //! Common packets' text lines through a faster writer (same characters); false = always the
    //! general path (the tests compare the two).
    bool fast = true;
};

//! Where a packet was seen: its stream offset, the capture's direction and timestamp if any.
struct Origin {
    uint64_t offset = 0;
    Direction direction = Direction::unknown;
    std::string_view timestamp;  //!< as the capture wrote it, "" when none
};

class Printer {
public:
    explicit Printer(Options opt);

    //! Appends the line (with '\n') for one framer event.
    void event(const stream::Event& ev, const Origin& origin, fmt::memory_buffer& out);

    //! Appends the --stats summary (text lines or one JSON object). Adds the framer's counts of
    //! rejected candidates when given.
    void stats(fmt::memory_buffer& out, uint64_t bad_checksums, uint64_t bad_fields,
               uint64_t truncated) const;

    uint64_t packets() const { return packets_; }
    uint64_t junk_bytes() const { return junk_bytes_; }

private:
    enum class Kind : uint8_t { dxl_instruction, dxl_status, dc_request, dc_status, dc_arm };
    Kind classify(const stream::Event& ev, Direction known);
    void remember_request(Kind kind, std::span<const uint8_t> b);
    void converse(Kind kind, bool is_request, std::span<const uint8_t> b);
    void count(Kind kind, std::span<const uint8_t> b);
    bool fast_text(const stream::Event& ev, Kind kind, const Origin& o, Direction d,
                   fmt::memory_buffer& out);
    void frame(const stream::Event& ev, const Origin& o, fmt::memory_buffer& out);
    void dxl2_frame(const stream::Event& ev, const Origin& o, fmt::memory_buffer& out);
    // The general path's text (or JSON) of each kind of packet, after the prefix.
    void dxl_instruction_text(std::span<const uint8_t> b, fmt::memory_buffer& out);
    void dxl_read_text(const dxl::PacketView& p, fmt::memory_buffer& out) const;
    void dxl_sync_write_text(const dxl::PacketView& p, fmt::memory_buffer& out) const;
    void dxl_bulk_read_text(const dxl::PacketView& p, fmt::memory_buffer& out) const;
    void status_head(int id, uint8_t error, bool dc, fmt::memory_buffer& out) const;
    void dxl_status_text(std::span<const uint8_t> b, fmt::memory_buffer& out);
    void dc_request_text(std::span<const uint8_t> b, fmt::memory_buffer& out);
    void dc_status_text(std::span<const uint8_t> b, fmt::memory_buffer& out);
    void dc_arm_text(std::span<const uint8_t> b, fmt::memory_buffer& out);
    void junk(const stream::Event& ev, const Origin& o, fmt::memory_buffer& out);
    void prefix(const Origin& o, Direction d, fmt::memory_buffer& out) const;
    void angle(double rad, fmt::memory_buffer& out) const;
    void device(int id, bool dc, fmt::memory_buffer& out) const;
    void dxl_fields(uint8_t address, std::span<const uint8_t> data, int id,
                    fmt::memory_buffer& out) const;
    void targets(std::span<const uint8_t> b, fmt::memory_buffer& out) const;

    Options opt_;
    bool prefer_dc_;
    Dxl2Text dxl2_;  //!< Protocol 2.0 packets and their conversation
    // Replies the conversation waits for, in order (a BULK_READ or arm packet names several).
    std::array<uint8_t, 256> expected_{};
    size_t expected_head_ = 0, expected_len_ = 0;
    bool expected_dc_ = false;
    // The last Dynamixel READ (to name the registers of its reply).
    int read_id_ = -1;
    uint8_t read_address_ = 0, read_length_ = 0;
    // Statistics.
    uint64_t packets_ = 0, junk_spans_ = 0, junk_bytes_ = 0;
    std::array<uint64_t, 16> kind_counts_{};  //!< by kind_index()
    std::array<uint64_t, 8> dxl_error_bits_{}, dc_error_bits_{};
};

//! One packet as a line without the trailing newline: for a caller that holds one whole packet
//! (arm-send's replies). Bytes that are not one valid packet are described as junk.
std::string describe_packet(std::span<const uint8_t> packet, Direction direction,
                            const Options& opt, stream::Protocols protocols = stream::Protocols::both);

}  // namespace arm::text
