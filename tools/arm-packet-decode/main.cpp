// arm-packet-decode: captured serial traffic in (binary, hex, socat or interceptty dumps), one
// line (or JSON object) per packet or junk span out.
#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <vector>

#include "arm/protocol/capture.hpp"
#include "arm/registry/registry.hpp"
#include "cli.hpp"
#include "servo_cli.hpp"

namespace {

struct Options {
    armcli::ModelOptions model{""};  // no model unless one is named: both protocols
    armcli::FormatOptions format;
    std::string input = "auto";
    armcli::ServoOptions servo;  // servo.protocol: dxl1 | dxl2 | dc | auto; default: the model's, else auto
    bool stats = false;
    bool swap = false;
    std::vector<std::string> files;
};

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{
        "Decodes captured serial traffic: Dynamixel 1.0, Dynamixel 2.0 and DC-protocol packets "
        "mixed with garbage, found in one stream. Prints one line per packet (direction '>' to the device or '<' from it, "
        "@offset or the capture's timestamp, protocol, instruction or status, id, fields by "
        "name with units, checksum verdict) and one line per junk span; a packet with a bad "
        "checksum is shown as junk, never as a packet. Input: raw bytes, hex text, socat -x/-v "
        "dumps or interceptty output, told apart from the first 4 KiB (--input auto, the "
        "default) or named with --input. Traffic of the other protocol than the one --model or "
        "--protocol chose is warned of, once per input. Without a "
        "direction in the input, replies are told from requests by the conversation. With "
        "--model, ids are shown as joints and positions as joint angles. Protocol 2.0 packets "
        "show instruction names, registers with values and units from --servo's control table "
        "(else from the model a PING reply named), the status error with the alert bit, "
        "SYNC/BULK replies by the request before them and the FAST reads' combined reply slot "
        "by slot.",
        "arm-packet-decode"};
    armcli::configure_app(app, "arm-packet-decode");
    Options opt;
    armcli::add_model_options(app, opt.model);
    opt.format.precision = 3;
    armcli::add_format_options(app, opt.format);
    app.add_option("--input", opt.input,
                   "Input format: bin, hex, socat, interceptty or auto (from the first 4 KiB; at a "
                   "terminal, from the first line)")
        ->capture_default_str()
        ->check(CLI::IsMember({"bin", "binary", "hex", "socat", "interceptty", "auto"}))
        ->type_name("FORMAT");
    app.add_option("--protocol", opt.servo.protocol,
                   "Packets to look for: dxl1 (Dynamixel 1.0), dxl2 (Dynamixel 2.0), dc or auto "
                   "(all three; default: the --model's protocol, else --servo's, else auto). The "
                   "old names still work: dxl is dxl1, both is dxl1 and dc")
        ->check(CLI::IsMember({"dxl1", "dxl2", "dc", "auto", "dxl", "both"}))
        ->type_name("dxl1|dxl2|dc|auto");
    armcli::add_servo_option(app, opt.servo);
    app.add_flag("--stats", opt.stats,
                 "At the end, print a summary: packets per kind, bad checksums, junk bytes, "
                 "error bits seen");
    app.add_flag("--swap-direction", opt.swap,
                 "The capture's directions are the other way round (socat '<' / interceptty '>' "
                 "is host to device)");
    app.add_option("files", opt.files, "Capture files (default standard input)");
    if (int rc = armcli::parse(app, argc, argv); rc >= 0) return rc;

