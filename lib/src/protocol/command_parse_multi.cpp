// Parsing of the multi-servo and servo-upkeep records (Protocol 2.0's instruction set, e-manual
// docs/en/dxl/protocol2.md): sync-read, fast-sync-read, bulk-read, fast-bulk-read, bulk-write,
// reboot, factory-reset, clear, backup, and ping with `all`. Which protocol has which command is
// the encoder's business (command_dxl2.cpp, command_servo.cpp).
#include <fmt/format.h>

#include "protocol/command_parse.hpp"

namespace arm::motion::detail {

namespace {

// "ID:REG[:LEN]" into `e`; false when the token is not that.
bool split_bulk_read(std::string_view t, BulkEntry& e) {
    const size_t c1 = t.find(':');
    if (c1 == std::string_view::npos) return false;
    if (parse_id(t.substr(0, c1), e.id, false)) return false;
    std::string_view rest = t.substr(c1 + 1);
    const size_t c2 = rest.find(':');
    if (c2 != std::string_view::npos) {
        long l = 0;
        if (!parse_long(rest.substr(c2 + 1), l) || l < 1 || l > 0xFFFF) return false;
        e.length = int(l);
        rest = rest.substr(0, c2);
    }
    if (rest.empty()) return false;
    e.reg = std::string(rest);
    return true;
}

// "ID:REG=VALUE" into `e`.
bool split_bulk_write(std::string_view t, BulkEntry& e) {
    const size_t c = t.find(':'), eq = t.find('=');
    if (c == std::string_view::npos || eq == std::string_view::npos || eq < c + 2) return false;
    if (parse_id(t.substr(0, c), e.id, false)) return false;
    e.reg = std::string(t.substr(c + 1, eq - c - 1));
    return parse_long(t.substr(eq + 1), e.value);
}

}  // namespace

Result parse_ping(const Parse& p) {
    if (p.a.size() != 2) return p.count_error("ID or all");
    p.out.kind = Kind::ping;
    if (p.a[1] == "all") {
        p.out.all = true;
        p.out.id = dxl::kBroadcastId;
        return std::nullopt;
    }
    return parse_id(p.a[1], p.out.id, false);
}

Result parse_sync_read(const Parse& p) {
    if (p.a.size() < 3) return p.count_error("REG ID ...");
    p.out.kind = p.a[0] == "sync-read" ? Kind::sync_read : Kind::fast_sync_read;
    p.out.reg = std::string(p.a[1]);
    for (size_t i = 2; i < p.a.size(); ++i) {
        int id = 0;
        if (auto e = parse_id(p.a[i], id, false)) return e;
        p.out.ids.push_back(id);
    }
    return std::nullopt;
}

Result parse_bulk_read(const Parse& p) {
    if (p.a.size() < 2) return p.count_error("ID:REG[:LEN] ...");
    p.out.kind = p.a[0] == "bulk-read" ? Kind::bulk_read : Kind::fast_bulk_read;
    for (size_t i = 1; i < p.a.size(); ++i) {
        BulkEntry e;
        if (!split_bulk_read(p.a[i], e))
            return fmt::format("'{}' is not ID:REG[:LEN] (ID 0..253, REG a register name or "
                               "address, LEN 1..65535 bytes)",
                               p.a[i]);
        p.out.bulk.push_back(std::move(e));
    }
    return std::nullopt;
}

Result parse_bulk_write(const Parse& p) {
    if (p.a.size() < 2) return p.count_error("ID:REG=VALUE ...");
    p.out.kind = Kind::bulk_write;
    for (size_t i = 1; i < p.a.size(); ++i) {
        BulkEntry e;
        if (!split_bulk_write(p.a[i], e))
            return fmt::format("'{}' is not ID:REG=VALUE (ID 0..253, REG a register name or "
                               "address, VALUE an integer)",
                               p.a[i]);
        p.out.bulk.push_back(std::move(e));
    }
    return std::nullopt;
}

Result parse_one_id(const Parse& p) {
    if (p.a.size() != 2) return p.count_error("ID");
    p.out.kind = p.a[0] == "reboot" ? Kind::reboot : Kind::clear;
    return parse_id(p.a[1], p.out.id, true);
}

Result parse_factory_reset(const Parse& p) {
    if (p.a.size() != 2 && p.a.size() != 3)
        return p.count_error("ID [all|except-id|except-id-and-baud]");
    p.out.kind = Kind::factory_reset;
    if (auto e = parse_id(p.a[1], p.out.id, true)) return e;
    const std::string_view scope = p.a.size() == 3 ? p.a[2] : "all";
    if (scope == "all") p.out.scope = ResetScope::all;
    else if (scope == "except-id") p.out.scope = ResetScope::except_id;
    else if (scope == "except-id-and-baud") p.out.scope = ResetScope::except_id_and_baud;
    else
        return fmt::format("'{}' is not what a factory reset keeps (expected all, except-id or "
                           "except-id-and-baud)",
                           scope);
    return std::nullopt;
}

Result parse_backup(const Parse& p) {
    if (p.a.size() != 3) return p.count_error("ID store|restore");
    p.out.kind = Kind::backup;
    if (auto e = parse_id(p.a[1], p.out.id, false)) return e;
    if (p.a[2] != "store" && p.a[2] != "restore")
        return fmt::format("'{}' is not store or restore", p.a[2]);
    p.out.backup = p.a[2] == "store" ? BackupOp::store : BackupOp::restore;
    return std::nullopt;
}

std::string multi_record(const Command& c) {
    std::string s(to_string(c.kind));
    switch (c.kind) {
        case Kind::sync_read:
        case Kind::fast_sync_read:
            s += " " + c.reg;
            for (int id : c.ids) s += fmt::format(" {}", id);
            break;
        case Kind::bulk_read:
        case Kind::fast_bulk_read:
            for (const auto& e : c.bulk)
                s += e.length ? fmt::format(" {}:{}:{}", e.id, e.reg, e.length)
                              : fmt::format(" {}:{}", e.id, e.reg);
            break;
        case Kind::bulk_write:
            for (const auto& e : c.bulk) s += fmt::format(" {}:{}={}", e.id, e.reg, e.value);
            break;
        case Kind::factory_reset:
            s += fmt::format(" {} {}", c.id,
                             c.scope == ResetScope::all         ? "all"
                             : c.scope == ResetScope::except_id ? "except-id"
                                                                : "except-id-and-baud");
            break;
        case Kind::backup:
            s += fmt::format(" {} {}", c.id, c.backup == BackupOp::store ? "store" : "restore");
            break;
        default: s += fmt::format(" {}", c.id); break;  // reboot, clear
    }
    return s;
}

}  // namespace arm::motion::detail
