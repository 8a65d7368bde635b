// Protocol 2.0 packets as the fields of one line of text or one JSON object (what text::Printer
// writes between its prefix and the checksum verdict), with the conversation that gives replies
// their meaning: the request before a status says which registers it holds (READ, SYNC_READ,
// BULK_READ) and, for the combined reply of FAST_SYNC_READ / FAST_BULK_READ, how long each
// servo's slot is. Registers and units come from the registry servo named (--servo), else from
// the servo a PING reply named for that id, else the bytes are shown with their address.
#pragma once

#include <fmt/format.h>

#include <array>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "arm/protocol/dxl2.hpp"
#include "arm/registry/register_index.hpp"
#include "arm/registry/servo_model.hpp"

namespace arm::text {

class Dxl2Text {
public:
    Dxl2Text(bool json, const registry::ServoModel* servo);
    //! An instruction packet (whole, as framed): its fields; remembers what it asks for.
    void instruction(std::span<const uint8_t> packet, fmt::memory_buffer& out);
    //! A status packet: id, error text with the alert bit, and its data as registers.
    void status(std::span<const uint8_t> packet, fmt::memory_buffer& out);

private:
    //! One servo's part of the last read: its id and what it was asked for.
    struct Asked {
        uint8_t id = 0;
        uint16_t address = 0;
        uint16_t length = 0;
    };
    //! The registers of the servo at `id`: --servo's, else the model its PING reply named.
    const registry::RegisterIndex* registers_of(uint8_t id) const;
    //! The index of `model`, built the first time it is asked for.
    const registry::RegisterIndex* index_of(const registry::ServoModel* model);
    void remember(uint8_t instruction, uint8_t id, std::span<const uint8_t> params);
    //! `first_space`: a space before the first field (not after "ID:" in a multi-servo entry).
    void data_fields(uint8_t id, uint16_t address, std::span<const uint8_t> data,
                     fmt::memory_buffer& out, bool first_space = true) const;
    void register_field(uint8_t id, uint16_t address, uint16_t length, fmt::memory_buffer& out) const;
    void multi_text(uint8_t instruction, std::span<const uint8_t> params, fmt::memory_buffer& out) const;
    void fast_reply(std::span<const uint8_t> packet, fmt::memory_buffer& out);
    void error_fields(uint8_t error, fmt::memory_buffer& out) const;
    const Asked* asked_of(uint8_t id) const;

    bool json_;
    //! Each model's index, once: shared, so that a copied printer's pointers stay valid.
    std::vector<std::shared_ptr<const registry::RegisterIndex>> indexes_;
    const registry::RegisterIndex* servo_ = nullptr;  //!< --servo's
    //! The model a PING reply named, by id (nullptr: none or unknown).
    std::array<const registry::RegisterIndex*, 256> pinged_{};
    //! Room for the parameters of a packet that holds stuffing (dxl2::view_packet).
    std::array<uint8_t, dxl2::kMaxPacketSize> scratch_{};
    //! A combined reply's slots (a member: 6 KB set up once, not per reply).
    std::array<dxl2::ReplyView, 256> slots_{};
    std::array<Asked, 256> asked_{};
    size_t asked_count_ = 0;
    bool fast_ = false;  //!< the last read was a FAST one: one combined reply
    bool ping_ = false;  //!< the last request was a PING: replies carry model number and firmware
};

}  // namespace arm::text
