// arm-bus-sim: the simulated servos (or joint controllers) of a model behind a pseudo terminal.
// Prints the pty's path on the first line of stdout, serves until SIGINT or SIGTERM.
#include <signal.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "arm/sim/sim.hpp"
#include "arm/simhost/simhost.hpp"
#include "cli.hpp"
#include "hand_file.hpp"
#include "trace_writer.hpp"

namespace {

// The ranges of the options (docs/cli.md "Numbers").
constexpr arm::NumberRange kLatencyCreditUs{0, 50, "us"};
constexpr arm::NumberRange kProbability{0, 1, {}};
constexpr arm::NumberRange kDelayMs{0, 10000, "ms"};
// --trace's sampling: up to 1 kHz, ten times the fastest rate arm-record is expected to hold.
constexpr arm::NumberRange kTraceRateHz{1, 1000, "Hz"};
// --servos without --baud: 1 Mbps, the rate arms of X-series servos are commonly set to (their
// factory rate, 57,600 bps, is too slow for a control loop) [bit/s].
constexpr int kServosDefaultBaud = 1'000'000;

volatile int g_stop = 0;
extern "C" void on_signal(int) { g_stop = 1; }

struct Options {
    armcli::ModelOptions model;
    std::string link, log, servos, hand, trace;
    double trace_rate = 100;
    std::vector<std::string> faults;
    bool pace = false, echo = false, quiet = false;
    int baud = 0;
    double latency_credit_us = 50;
    double drop = 0, corrupt = 0, delay_ms = 0;
    std::vector<int> dead;
    std::uint32_t seed = 1;
};

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{
        "Simulated arm bus on a pseudo terminal: the model's RX-64 servos (ai-arm) or DC joint "
        "controllers running the firmware core (dc-arm), or with --servos any servos of the "
        "registry, Protocol 2.0 (X series, MX 2.0) and 1.0 (AX, RX, MX 1.0), on one line, answering any "
        "Dynamixel or DC-protocol client that opens the pty. Prints the pty's path on the first "
        "line of standard output, then serves until SIGINT or SIGTERM.",
        "arm-bus-sim"};
    armcli::configure_app(app, "arm-bus-sim");
    Options opt;
    armcli::add_model_options(app, opt.model);
    app.add_option("--servos", opt.servos,
                   "Instead of a model's bus, these servos: MODEL:IDS[,MODEL:IDS...], IDS a number or a "
                   "range A-B (XM430-W350:1-4,XL330-M288:5); each answers its own protocol, at the rate "
                   "of its Baud Rate register, set for --baud or for the @BAUD after its ids "
                   "(XM430-W350:1-2@57600)")
        ->type_name("LIST");
    app.add_option("--fault", opt.faults,
                   "With --servos: raise hardware error bits on a Protocol 2.0 servo at a time: ID:FLAG[+FLAG][@S], "
                   "FLAG a bit of its hardware_error_status (overheating, overload, input_voltage, motor_encoder, "
                   "electrical_shock), S seconds after the start (default 0); those its shutdown register names "
                   "switch its torque off (repeatable)")
        ->type_name("ID:FLAG[@S]");
    app.add_option("--hand", opt.hand,
                   "A hand moving servos whose torque is off: FILE of 't_s id deg' lines, a servo's present position "
                   "in degrees (its registry unit) at t_s seconds after the start, linear in between and held after "
                   "the last; before its first point and while its torque is on a servo is not moved")
        ->type_name("FILE");
    app.add_option("--trace", opt.trace,
                   "With a model: write the simulated arm's joint history to FILE, read off the servos (not over "
                   "the line) every 1/--trace-rate s: 'q1 .. qn t=MS' records as arm-record writes them, t from "
                   "the start (the hand file's clock), so that a recording or a replay can be compared with "
                   "what the arm did")
        ->type_name("FILE");
    app.add_option("--trace-rate", opt.trace_rate, "--trace's samples a second [Hz]")
        ->check(armcli::in_range(kTraceRateHz))->type_name("HZ")->capture_default_str();
    app.add_option("--link", opt.link, "Also make PATH a symlink to the pty (removed on exit)")
        ->type_name("PATH");
    app.add_option("--log", opt.log, "Write the traffic to FILE in socat's -x format "
                                     "('>' host to devices, '<' replies); arm-packet-decode --input socat reads it")
        ->type_name("FILE");
    app.add_flag("--pace", opt.pace,
                 "Deliver bytes at the nominal baud rate and honour the servos' return delay "
                 "(default: replies at once, as fast as the pty allows)");
    app.add_option("--pace-latency-credit", opt.latency_credit_us,
                   "With --pace, credit the pty's own one-way latency, measured at startup as half the "
                   "shortest of hundreds of hops on a spare pty, but at most US: each request starts on the "
                   "simulated line that much before the simulator saw it, and each reply is written "
                   "that much before its last byte is due, so that the client gets bytes when a real "
                   "wire would deliver them, no sooner; 0 turns the credit off")
        ->check(armcli::in_range(kLatencyCreditUs))->type_name("US")->capture_default_str();
    app.add_option("--baud", opt.baud,
                   "Line rate [bit/s]: every servo's Baud Rate register is set for it, and with --pace "
                   "it times the bytes (default: the model's; 1000000 with --servos)")
        ->check(CLI::Range(300, 4500000));
    app.add_option("--drop", opt.drop, "Lose each reply with probability P")->check(armcli::in_range(kProbability))->type_name("P");
    app.add_option("--corrupt", opt.corrupt, "Flip one bit of each reply with probability P")
        ->check(armcli::in_range(kProbability))->type_name("P");
    app.add_option("--delay-ms", opt.delay_ms, "Delay every reply by MS milliseconds")
        ->check(armcli::in_range(kDelayMs))->type_name("MS");
    app.add_option("--dead", opt.dead, "A device id that never answers (repeatable)")
        ->type_name("ID")->check(CLI::Range(0, 253));
    app.add_flag("--echo", opt.echo, "Echo every byte the host sends, like some RS-485 adapters");
    app.add_option("--seed", opt.seed, "Seed of the fault draws (same seed, same faults)")->type_name("N")->capture_default_str();
    app.add_flag("-q,--quiet", opt.quiet, "No summary on standard error at exit");
    if (int rc = armcli::parse(app, argc, argv); rc >= 0) return rc;
    if (opt.model.list_models) {
        armcli::print_model_list(stdout);
        return armcli::kExitOk;
    }
    arm::sim::BusOptions bo;
    bo.timed = opt.pace;
    bo.echo = opt.echo;
    bo.faults.seed = opt.seed;
    bo.faults.drop = opt.drop;
    bo.faults.corrupt = opt.corrupt;
    bo.faults.delay_ns = static_cast<arm::Nanos>(std::llround(opt.delay_ms * 1e6));
    bo.faults.dead = opt.dead;
    std::string error;
    std::unique_ptr<arm::sim::Bus> bus;
    std::optional<arm::Model> model;
    if (!opt.servos.empty() && !opt.trace.empty()) {
        fmt::print(stderr, "arm-bus-sim: --trace needs a model (its joints), not --servos\n");
        return armcli::kExitUsage;
    }
    if (!opt.servos.empty()) {
        const auto groups = arm::sim::parse_servo_list(opt.servos, error);
        if (groups.empty()) {
            fmt::print(stderr, "arm-bus-sim: --servos {}: {}\n", arm::printable_quote(opt.servos), error);
            return armcli::kExitUsage;
        }
        std::string joined;
        for (const std::string& f : opt.faults) joined += (joined.empty() ? "" : ",") + f;
        const auto faults = arm::sim::parse_fault_list(joined, groups, error);
        if (!joined.empty() && faults.empty()) {
            fmt::print(stderr, "arm-bus-sim: --fault {}\n", arm::printable_text(error));
            return armcli::kExitUsage;
        }
        bo.baud = opt.baud > 0 ? opt.baud : kServosDefaultBaud;
        bus = arm::sim::make_servo_bus(groups, bo, faults);
    } else if (!opt.faults.empty()) {
        fmt::print(stderr, "arm-bus-sim: --fault needs --servos (the servos it names)\n");
        return armcli::kExitUsage;
    } else {
        model = armcli::load_model("arm-bus-sim", opt.model);
        if (!model || armcli::refuse_model("arm-bus-sim", *model, armcli::ModelNeed::bus)) return armcli::kExitUsage;
        bo.baud = opt.baud > 0 ? opt.baud : model->serial.baud;
        bus = arm::sim::make_model_bus(*model, bo, error);
        if (!bus) {
            fmt::print(stderr, "arm-bus-sim: model {}: {}\n", model->name, error);
            return armcli::kExitUsage;
        }
    }
    if (!opt.hand.empty()) {
        std::vector<arm::sim::HandMove> moves;
        if (!armsim::read_hand_file(opt.hand, moves, error) || !arm::sim::attach_hands(*bus, moves, error)) {
            fmt::print(stderr, "arm-bus-sim: --hand {}: {}\n", arm::printable_quote(opt.hand), error);
            return armcli::kExitUsage;
        }
    }
    std::unique_ptr<armsim::TraceWriter> trace;
    if (!opt.trace.empty()) {
        auto probe = arm::sim::JointProbe::make(*bus, *model, error);
        if (probe) trace = armsim::TraceWriter::open(opt.trace, std::move(*probe), *model, error);
        if (!trace) {
            fmt::print(stderr, "arm-bus-sim: --trace {}: {}\n", arm::printable_quote(opt.trace), error);
            return probe ? armcli::kExitIo : armcli::kExitUsage;
        }
    }
    std::FILE* log_file = nullptr;
    if (!opt.log.empty() && !(log_file = std::fopen(opt.log.c_str(), "w"))) {
        fmt::print(stderr, "arm-bus-sim: {}: cannot write the log: {}\n", opt.log, std::strerror(errno));
        return armcli::kExitIo;
    }
    arm::capture::SocatLog log([&](std::string_view s) {
        std::fwrite(s.data(), 1, s.size(), log_file);
        std::fflush(log_file);  // readable while the simulator runs
    });
    auto pty = arm::sim::PtyHost::open(error);
    if (!pty) {
        fmt::print(stderr, "arm-bus-sim: {}\n", error);
        return armcli::kExitIo;
    }
    if (!opt.link.empty() && !pty->make_link(opt.link, error)) {
        fmt::print(stderr, "arm-bus-sim: {}\n", error);
        return armcli::kExitIo;
    }
    struct sigaction sa {};
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, nullptr);
    sigaction(SIGTERM, &sa, nullptr);
    signal(SIGPIPE, SIG_IGN);
    // Measured before the path is printed, so that no client waits for it.
    arm::Nanos latency_credit = 0;
    if (opt.pace && opt.latency_credit_us > 0) {
        // 40 round trips per placement, pattern and round: 1,920 hops on two cores, about 0.2 s.
        const arm::sim::PtyLatency lat = arm::sim::measure_pty_latency(40, error);
        if (lat.hops == 0) {
            fmt::print(stderr, "arm-bus-sim: {} (pacing without a latency credit)\n", error);
        } else {
            latency_credit =
                std::min<arm::Nanos>(lat.credit, static_cast<arm::Nanos>(std::llround(opt.latency_credit_us * 1e3)));
            if (!opt.quiet)
                fmt::print(stderr,
                           "arm-bus-sim: --pace: pty latency credit {:.1f} us (half the shortest of {} hops "
                           "on a spare pty, {:.1f} us; median {:.1f} us; at most {:g} us)\n",
                           latency_credit * 1e-3, lat.hops, lat.shortest * 1e-3, lat.median * 1e-3,
                           opt.latency_credit_us);
        }
    } else if (opt.pace && !opt.quiet) {
        fmt::print(stderr, "arm-bus-sim: --pace: no pty latency credit\n");
    }
    // The first line is the contract: scripts read the path from it.
    fmt::print("{}\n", pty->path());
    std::fflush(stdout);

    arm::sim::ServeOptions so;
    so.log = log_file ? &log : nullptr;
    so.stop = &g_stop;
    so.latency_credit = latency_credit;
    if (trace) {
        so.on_tick = [&](arm::Nanos t) { trace->sample(t); };
        so.tick_period = static_cast<arm::Nanos>(std::llround(1e9 / opt.trace_rate));
    }
    error = arm::sim::serve_pty(*bus, *pty, so);
    if (log_file) std::fclose(log_file);
    if (trace && !trace->close() && error.empty()) error = fmt::format("--trace {}: cannot write it", opt.trace);
    if (!opt.quiet) {
        const auto& s = bus->stats();
        fmt::print(stderr, "arm-bus-sim: {}: {} bytes from the host, {} replies ({} dropped, {} corrupted, {} collisions)\n",
                   pty->path(), s.host_bytes, s.replies, s.dropped, s.corrupted, s.collisions);
    }
    if (!error.empty()) {
        fmt::print(stderr, "arm-bus-sim: {}\n", error);
        return armcli::kExitIo;
    }
    return armcli::kExitOk;
}
