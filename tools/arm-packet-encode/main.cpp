// arm-packet-encode: motion-command records in, packets of the model's protocol out.
#include <unistd.h>

#include "arm/protocol/command.hpp"
#include "arm/protocol/packet_text.hpp"
#include "arm/records/hex_line.hpp"
#include "arm/records/time_field.hpp"
#include "cli.hpp"
#include "records.hpp"
#include "servo_cli.hpp"

namespace {

struct Options {
    armcli::ModelOptions model;
    armcli::ServoOptions servo;
    bool rad = false;
    std::string format;  // bin | hex; default: hex on a terminal, binary otherwise
    bool keep_going = false;
    bool explain = false;
    std::vector<std::string> record;
};

// What the records are encoded for: the model's arm, or (with --protocol or --servo) a protocol
// and a registry servo without an arm. Returns false after the usage message.
struct Target {
    std::optional<arm::Model> model;
    std::optional<arm::Protocol> protocol;  //!< set when there is no arm
    const arm::registry::ServoModel* servo = nullptr;
};

bool choose_target(const Options& opt, Target& t) {
    constexpr std::string_view tool = "arm-packet-encode";
    bool bad = false;
    t.servo = armcli::servo_of(tool, opt.servo, bad);
    if (bad) return false;
    if (opt.servo.protocol.empty() && !t.servo) {
        t.model = armcli::load_model(tool, opt.model);
        return t.model.has_value() && !armcli::refuse_model(tool, *t.model, armcli::ModelNeed::bus);
    }
    if (opt.model.option && opt.model.option->count() > 0) {
        fmt::print(stderr, "{}: --protocol and --servo are for raw commands without an arm; "
                           "--model's arm has its own protocol and servos (give one or the other)\n",
                   tool);
        return false;
    }
    t.protocol = !opt.servo.protocol.empty() ? armcli::protocol_named(opt.servo.protocol)
                 : t.servo->protocol == 2    ? arm::Protocol::dynamixel2
                                             : arm::Protocol::dynamixel1;
    const char* why = nullptr;
    if (*t.protocol == arm::Protocol::dc && t.servo)
        why = "the DC protocol's joint controllers are no registry servo: leave out --servo";
    else if (*t.protocol != arm::Protocol::dc && !t.servo)
        why = "Dynamixel registers are named from a servo's control table: give --servo MODEL";
    else if (t.servo && (t.servo->protocol == 2) != (*t.protocol == arm::Protocol::dynamixel2))
        why = "that servo speaks the other protocol (an MX has a 1.0 and a 2.0 firmware: MX-28, "
              "MX-28(2.0))";
    if (why) {
        fmt::print(stderr, "{}: --protocol {}{}{}: {}\n", tool, opt.servo.protocol,
                   t.servo ? " --servo " : "", t.servo ? t.servo->name : "", why);
        return false;
    }
    return true;
}

arm::stream::Protocols protocols_of(arm::Protocol p) {
    switch (p) {
        case arm::Protocol::dynamixel1: return arm::stream::Protocols::dynamixel;
        case arm::Protocol::dynamixel2: return arm::stream::Protocols::dynamixel2;
        case arm::Protocol::dc: return arm::stream::Protocols::dc;
        case arm::Protocol::none: break;  // refused when the model is loaded (no bus)
    }
    return arm::stream::Protocols::all;
}

// One packet a line; a record's t=MS follows the bytes of each of its packets (docs/cli.md
// "Timed packets"), for arm-send to send them at that time.
void append_hex_line(fmt::memory_buffer& out, std::span<const uint8_t> p, std::optional<double> t_ms) {
    arm::records::append_hex_bytes(out, p);
    if (t_ms) {
        out.push_back(' ');
        const std::string field = arm::records::time_field(*t_ms);
        out.append(field.data(), field.data() + field.size());
    }
    out.push_back('\n');
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{
        "Encodes motion-command records (docs/cli.md) into packets of the model's protocol: "
        "Dynamixel 1.0 for ai-arm (a joint record becomes one SYNC_WRITE of goal positions to "
        "every servo, the tandem pair mirrored), the DC protocol for dc-arm and dc-arm-left (a "
        "joint record becomes one arm packet). Records: 'q1 q2 q3 q4 q5' or 'move q1..q5', "
        "'joint J DEG', 'gripper open|close|DEG', each with optional speed=DEG_PER_S (and "
        "arm=right|left, t=MS from other tools); raw: 'ping ID', 'read ID REG [LEN]', "
        "'write ID REG VALUE', 'reg-write ID REG VALUE', 'action', 'reset ID', "
        "'sync-write REG ID=VALUE ...', 'torque ID|all on|off', and Protocol 2.0's 'ping all', "
        "'sync-read REG ID ...', 'fast-sync-read REG ID ...', 'bulk-read ID:REG[:LEN] ...' (also "
        "1.0, MX series), 'fast-bulk-read ID:REG[:LEN] ...', 'bulk-write ID:REG=VALUE ...', "
        "'reboot ID', 'factory-reset ID [all|except-id|except-id-and-baud]', 'clear ID', "
        "'backup ID store|restore'. REG is a register name or the address where one starts. "
        "Without an arm, --protocol dxl1|dxl2|dc and --servo MODEL (a registry servo such as "
        "XM430-W350) encode raw commands only, registers, ranges and access from that servo's "
        "control table; a command the protocol lacks is refused. "
        "Writes raw bytes to a pipe or "
        "file and hex text (one packet a line) to a terminal. A record with t=MS (arm-traj's "
        "samples) needs hex: each of its packet lines ends in t=MS, the time arm-send --input hex "
        "sends it at; raw bytes cannot carry it, so such a record is rejected with --format bin. "
        "A record outside the joint limits "
        "or a register's range is rejected: nothing is written for it and the tool stops, "
        "unless --keep-going.",
        "arm-packet-encode"};
    armcli::configure_app(app, "arm-packet-encode");
    Options opt;
    armcli::add_model_options(app, opt.model);
    app.add_option("--protocol", opt.servo.protocol,
                   "Raw commands without an arm: dxl1 (Protocol 1.0), dxl2 (Protocol 2.0) or dc; "
                   "with --servo for Dynamixel (default: the --servo's protocol). Not with --model")
        ->check(CLI::IsMember({"dxl1", "dxl2", "dc"}))
        ->type_name("dxl1|dxl2|dc");
    armcli::add_servo_option(app, opt.servo);
    app.add_flag("--rad", opt.rad, "Angles (and speed=) in radians (default degrees)");
    app.add_option("--format", opt.format,
                   "Output: bin (raw bytes) or hex (one packet a line); default hex on a "
                   "terminal, bin otherwise")
        ->check(CLI::IsMember({"bin", "hex"}))
        ->type_name("bin|hex");
    app.add_flag("--keep-going", opt.keep_going,
                 "After a bad record, go on with the next one (exit status is still 1)");
    app.add_flag("--explain", opt.explain,
                 "Write each packet, decoded field by field, to standard error");
    app.add_option("record", opt.record, "One record as arguments (else records from stdin)");
    if (int rc = armcli::parse(app, argc, argv); rc >= 0) return rc;

    if (opt.model.list_models) {
        armcli::print_model_list(stdout);
        return armcli::kExitOk;
    }
    Target target;
    if (!choose_target(opt, target)) return armcli::kExitUsage;
    const bool hex = opt.format.empty() ? isatty(STDOUT_FILENO) != 0 : opt.format == "hex";

    armcli::Reporter report("arm-packet-encode");
    armcli::Output out;
    arm::motion::Command cmd;
    arm::motion::Bytes packets;
    std::vector<size_t> ends;
    arm::text::Options explain_opt;
    explain_opt.model = target.model ? &*target.model : nullptr;
    explain_opt.servo = target.servo;
    explain_opt.rad = opt.rad;
    const auto protocols = protocols_of(target.model ? target.model->protocol : *target.protocol);
    const arm::motion::RecordShape shape = target.model ? arm::motion::record_shape(*target.model)
                                                        : arm::motion::RecordShape{};

    // Returns false when the tool must stop (a bad record without --keep-going).
    auto one = [&](std::string_view record, long line) {
        packets.clear();
        ends.clear();
        auto err = arm::motion::parse_command(record, opt.rad, cmd, shape);
        // Raw bytes have no room for a time: dropping it would send a timed move at once.
        if (!err && cmd.t_ms && !hex)
            err = "t=MS cannot be carried by raw packets (--format bin); write the timed packet "
                  "lines of --format hex (for arm-send --input hex), or leave out t=";
        if (!err)
            err = target.model ? arm::motion::encode(*target.model, cmd, packets, &ends)
                               : arm::motion::encode_raw(*target.protocol, target.servo, cmd,
                                                         packets, &ends);
        if (err) {
            report.bad_record(line, *err);
            return opt.keep_going;
        }
        size_t begin = 0;
        for (size_t end : ends) {
            std::span<const uint8_t> p(packets.data() + begin, end - begin);
            if (hex)
                append_hex_line(out.buf(), p, cmd.t_ms);
            else
                out.buf().append(p.data(), p.data() + p.size());
            if (opt.explain)
                fmt::print(stderr, "arm-packet-encode: line {}: {}\n", line,
                           arm::text::describe_packet(p, arm::text::Direction::to_device,
                                                      explain_opt, protocols));
            begin = end;
        }
        return true;
    };

    if (!opt.record.empty()) {
        report.set_stream("the arguments");
        long line = 0;
        for (const std::string& record : armcli::argument_records(opt.record)) one(record, ++line);
    } else {
        // A person typing, or a pipeline partner waiting for each packet: flush per record.
        out.set_line_buffered(isatty(STDIN_FILENO));
        // A live producer (arm-record, arm-traj): what its records made goes out when it pauses.
        armcli::LineReader reader = armcli::stdin_line_reader(&out);
        std::string_view line;
        while (reader.next(line)) {
            std::string_view record = armcli::strip_comment(line);
            if (record.empty()) continue;
            const bool go_on = one(record, reader.line_number());
            if (!out.end_record()) {
                report.error("cannot write to standard output");
                return armcli::kExitIo;
            }
            if (!go_on) break;
        }
        if (reader.failed()) {
            report.error("error reading standard input");
            return armcli::kExitIo;
        }
    }
    if (!out.flush()) {
        report.error("cannot write to standard output");
        return armcli::kExitIo;
    }
    return report.rejected() ? armcli::kExitBadRecord : armcli::kExitOk;
}
