// arm-scan: every Dynamixel servo on a line, across baud rates and both protocols.
#include <fmt/ranges.h>

#include <algorithm>

#include "arm/connect/connect.hpp"
#include "arm/transport/latency_timer.hpp"
#include "arm/transport/scan.hpp"
#include "cli.hpp"

namespace {

constexpr arm::NumberRange kMarginMs{0, 1000, "ms"};

struct Options {
    std::string port;
    std::vector<int> bauds;
    std::string protocol = "both";
    int first_id = 0, last_id = 252;
    double margin_ms = 20;
    bool json = false, quiet = false, echo = false;
};

void print_text(const std::vector<arm::scan::Found>& found) {
    fmt::print("{:>3}  {:<12} {:>6}  {:>8}  {:>8}\n", "id", "model", "number", "firmware", "protocol");
    for (const auto& f : found)
        fmt::print("{:>3}  {:<12} {:>6}  {:>8}  {:>8}  {} bit/s\n", f.id, f.model.empty() ? "?" : f.model,
                   f.model_number, f.firmware < 0 ? std::string("?") : std::to_string(f.firmware),
                   fmt::format("{}.0", f.protocol), f.baud);
}

void print_json(const std::vector<arm::scan::Found>& found) {
    fmt::print("[");
    for (size_t i = 0; i < found.size(); ++i) {
        const auto& f = found[i];
        fmt::print("{}{{\"id\":{},\"model\":{},\"model_number\":{},\"firmware\":{},\"protocol\":{},\"baud\":{}}}",
                   i ? "," : "", f.id, f.model.empty() ? "null" : "\"" + f.model + "\"", f.model_number,
                   f.firmware < 0 ? "null" : std::to_string(f.firmware), f.protocol, f.baud);
    }
    fmt::print("]\n");
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{
        "Find every Dynamixel servo on a line: at each baud rate (9,600 to 4.5 Mbit/s, or --baud), a "
        "broadcast PING for Protocol 2.0 servos and a PING of every id for Protocol 1.0 servos; prints id, "
        "model, model number, firmware, protocol and baud rate of each. Progress goes to standard error.",
        "arm-scan"};
    armcli::configure_app(app, "arm-scan");
    Options opt;
    app.add_option("-p,--port", opt.port, "Serial port, pty, or sim[:MODEL] (the simulated bus in this process)")
        ->required()->type_name("PORT");
    app.add_option("-b,--baud", opt.bauds,
                   fmt::format("Scan only this rate [bit/s] (repeatable; default: {})",
                               fmt::join(arm::scan::kDefaultRates, " ")))
        ->check(CLI::Range(300, 4500000))->type_name("BPS");
    app.add_option("--protocol", opt.protocol, "Which protocols to scan for")
        ->check(CLI::IsMember({"1", "2", "both"}))->capture_default_str();
    app.add_option("--first-id", opt.first_id, "First id to look for")->check(CLI::Range(0, 253))->capture_default_str();
    app.add_option("--last-id", opt.last_id, "Last id to look for (1.0 servos go to 253)")
        ->check(CLI::Range(0, 253))->capture_default_str();
    app.add_option("--margin-ms", opt.margin_ms,
                   "How long replies may take to reach this computer after their time on the wire: the "
                   "adapter's and the system's latency (waited once per sweep and rate, and for each "
                   "1.0 servo's model number)")
        ->check(armcli::in_range(kMarginMs))->type_name("MS")->capture_default_str();
    app.add_flag("--echo", opt.echo, "The adapter echoes what is sent (some RS-485 adapters): skip the echoes");
    app.add_flag("--json", opt.json, "One JSON array of the servos found");
    app.add_flag("-q,--quiet", opt.quiet, "No progress on standard error");
    if (int rc = armcli::parse(app, argc, argv); rc >= 0) return rc;
    if (opt.first_id > opt.last_id) {
        fmt::print(stderr, "arm-scan: --first-id {} is above --last-id {}\n", opt.first_id, opt.last_id);
        return armcli::kExitUsage;
    }
    if (const std::string w = arm::latency_timer_warning(opt.port); !w.empty()) fmt::print(stderr, "arm-scan: {}\n", w);

    arm::scan::Options so;
    so.rates = opt.bauds.empty() ? std::vector<int>(std::begin(arm::scan::kDefaultRates), std::end(arm::scan::kDefaultRates))
                                 : opt.bauds;
    so.protocol1 = opt.protocol != "2";
    so.protocol2 = opt.protocol != "1";
    so.echo = opt.echo;
    so.first_id = opt.first_id;
    so.last_id = opt.last_id;
    so.reply_margin = static_cast<arm::Nanos>(opt.margin_ms * 1e6);
    const arm::Model sim_model = *arm::builtin_model("ai-arm");
    const auto open = [&](int baud) { return arm::open_port(opt.port, baud, sim_model); };
    const auto progress = [&](std::string_view line) {
        if (!opt.quiet) fmt::print(stderr, "arm-scan: {}\n", line);
    };
    std::string error;
    const std::vector<arm::scan::Found> found = arm::scan::scan(open, so, progress, error);
    if (!error.empty()) {
        fmt::print(stderr, "arm-scan: {}\n", error);
        return armcli::kExitIo;
    }
    if (opt.json) print_json(found);
    else print_text(found);
    return found.empty() ? armcli::kExitNoReply : armcli::kExitOk;
}
