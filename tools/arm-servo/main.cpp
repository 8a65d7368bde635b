// arm-servo: sets up one Dynamixel servo: who it is, its control table, a register read or
// written by name, a new id or baud rate (each checked on the line), reboot, factory reset. The
// work is arm::setup's (lib/include/arm/transport/servo_setup.hpp); this parses and prints.
#include <charconv>

#include "arm/base/number_range.hpp"
#include "arm/connect/connect.hpp"
#include "arm/protocol/dxl2.hpp"
#include "arm/registry/registry.hpp"
#include "arm/transport/latency_timer.hpp"
#include "arm/transport/servo_setup.hpp"
#include "cli.hpp"
#include "servo_cli.hpp"

namespace {

constexpr const char* kTool = "arm-servo";

struct Options {
    std::string port;
    int baud = 0, id = 0, retries = 2;
    std::string protocol = "auto";
    double latency_ms = 20;
    bool echo = false, torque_off = false;
    std::string reg, value, reset = "all";
    int new_id = 0, new_baud = 0;
};

// Prints a failure (or an ok's note) and returns its exit status.
int report(const arm::setup::Outcome& o) {
    if (!o.message.empty()) fmt::print(stderr, "{}: {}\n", kTool, arm::printable_text(o.message));
    return armcli::exit_of(o.status);
}

const arm::registry::Register* find_register(const arm::registry::ServoModel& m, const std::string& name) {
    const arm::registry::Register* r = m.find(name);
    if (!r) {
        std::string names;
        for (const auto& reg : m.registers) names += (names.empty() ? "" : ", ") + reg.name;
        fmt::print(stderr, "{}: no register named {} in the {}; its registers: {}\n", kTool, arm::printable_quote(name),
                   m.name, names);
    }
    return r;
}

std::string access_text(const arm::registry::Register& r) {
    return fmt::format("{:<2} {}", r.writable() ? "RW" : "R", r.area == arm::registry::Area::eeprom ? "EEPROM" : "RAM");
}

int info(arm::setup::Session& s) {
    const arm::setup::Servo& v = s.servo();
    int64_t baud_value = 0;
    const arm::registry::Register* reg = v.model->find("baud_rate");
    const arm::setup::Outcome o = s.read(*reg, baud_value);
    fmt::print("id {}\nmodel {} (model number {})\nfirmware {}\nprotocol {}.0\nbaud {} bit/s", v.id, v.model->name,
               v.model_number, v.firmware, v.protocol, v.baud);
    if (o.ok()) fmt::print(" (baud_rate = {})", baud_value);
    fmt::print("\n");
    return report(o);
}

int dump(arm::setup::Session& s) {
    std::vector<std::uint8_t> table;
    if (arm::setup::Outcome o = s.read_table(table); !o.ok()) return report(o);
    const arm::registry::ServoModel& m = *s.servo().model;
    fmt::print("{:>4}  {:<32} {:>11}  {:<24} {}\n", "addr", "name", "raw", "value", "access");
    for (const arm::registry::Register& r : m.registers) {
        const auto bytes = std::span(table).subspan(r.address, r.size);
        const std::optional<int64_t> v = arm::registry::decode_value(r, bytes);
        std::string raw, value;
        if (v) {
            raw = std::to_string(*v);
            value = arm::setup::value_text(m, r, *v);
        } else {
            for (std::uint8_t b : bytes) raw += fmt::format("{:02X}", b);
            value = "(bytes)";
        }
        fmt::print("{:>4}  {:<32} {:>11}  {:<24} {}\n", r.address, r.name, raw, value, access_text(r));
    }
    return armcli::kExitOk;
}

int get(arm::setup::Session& s, const std::string& name) {
    const arm::registry::Register* r = find_register(*s.servo().model, name);
    if (!r) return armcli::kExitUsage;
    int64_t v = 0;
    const arm::setup::Outcome o = s.read(*r, v);
    if (o.ok()) fmt::print("{} = {}\n", r->name, arm::setup::value_text(*s.servo().model, *r, v));
    return report(o);
}

int set(arm::setup::Session& s, const Options& opt) {
    const arm::registry::Register* r = find_register(*s.servo().model, opt.reg);
    if (!r) return armcli::kExitUsage;
    int64_t v = 0;
    const auto [end, ec] = std::from_chars(opt.value.data(), opt.value.data() + opt.value.size(), v);
    if (ec != std::errc() || end != opt.value.data() + opt.value.size()) {
        fmt::print(stderr, "{}: set {}: {} is not a whole number (the register's raw value, {} to {})\n", kTool, r->name,
                   arm::printable_quote(opt.value), r->min, r->max);
        return armcli::kExitUsage;
    }
    const arm::setup::Outcome o = s.write(*r, v, opt.torque_off);
    if (o.ok()) fmt::print("{} = {}\n", r->name, arm::setup::value_text(*s.servo().model, *r, v));
    return report(o);
}

int set_baud(std::unique_ptr<arm::Transport>& port, arm::setup::Session& s, const Options& opt,
             const arm::setup::LinkOptions& link, const arm::setup::OpenAt& open) {
    const arm::setup::Servo servo = s.servo();
    if (arm::setup::Outcome o = s.write_baud(opt.new_baud, opt.torque_off); !o.ok()) return report(o);
    const arm::setup::Outcome c = arm::setup::confirm_baud(port, open, servo, opt.new_baud, link);
    if (c.ok()) fmt::print("baud {} -> {} bit/s (PING at {} bit/s answers)\n", servo.baud, opt.new_baud, opt.new_baud);
    return report(c);
}

std::uint8_t reset_option(const std::string& mode) {
    using O = arm::dxl2::FactoryResetOption;
    const O o = mode == "except-id" ? O::except_id : mode == "except-id-and-baud" ? O::except_id_and_baud : O::all;
    return static_cast<std::uint8_t>(o);
}

// FACTORY_RESET, then a PING where the servo is now (its initial id and rate, where the mode
// resets them), which the line names.
int factory_reset(std::unique_ptr<arm::Transport>& port, arm::setup::Session& s, const Options& opt,
                  const arm::setup::LinkOptions& link, const arm::setup::OpenAt& open) {
    const arm::setup::Servo before = s.servo();
    const std::uint8_t option = reset_option(opt.reset);
    if (arm::setup::Outcome o = s.factory_reset(option); !o.ok()) return report(o);
    const arm::setup::Servo after = arm::setup::servo_after_reset(before, option);
    const arm::setup::Outcome c = arm::setup::confirm_reset(port, open, after, before.baud, link);
    if (c.ok())
        fmt::print("id {} factory reset ({}): now at id {}, {} bit/s (PING there answers)\n", before.id, opt.reset,
                   after.id, after.baud);
    return report(c);
}

struct Commands {
    CLI::App *info, *dump, *get, *set, *set_id, *set_baud, *reboot, *reset;
};

Commands add_commands(CLI::App& app, Options& opt) {
    Commands c{};
    c.info = app.add_subcommand("info", "Model, model number, firmware, protocol and baud rate");
    c.dump = app.add_subcommand("dump", "The whole control table: address, name, raw value, value with unit, access");
    c.get = app.add_subcommand("get", "Read one register by name (goal_position, 'Present Current', ...)");
    c.get->add_option("register", opt.reg, "Register name")->required();
    c.set = app.add_subcommand("set", "Write one register's raw value (range and EEPROM lock checked first), and read it back");
    c.set->add_option("register", opt.reg, "Register name")->required();
    c.set->add_option("value", opt.value, "Raw value (the e-manual's units: get shows the physical value)")->required();
    c.set_id = app.add_subcommand("set-id", "Move the servo to a new id; refused when a servo answers there");
    c.set_id->add_option("new_id", opt.new_id, "The new id")->required()->check(CLI::Range(0, 253));
    c.set_baud = app.add_subcommand("set-baud", "Set a rate the model lists; success only once a PING at the new rate answers");
    c.set_baud->add_option("bps", opt.new_baud, "The new rate [bit/s]")->required()->check(CLI::Range(300, 4500000));
    c.reboot = app.add_subcommand("reboot", "REBOOT (Protocol 2.0): RAM back to its initial values, torque off");
    c.reset = app.add_subcommand("factory-reset", "FACTORY_RESET: all (id 1 and the initial rate), except-id, except-id-and-baud");
    c.reset->add_option("mode", opt.reset, "What to keep")->check(CLI::IsMember({"all", "except-id", "except-id-and-baud"}))
        ->capture_default_str();
    return c;
}

void add_options(CLI::App& app, Options& opt) {
    app.add_option("-p,--port", opt.port, "Serial port (/dev/ttyUSB0), a pty or socat link, or sim[:MODEL]")
        ->required()->type_name("PORT");
    app.add_option("-b,--baud", opt.baud, "The rate the servo answers at now [bit/s] (arm-scan finds it)")
        ->required()->check(CLI::Range(300, 4500000))->type_name("BPS");
    app.add_option("-i,--id", opt.id, "The servo's id now")->required()->check(CLI::Range(0, 253));
    app.add_option("--protocol", opt.protocol, "Protocol 1 or 2, or auto: a 2.0 PING, then a 1.0 one")
        ->check(CLI::IsMember({"1", "2", "auto"}))->capture_default_str();
    app.add_flag("--torque-off", opt.torque_off,
                 "Before an EEPROM write (id, baud rate, operating mode, limits, ...) switch the torque off "
                 "(the servo goes limp) instead of refusing while it is on");
    armcli::add_link_options(app, opt.retries, opt.latency_ms, opt.echo);
}

int run(const Commands& c, std::unique_ptr<arm::Transport>& port, arm::setup::Session& s, const Options& opt,
        const arm::setup::LinkOptions& link, const arm::setup::OpenAt& open) {
    const arm::setup::Servo& v = s.servo();
    if (c.info->parsed()) return info(s);
    if (c.dump->parsed()) return dump(s);
    if (c.get->parsed()) return get(s, opt.reg);
    if (c.set->parsed()) return set(s, opt);
    if (c.set_baud->parsed()) return set_baud(port, s, opt, link, open);
    arm::setup::Outcome o;
    if (c.set_id->parsed()) {
        const int old = v.id;
        o = s.set_id(opt.new_id, opt.torque_off);
        if (o.ok()) fmt::print("id {} -> {} (PING at id {} answers)\n", old, opt.new_id, opt.new_id);
    } else if (c.reboot->parsed()) {
        o = s.reboot();
        if (o.ok()) fmt::print("id {} rebooted\n", v.id);
    } else {
        return factory_reset(port, s, opt, link, open);
    }
    return report(o);
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{
        "Set up one Dynamixel servo (Protocol 1.0 or 2.0) at --port, --baud and --id: show who it is, dump its "
        "control table with names and units, get and set a register by name, move it to a new id or baud rate "
        "(each checked on the line before it says so), reboot it or reset it to the factory values. Nothing is "
        "written that the servo's registry model (data/servos/) does not allow; an EEPROM write while the torque "
        "is on is refused unless --torque-off.",
        kTool};
    armcli::configure_app(app, kTool);
    Options opt;
    add_options(app, opt);
    app.require_subcommand(1);
    const Commands commands = add_commands(app, opt);
    if (int rc = armcli::parse(app, argc, argv); rc >= 0) return rc;
    // 253 is an id of Protocol 1.0 only; 2.0 ids end at 252 (0xFD is part of its header).
    const bool only2 = opt.protocol == "2";
    if (only2 && (opt.id > arm::dxl2::kMaxId || (commands.set_id->parsed() && opt.new_id > arm::dxl2::kMaxId))) {
        fmt::print(stderr, "{}: id 253 is no Protocol 2.0 id (0 to {})\n", kTool, arm::dxl2::kMaxId);
        return armcli::kExitUsage;
    }
    if (const std::string w = arm::latency_timer_warning(opt.port); !w.empty()) fmt::print(stderr, "{}: {}\n", kTool, w);

    const arm::Model sim_model = *arm::builtin_model("ai-arm");
    const arm::setup::OpenAt open = [&](int baud) { return arm::open_port(opt.port, baud, sim_model); };
    arm::OpenResult opened = open(opt.baud);
    if (!opened.transport) {
        fmt::print(stderr, "{}: {}\n", kTool, opened.error);
        return armcli::kExitIo;
    }
    std::unique_ptr<arm::Transport> port = std::move(opened.transport);
    const arm::setup::LinkOptions link{opt.retries, opt.latency_ms, opt.echo};
    arm::setup::Servo servo;
    const int protocol = opt.protocol == "auto" ? 0 : std::stoi(opt.protocol);
    if (arm::setup::Outcome o = arm::setup::identify(*port, opt.baud, opt.id, protocol, link, servo); !o.ok()) return report(o);
    arm::setup::Session session(*port, servo, link);
    return run(commands, port, session, opt, link, open);
}
