// What the parsers of motion-command records share (command.cpp, command_parse_multi.cpp): the
// integer and id syntax, and the record being parsed. Private to the protocol part.
#pragma once

#include <fmt/format.h>

#include <charconv>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "arm/protocol/command.hpp"
#include "arm/protocol/dxl.hpp"

namespace arm::motion::detail {

using Result = std::optional<std::string>;

//! A decimal or 0x-hex integer with an optional sign, the whole token.
inline bool parse_long(std::string_view t, long& v) {
    int base = 10;
    bool neg = false;
    if (!t.empty() && (t[0] == '-' || t[0] == '+')) {
        neg = t[0] == '-';
        t.remove_prefix(1);
    }
    if (t.size() > 2 && t[0] == '0' && (t[1] == 'x' || t[1] == 'X')) {
        base = 16;
        t.remove_prefix(2);
    }
    if (t.empty()) return false;
    auto [p, ec] = std::from_chars(t.data(), t.data() + t.size(), v, base);
    if (ec != std::errc() || p != t.data() + t.size()) return false;
    if (neg) v = -v;
    return true;
}

//! A device id: 0..253, or 254 (broadcast) when allowed. Each protocol narrows it when encoding
//! (Protocol 2.0 servos take 0..252).
inline Result parse_id(std::string_view t, int& id, bool allow_broadcast) {
    long v = 0;
    const long max_id = allow_broadcast ? dxl::kBroadcastId : dxl::kMaxId;
    if (!parse_long(t, v) || v < 0 || v > max_id)
        return fmt::format("'{}' is not a device id (expected 0..{})", t,
                           allow_broadcast ? "254 (254 = broadcast)" : "253");
    id = int(v);
    return std::nullopt;
}

//! One record being parsed: its words (options taken off), the angle unit and the result.
struct Parse {
    std::span<const std::string_view> a;  //!< a[0] is the command word
    bool rad = false;
    double to_rad = 1.0;  //!< record angle unit -> rad
    Command& out;
    RecordShape shape{};  //!< the joints (and gripper) of the model the record is for

    std::string count_error(std::string_view usage) const {
        return fmt::format("'{}' takes {} (got {} argument{})", a[0], usage, a.size() - 1,
                           a.size() == 2 ? "" : "s");
    }
};

// The multi-servo and upkeep commands (command_parse_multi.cpp).
Result parse_ping(const Parse& p);            //!< ping ID|all
Result parse_sync_read(const Parse& p);       //!< [fast-]sync-read REG ID ...
Result parse_bulk_read(const Parse& p);       //!< [fast-]bulk-read ID:REG[:LEN] ...
Result parse_bulk_write(const Parse& p);      //!< bulk-write ID:REG=VALUE ...
Result parse_one_id(const Parse& p);          //!< reboot ID, clear ID
Result parse_factory_reset(const Parse& p);   //!< factory-reset ID [all|except-id|except-id-and-baud]
Result parse_backup(const Parse& p);          //!< backup ID store|restore
//! The record text of those commands (to_record's part for them).
std::string multi_record(const Command& c);

}  // namespace arm::motion::detail
