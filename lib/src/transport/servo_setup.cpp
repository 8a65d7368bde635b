// Setting up one servo (servo_setup.hpp).
#include "arm/transport/servo_setup.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "arm/protocol/dxl.hpp"
#include "arm/protocol/dxl2.hpp"
#include "arm/protocol/reply_errors.hpp"
#include "arm/registry/registry.hpp"
#include "arm/transport/scan.hpp"

namespace arm::setup {
namespace {

using Bytes = std::vector<std::uint8_t>;

// Every 1.0 control table starts with Model Number (address 0, 2 bytes) and Firmware Version
// (address 2): e-manual, the 1.0 pages' tables (data/servos/AX-12A.toml ... MX-106.toml).
constexpr std::uint8_t kHead1Length = 3;
// How many table bytes one READ asks for: well within a packet of either protocol (a 1.0 READ's
// LEN is one byte; a 2.0 status holds at most 1024 - 11 bytes of data).
constexpr std::uint16_t kTableChunk1 = 128, kTableChunk2 = 512;
// A status without data [bytes]: 1.0 FF FF ID LEN ERR CHK; 2.0 FF FF FD 00 ID LEN(2) 55 ERR CRC(2).
constexpr size_t kPlainStatus1 = 6, kPlainStatus2 = 11;

Protocol protocol_of(int p) { return p == 2 ? Protocol::dynamixel2 : Protocol::dynamixel1; }


const registry::ServoModel* model_by_number(int number, int protocol) {
    for (const registry::ServoModel& m : registry::servo_models())
        if (m.model_number == number && m.protocol == protocol) return &m;
    return nullptr;
}

Outcome io_failure(const TransactionResult& r) { return {Status::io_error, r.message}; }

bool port_failed(const TransactionResult& r) {
    return r.status == TransactionStatus::gone || r.status == TransactionStatus::io_error;
}

// 1.0: the model number and firmware version, read after the PING.
Outcome read_head1(BusMaster& m, Servo& s) {
    const TransactionResult r = m.send(dxl::read(static_cast<std::uint8_t>(s.id), 0, kHead1Length));
    if (port_failed(r)) return io_failure(r);
    if (r.status != TransactionStatus::ok || r.replies.empty() || r.replies[0].data.size() != kHead1Length)
        return {Status::no_reply, fmt::format("id {} answers PING but not a READ of its model number (status "
                                              "return level 0?): {}", s.id, r.message)};
    const Bytes& d = r.replies[0].data;
    s.model_number = d[0] | (d[1] << 8);
    s.firmware = d[2];
    return {};
}

Bytes read_packet(const Servo& s, std::uint16_t address, std::uint16_t length) {
    const auto id = static_cast<std::uint8_t>(s.id);
    return s.protocol == 2 ? dxl2::read(id, address, length)
                           : dxl::read(id, static_cast<std::uint8_t>(address), static_cast<std::uint8_t>(length));
}

Bytes write_packet(const Servo& s, std::uint16_t address, const Bytes& data) {
    const auto id = static_cast<std::uint8_t>(s.id);
    return s.protocol == 2 ? dxl2::write(id, address, data) : dxl::write(id, static_cast<std::uint8_t>(address), data);
}

Bytes ping_packet(int protocol, int id) {
    return protocol == 2 ? dxl2::ping(static_cast<std::uint8_t>(id)) : dxl::ping(static_cast<std::uint8_t>(id));
}

}  // namespace

BusMasterOptions master_options(int protocol, int baud, const LinkOptions& o, const registry::ServoModel* model) {
    BusMasterOptions m;
    m.protocol = protocol_of(protocol);
    m.timing.baud = baud;
    // The servo's own delay is not known before it has been read: every reply gets the longest.
    m.timing.return_delay_us = registry::longest_return_delay_us();
    m.timing.latency_ms = o.latency_ms;
    m.retries = o.retries;
    m.echo = o.echo;
    m.servo_model = model;
    return m;
}

Outcome identify(Transport& transport, int baud, int id, int protocol, const LinkOptions& options, Servo& out) {
    const std::vector<int> tried = protocol ? std::vector<int>{protocol} : std::vector<int>{2, 1};
    for (int p : tried) {
        // 253 is a 1.0 id only (2.0 ids end at 252; 253 is no id there).
        if (p == 2 && id > dxl2::kMaxId) continue;
        BusMaster m(transport, master_options(p, baud, options, nullptr));
        const TransactionResult r = m.send(ping_packet(p, id));
        if (port_failed(r)) return io_failure(r);
        if (r.status != TransactionStatus::ok || r.replies.empty()) continue;
        out = Servo{id, p, baud, 0, -1, nullptr};
        if (p == 2) {
            const Bytes& d = r.replies[0].data;  // model number (2 bytes), firmware version
            // A status with an error number may come without the data (e-manual, Status Packet).
            if (d.size() != dxl2::kPingStatusSize - kPlainStatus2)
                return {Status::device_error,
                        fmt::format("id {} answers PING with {} data bytes (error byte {:#04x}), not its model number "
                                    "and firmware (3 bytes)",
                                    id, d.size(), r.replies[0].error)};
            out.model_number = d[0] | (d[1] << 8);
            out.firmware = d[2];
        } else if (Outcome h = read_head1(m, out); !h.ok()) {
            return h;
        }
        out.model = model_by_number(out.model_number, p);
        if (!out.model)
            return {Status::refused, fmt::format("id {} answers (Protocol {}.0, model number {}), a model the registry "
                                                 "does not know (data/servos/: {})",
                                                 id, p, out.model_number, registry::servo_names())};
        return {};
    }
    return {Status::no_reply, fmt::format("no servo answers a PING at id {} at {} bit/s ({}); 'arm-scan --port {}' "
                                          "finds the servos on the line at every rate",
                                          id, baud, protocol ? fmt::format("Protocol {}.0", protocol) : "Protocol 2.0 nor 1.0",
                                          transport.name())};
}

std::string value_text(const registry::ServoModel& model, const registry::Register& reg, int64_t value) {
    const registry::Unit* unit = registry::find_unit(reg.unit);
    const std::optional<double> physical = registry::physical_value(model, reg, value);
    if (!unit || unit->symbol.empty() || !physical) return fmt::format("{}", value);
    return fmt::format("{} ({:.6g} {})", value, *physical, unit->symbol);
}

std::string baud_list(const registry::ServoModel& model) {
    std::string out;
    for (const auto& [value, bps] : model.baud_rates) out += fmt::format("{}{}", out.empty() ? "" : ", ", bps);
    return out.empty() ? fmt::format("{} / (value + 1)", model.baud_clock) : out;
}

Session::Session(Transport& transport, Servo servo, const LinkOptions& options)
    : transport_(transport), servo_(servo), master_(transport, master_options(servo.protocol, servo.baud, options, servo.model)) {
    if (servo.model) master_.set_servo_model(servo.id, *servo.model);
}

Outcome Session::transact(const Bytes& packet, const std::string& what, TransactionResult& r) {
    r = master_.send(packet);
    if (port_failed(r)) return io_failure(r);
    if (r.status != TransactionStatus::ok) return {Status::no_reply, fmt::format("{}: {}", what, r.message)};
    const Protocol p = protocol_of(servo_.protocol);
    for (const Reply& rep : r.replies) {
        // 2.0: the alert bit alone says the servo has a hardware error; it carried the
        // instruction out, so that is a note, not a failure.
        const std::uint8_t failing = servo_.protocol == 2 ? static_cast<std::uint8_t>(dxl2::error_number(rep.error)) : protocol::failing_error_bits(p, rep.error);
        if (failing)
            return {Status::device_error, fmt::format("{}: id {} replied with error {:#04x} ({})", what, rep.id, rep.error,
                                                      protocol::error_names(p, rep.error))};
        if (rep.error)
            return {Status::ok, fmt::format("{}: id {} has a hardware error (the alert bit): read "
                                            "hardware_error_status; a reboot clears it", what, rep.id)};
    }
    return {};
}

Outcome Session::read(const registry::Register& reg, int64_t& value) {
    TransactionResult r;
    const std::string what = fmt::format("read of {}", reg.name);
    Outcome o = transact(read_packet(servo_, reg.address, reg.size), what, r);
    if (!o.ok()) return o;
    if (r.replies.empty())
        return {Status::no_reply, fmt::format("{}: id {} answers only PING (status return level 0): 'set "
                                              "status_return_level 2' makes it answer reads", what, servo_.id)};
    const std::optional<int64_t> v = registry::decode_value(reg, r.replies[0].data);
    if (!v) return {Status::device_error, fmt::format("{}: the reply carries {} bytes for {}", what, r.replies[0].data.size(), reg.size)};
    value = *v;
    return o;
}

Outcome Session::read_table(Bytes& bytes) {
    bytes.clear();
    const std::uint16_t size = servo_.model->table_size();
    const std::uint16_t chunk = servo_.protocol == 2 ? kTableChunk2 : kTableChunk1;
    for (std::uint16_t at = 0; at < size; at = static_cast<std::uint16_t>(at + chunk)) {
        const auto n = static_cast<std::uint16_t>(std::min<int>(chunk, size - at));
        TransactionResult r;
        Outcome o = transact(read_packet(servo_, at, n), fmt::format("read of addresses {} to {}", at, at + n - 1), r);
        if (!o.ok()) return o;
        if (r.replies.empty() || r.replies[0].data.size() != n)
            return {Status::no_reply, fmt::format("id {} does not answer a READ (status return level 0?)", servo_.id)};
        bytes.insert(bytes.end(), r.replies[0].data.begin(), r.replies[0].data.end());
    }
    return {};
}

Outcome Session::send_write(const registry::Register& reg, const Bytes& bytes) {
    TransactionResult r;
    return transact(write_packet(servo_, reg.address, bytes), fmt::format("write of {}", reg.name), r);
}

Outcome Session::check_eeprom(const registry::Register& reg, bool torque_off) {
    if (reg.area != registry::Area::eeprom) return {};
    const registry::ServoModel& m = *servo_.model;
    if (m.eeprom_lock == registry::EepromLock::lock) {
        const registry::Register* lock = m.find("lock");
        int64_t locked = 0;
        if (!lock) return {};
        if (Outcome o = read(*lock, locked); !o.ok()) return o;
        if (locked)
            return {Status::refused, fmt::format("{} is in the EEPROM area, which lock = 1 keeps from being written "
                                                 "until the servo is powered off: cut its power and try again", reg.name)};
        return {};
    }
    const registry::Register* torque = m.find("torque_enable");
    int64_t on = 0;
    if (!torque) return {};
    if (Outcome o = read(*torque, on); !o.ok()) return o;
    if (!on) return {};
    if (!torque_off)
        return {Status::refused, fmt::format("torque is on (torque_enable = 1), and {} is in the EEPROM area, which the "
                                             "servo does not write while it is: switch it off first ('set torque_enable 0'; "
                                             "the servo goes limp, so hold what it carries) or add --torque-off", reg.name)};
    return send_write(*torque, Bytes{0});
}

Outcome Session::write(const registry::Register& reg, int64_t value, bool torque_off) {
    if (!reg.writable()) return {Status::refused, fmt::format("{} is read-only", reg.name)};
    if (reg.name == "id" || reg.name == "baud_rate")
        return {Status::refused, fmt::format("{} is set with set-{}, which checks the new value on the line",
                                             reg.name, reg.name == "id" ? "id" : "baud")};
    // Protocol Type switches the protocol the servo answers (this tool would lose it); Lock 1
    // freezes the EEPROM area until the power is cycled (e-manual, Protocol Type(13), Lock(47)).
    if (reg.name == "protocol_type" || (reg.name == "lock" && value != 0))
        return {Status::refused, fmt::format("{} is not set by arm-servo: {}", reg.name,
                                             reg.name == "lock" ? "lock 1 keeps the EEPROM area read-only until the power is cycled"
                                                                : "the servo would stop answering the protocol it is reached with")};
    const std::optional<Bytes> bytes = registry::encode_value(reg, value);
    if (!bytes)
        return {Status::refused, fmt::format("{} is outside the range of {} ({} to {}; data/servos/{}.toml, from the e-manual)",
                                             value, reg.name, reg.min, reg.max, servo_.model->name)};
    if (Outcome o = check_eeprom(reg, torque_off); !o.ok()) return o;
    if (reg.name == "status_return_level") return write_level(reg, value, *bytes);
    Outcome o = send_write(reg, *bytes);
    if (!o.ok() || master_.status_return_level(servo_.id) < 1) return o;
    int64_t back = 0;
    if (Outcome rb = read(reg, back); !rb.ok()) return rb;
    if (back != value)
        return {Status::device_error, fmt::format("wrote {} = {}, and it reads back {}", reg.name, value, back)};
    return o;
}

// Status Return Level (e-manual, the 1.0 and 2.0 includes): 0 answers PING only, 1 also the
// reads, 2 every instruction. The WRITE is answered at the level in force when it arrives.
Outcome Session::write_level(const registry::Register& reg, int64_t value, const Bytes& bytes) {
    int64_t now = 0;
    Outcome before = read(reg, now);
    if (before.status == Status::io_error) return before;
    // No READ answered after a PING: the servo is at level 0 already.
    master_.set_status_return_level(servo_.id, before.status == Status::no_reply ? 0 : static_cast<int>(now));
    if (Outcome o = send_write(reg, bytes); !o.ok()) return o;
    if (value == 0) return confirm_level_zero(reg);
    int64_t back = 0;
    if (Outcome rb = read(reg, back); !rb.ok()) return rb;
    if (back != value) return {Status::device_error, fmt::format("wrote {} = {}, and it reads back {}", reg.name, value, back)};
    return {};
}

// Level 0: the value cannot be read back; what still works says it took: a PING is answered and
// a READ is not.
Outcome Session::confirm_level_zero(const registry::Register& reg) {
    const TransactionResult ping = master_.send(ping_packet(servo_.protocol, servo_.id));
    if (port_failed(ping)) return io_failure(ping);
    if (ping.status != TransactionStatus::ok)
        return {Status::no_reply, fmt::format("wrote {} = 0, but id {} no longer answers a PING (which level 0 still "
                                              "answers): {}", reg.name, servo_.id, ping.message)};
    const size_t status = (servo_.protocol == 2 ? kPlainStatus2 : kPlainStatus1) + reg.size;
    const TransactionResult rd = master_.transact(read_packet(servo_, reg.address, reg.size), std::vector<ExpectedReply>{{servo_.id, status}});
    if (port_failed(rd)) return io_failure(rd);
    if (rd.status == TransactionStatus::ok)
        return {Status::device_error, fmt::format("wrote {} = 0, but id {} still answers a READ: the level did not change",
                                                  reg.name, servo_.id)};
    return {Status::ok, fmt::format("{} = 0 confirmed by what still works: id {} answers a PING and no longer a READ "
                                    "(level 0 answers PING only){}", reg.name, servo_.id,
                                    servo_.protocol == 1 ? "; arm-servo finds a 1.0 servo's model by a READ, so it cannot "
                                                           "reach this one until the level is raised again"
                                                         : "")};
}

Outcome Session::set_id(int new_id, bool torque_off) {
    const registry::Register& reg = *servo_.model->find("id");
    const std::optional<Bytes> bytes = registry::encode_value(reg, new_id);
    if (!bytes) return {Status::refused, fmt::format("{} is not an id of {} ({} to {})", new_id, servo_.model->name, reg.min, reg.max)};
    if (new_id == servo_.id) return {Status::refused, fmt::format("the servo is at id {} already", new_id)};
    const TransactionResult taken = master_.send(ping_packet(servo_.protocol, new_id));
    if (port_failed(taken)) return io_failure(taken);
    if (taken.status == TransactionStatus::ok)
        return {Status::refused, fmt::format("id {} already answers: two servos at one id answer together and garble "
                                             "each other; pick a free id ('arm-scan --port {}' lists the ids in use)",
                                             new_id, transport_.name())};
    if (Outcome o = check_eeprom(reg, torque_off); !o.ok()) return o;
    // Whether the status of this WRITE carries the old id or the new one, it is no reply to wait
    // for: the write goes out alone, its status (if any) is left to arrive and be flushed, and a
    // PING at the new id says whether it took.
    master_.transact(write_packet(servo_, reg.address, *bytes), {});
    transport_.pause(reply_timeout_ns(master_.options().timing, 0, std::vector<ExpectedReply>{{new_id, servo_.protocol == 2 ? kPlainStatus2 : kPlainStatus1, 0}}));
    const TransactionResult r = master_.send(ping_packet(servo_.protocol, new_id));
    if (port_failed(r)) return io_failure(r);
    if (r.status != TransactionStatus::ok)
        return {Status::no_reply, fmt::format("wrote id {} to id {}, but nothing answers at id {} ({}); 'arm-scan --port {}' "
                                              "shows where the servo is", new_id, servo_.id, new_id, r.message, transport_.name())};
    servo_.id = new_id;
    return {};
}

Outcome Session::write_baud(int bps, bool torque_off) {
    const registry::Register* reg = servo_.model->find("baud_rate");
    const std::optional<int64_t> value = servo_.model->baud_value_for(bps);
    if (!reg || !value)
        return {Status::refused, fmt::format("{} bit/s is not a rate of the {} (its rates: {} bit/s)", bps,
                                             servo_.model->name, baud_list(*servo_.model))};
    const std::optional<Bytes> bytes = registry::encode_value(*reg, *value);
    if (!bytes) return {Status::refused, fmt::format("baud_rate value {} is outside {} to {}", *value, reg->min, reg->max)};
    if (Outcome o = check_eeprom(*reg, torque_off); !o.ok()) return o;
    return send_write(*reg, *bytes);
}

Outcome Session::reboot() {
    if (servo_.protocol != 2)
        return {Status::refused, "Protocol 1.0 has no REBOOT instruction: cut the servo's power to restart it"};
    TransactionResult r;
    return transact(dxl2::reboot(static_cast<std::uint8_t>(servo_.id)), "reboot", r);
}

Outcome Session::factory_reset(std::uint8_t option) {
    TransactionResult r;
    // A reset of everything moves the servo to the factory id, 1 (e-manual, Factory Reset): with
    // another servo there they would answer together, so that is refused as set-id refuses it.
    // (Checked at the rate of this line; the factory rate may differ, and is checked by no one.)
    const bool moves_id = option == static_cast<std::uint8_t>(dxl2::FactoryResetOption::all) && servo_.id != 1;
    if (moves_id) {
        const TransactionResult taken = master_.send(ping_packet(servo_.protocol, 1));
        if (port_failed(taken)) return io_failure(taken);
        if (taken.status == TransactionStatus::ok)
            return {Status::refused, fmt::format("a reset of everything moves id {} to id 1, and id 1 already answers on "
                                                 "{}: reset with except-id, or move the other servo first",
                                                 servo_.id, transport_.name())};
    }
    if (servo_.protocol == 2)
        return transact(dxl2::factory_reset(static_cast<std::uint8_t>(servo_.id), static_cast<dxl2::FactoryResetOption>(option)),
                        "factory reset", r);
    if (option != static_cast<std::uint8_t>(dxl2::FactoryResetOption::all))
        return {Status::refused, "Protocol 1.0's RESET resets everything, the id and the baud rate among it: "
                                 "ask for 'factory-reset all'"};
    return transact(dxl::reset(static_cast<std::uint8_t>(servo_.id)), "factory reset", r);
}

Servo servo_after_reset(const Servo& servo, std::uint8_t option) {
    using O = dxl2::FactoryResetOption;
    Servo after = servo;
    const auto initial = [&](const char* name) -> std::optional<int64_t> {
        const registry::Register* r = servo.model ? servo.model->find(name) : nullptr;
        return r ? r->default_value : std::nullopt;
    };
    const bool all = servo.protocol == 1 || option == static_cast<std::uint8_t>(O::all);
    const bool keeps_baud = !all && option == static_cast<std::uint8_t>(O::except_id_and_baud);
    if (const auto id = initial("id"); all && id) after.id = static_cast<int>(*id);
    if (const auto value = initial("baud_rate"); !keeps_baud && value) {
        // The standard rate the value serves (34 serves 57,600 within the 3 % margin on a 1.0
        // model, whose own rate is 2,000,000 / 35), else the value's own rate.
        const auto standard = std::find_if(std::begin(scan::kDefaultRates), std::end(scan::kDefaultRates),
                                           [&](int bps) { return servo.model->baud_value_for(bps) == *value; });
        after.baud = standard != std::end(scan::kDefaultRates) ? *standard : servo.model->baud_of(*value).value_or(servo.baud);
    }
    return after;
}

Outcome confirm_reset(std::unique_ptr<Transport>& port, const OpenAt& open, const Servo& after, int line_baud,
                      const LinkOptions& options) {
    const std::string name = port ? port->name() : std::string("the port");
    if (after.baud != line_baud) {
        port.reset();  // a pty or a serial port opens once at a time
        OpenResult r = open(after.baud);
        if (!r.transport)
            return {Status::io_error, fmt::format("cannot open the port at {} bit/s to find the reset servo ({})", after.baud, r.error)};
        port = std::move(r.transport);
    }
    BusMaster m(*port, master_options(after.protocol, after.baud, options, after.model));
    const TransactionResult ping = m.send(ping_packet(after.protocol, after.id));
    if (port_failed(ping)) return io_failure(ping);
    if (ping.status != TransactionStatus::ok)
        return {Status::no_reply, fmt::format("the reset was acknowledged, but no PING answer from id {} at {} bit/s, where "
                                              "the reset servo should be: 'arm-scan --port {}' finds it", after.id,
                                              after.baud, name)};
    return {};
}

Outcome confirm_baud(std::unique_ptr<Transport>& port, const OpenAt& open, const Servo& servo, int bps,
                     const LinkOptions& options) {
    const std::string name = port ? port->name() : std::string("the port");
    const std::string recover = fmt::format(
        "the servo may be at {} bit/s or still at {}: 'arm-scan --port {}' finds it, and 'arm-servo --port {} --baud "
        "RATE --id {} set-baud {}' takes it back", bps, servo.baud, name, name, servo.id, servo.baud);
    port.reset();  // a pty or a serial port opens once at a time
    OpenResult r = open(bps);
    if (!r.transport) return {Status::io_error, fmt::format("cannot open the port at {} bit/s ({}); {}", bps, r.error, recover)};
    port = std::move(r.transport);
    BusMaster m(*port, master_options(servo.protocol, bps, options, servo.model));
    const TransactionResult ping = m.send(ping_packet(servo.protocol, servo.id));
    if (port_failed(ping)) return io_failure(ping);
    if (ping.status != TransactionStatus::ok)
        return {Status::no_reply, fmt::format("no PING answer from id {} at {} bit/s: {}", servo.id, bps, recover)};
    return {};
}

}  // namespace arm::setup