    if (opt.model.list_models) {
        armcli::print_model_list(stdout);
        return armcli::kExitOk;
    }
    armcli::Reporter report("arm-packet-decode");
    std::optional<arm::Model> model;
    if (armcli::model_named(opt.model)) {
        model = armcli::load_model("arm-packet-decode", opt.model);
        if (!model || armcli::refuse_model("arm-packet-decode", *model, armcli::ModelNeed::bus))
            return armcli::kExitUsage;
    }
    bool bad_servo = false;
    const arm::registry::ServoModel* servo = armcli::servo_of("arm-packet-decode", opt.servo, bad_servo);
    if (bad_servo) return armcli::kExitUsage;
    // A Protocol 2.0 arm's registers are named from its servos' table (joint 1's: an arm's
    // servos share one register map) unless --servo names another.
    if (!servo && model && model->protocol == arm::Protocol::dynamixel2)
        servo = arm::registry::find_servo(model->joints.front().actuator.servo);
    const std::string& named = opt.servo.protocol;
    arm::stream::Protocols protocols = arm::stream::Protocols::all;
    if (named == "dxl1" || named == "dxl")
        protocols = arm::stream::Protocols::dynamixel;
    else if (named == "dxl2")
        protocols = arm::stream::Protocols::dynamixel2;
    else if (named == "dc")
        protocols = arm::stream::Protocols::dc;
    else if (named == "both")
        protocols = arm::stream::Protocols::both;
    else if (named.empty() && model)
        protocols = model->protocol == arm::Protocol::dc           ? arm::stream::Protocols::dc
                    : model->protocol == arm::Protocol::dynamixel2 ? arm::stream::Protocols::dynamixel2
                                                                   : arm::stream::Protocols::dynamixel;
    else if (named.empty() && servo)
        protocols = servo->protocol == 2 ? arm::stream::Protocols::dynamixel2
                                         : arm::stream::Protocols::dynamixel;

    arm::text::Options topt;
    topt.json = opt.format.json;
    topt.rad = opt.format.rad;
    topt.precision = opt.format.precision;
    topt.model = model ? &*model : nullptr;
    topt.servo = servo;
    // What chose a single protocol, for the warning on traffic of another one.
    const std::string chosen_by = !named.empty() ? "--protocol " + named
                                  : model        ? "model " + model->name
                                  : servo        ? "servo " + servo->name
                                                 : "";

    armcli::Output out;
    out.set_line_buffered(isatty(STDOUT_FILENO) && isatty(STDIN_FILENO));
    // 64 KiB reads: the text of one read (about 10x its size) stays well under the 16 MB budget.
    std::vector<uint8_t> buf(1 << 16);
    if (opt.files.empty()) opt.files.push_back("-");
    for (const auto& file : opt.files) {
        report.set_stream(file == "-" ? "standard input" : file);
        const int fd = file == "-" ? STDIN_FILENO : ::open(file.c_str(), O_RDONLY);
        if (fd < 0) {
            report.error(fmt::format("cannot open {}: {}", file, std::strerror(errno)));
            return armcli::kExitIo;
        }
        arm::capture::Decoder dec(*arm::capture::format_from_string(opt.input), protocols, topt,
                                  opt.swap, [&](long line, const std::string& msg) {
                                      report.bad_record(line, msg);
                                  });
        // Interactive input (a person pasting hex) wants each line's answer at once.
        const bool interactive = isatty(fd);
        for (;;) {
            ssize_t n = ::read(fd, buf.data(), interactive ? 4096 : buf.size());
            if (n < 0 && errno == EINTR) continue;
            if (n < 0) {
                report.error(fmt::format("error reading {}: {}", file, std::strerror(errno)));
                return armcli::kExitIo;
            }
            if (n == 0) break;
            dec.feed(std::span<const uint8_t>(buf.data(), size_t(n)), out.buf());
            // A read shorter than asked for is a live stream that paused (a pipe from socat, a
            // terminal): the format is decided from the lines that have come, not after 4 KiB.
            if (interactive || size_t(n) < buf.size()) dec.detect_now(out.buf());
            if (!(interactive ? out.flush() : out.maybe_flush())) {
                report.error("cannot write to standard output");
                return armcli::kExitIo;
            }
        }
        dec.finish(out.buf());
        if (opt.stats) dec.stats(out.buf());
        if (auto w = dec.protocol_warning(file == "-" ? "standard input" : file, chosen_by)) {
            if (!out.flush()) {  // the warning after the packets it counts
                report.error("cannot write to standard output");
                return armcli::kExitIo;
            }
            report.error(*w);
        }
        if (fd != STDIN_FILENO) ::close(fd);
    }
    if (!out.flush()) {
        report.error("cannot write to standard output");
        return armcli::kExitIo;
    }
    return report.rejected() ? armcli::kExitBadRecord : armcli::kExitOk;
}
