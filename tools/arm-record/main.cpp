// arm-record: every joint of an arm (or registry servos) read at --rate, written as timed joint
// records 'q1 .. qn t=MS' (what arm-traj and arm-packet-encode read) or JSON Lines; --teach
// switches the torque off first and back on at the end, where the arm then is. The sampling, the
// joints and the torque are arm::monitor's (recorder.hpp, joint_source.hpp, torque.hpp); this
// parses the options, opens the port, prints the records and the summary.
#include <sys/stat.h>
#include <unistd.h>

#include <csignal>
#include <cstdio>

#include "arm/base/number_range.hpp"
#include "arm/base/units.hpp"
#include "arm/connect/connect.hpp"
#include "arm/monitor/monitor.hpp"
#include "arm/sim/servo_bus.hpp"
#include "arm/transport/latency_timer.hpp"
#include "cli.hpp"
#include "joint_sample.hpp"
#include "servo_cli.hpp"

namespace {

constexpr const char* kTool = "arm-record";
constexpr arm::NumberRange kRateHz{0.1, 1000, "Hz"};
constexpr arm::NumberRange kDurationS{0, 1e6, "s"};
// Registry servos without an arm: the rate arms are commonly run at (the X series leaves the
// factory at 57,600 bit/s: --baud).
constexpr int kDefaultServoBaud = 1'000'000;

volatile std::sig_atomic_t g_stop = 0;
void on_signal(int sig) { g_stop = sig; }

// A message on stderr that never throws (fmt::print throws when stderr is a closed pipe): the
// paths that put the torque back on must reach that write whatever happened to stderr.
void say(std::string_view message) {
    std::fprintf(stderr, "%s: %s\n", kTool, arm::printable_text(message).c_str());
}

struct Options {
    std::string port, servos, protocol, read = "fast", clock = "first";
    armcli::ModelOptions model;
    armcli::FormatOptions format;
    int baud = 0, retries = 2;
    double rate_hz = 50, duration_s = 0, latency_ms = 20;
    long samples = 0;
    bool teach = false, keep_limp = false, quiet = false, echo = false;
};

void add_options(CLI::App& app, Options& opt) {
    app.add_option("-p,--port", opt.port, "Serial port, pty, or sim[:MODEL] (the simulated bus in this process)")
        ->required()->type_name("PORT");
    armcli::add_model_options(app, opt.model);
    app.add_option("--servos", opt.servos,
                   "Without an arm: registry servos MODEL:IDS[,MODEL:IDS...] (XM430-W350:1-6), one value each, "
                   "present_position in degrees by the registry's unit; with --port sim, the simulated servos")
        ->type_name("MODEL:IDS");
    app.add_option("--protocol", opt.protocol, "With --servos: the protocol every one of them must speak")
        ->check(CLI::IsMember({"dxl1", "dxl2"}));
    app.add_option("-b,--baud", opt.baud, "Line rate [bit/s] (default: the model's; 1000000 with --servos)")
        ->check(CLI::Range(300, 4500000));
    app.add_option("-r,--rate", opt.rate_hz, "Samples a second [Hz]")
        ->check(armcli::in_range(kRateHz))->type_name("HZ")->capture_default_str();
    app.add_option("--duration", opt.duration_s, "Stop after S seconds (0: no limit)")
        ->check(armcli::in_range(kDurationS))->type_name("S");
    app.add_option("-n,--samples", opt.samples, "Stop after N samples (default: run until SIGINT or SIGTERM)")
        ->check(CLI::Range(1L, 1'000'000'000L))->type_name("N");
    app.add_option("--read", opt.read,
                   "How Protocol 2.0 servos are read: fast (FAST_SYNC_READ or FAST_BULK_READ), plain (SYNC_READ "
                   "or BULK_READ) or each (a READ per servo); Protocol 1.0 servos are read one READ each")
        ->check(CLI::IsMember({"fast", "plain", "each"}))->capture_default_str();
    app.add_option("--clock", opt.clock,
                   "What t= counts from: first (the first sample) or monotonic (CLOCK_MONOTONIC, which every process "
                   "on the machine shares: arm-send --clock monotonic measures its latency from the read)")
        ->check(CLI::IsMember({"first", "monotonic"}))->capture_default_str();
    app.add_flag("--teach", opt.teach,
                 "Switch every servo's torque off first, so the arm can be moved by hand, and back on at the end "
                 "where it then is (goal_position set to present_position first)");
    app.add_flag("--keep-limp", opt.keep_limp, "With --teach: leave the torque off at the end");
    armcli::add_format_options(app, opt.format);
    app.add_flag("-q,--quiet", opt.quiet, "No summary on standard error");
    armcli::add_link_options(app, opt.retries, opt.latency_ms, opt.echo);
}

// What to read and where: the port opened and the joints, or the exit status.
struct Setup {
    std::unique_ptr<arm::Transport> port;
    arm::monitor::JointSource joints;
    std::optional<arm::Model> model;  //!< the arm, when there is one
    int status = 0;
};

int usage(const std::string& why) {
    fmt::print(stderr, "{}: {}\n", kTool, why);
    return armcli::kExitUsage;
}

// The opened port into the set-up, or the reason it did not open (exit 3).
void take_port(Setup& s, arm::OpenResult r) {
    if (!r.transport) {
        fmt::print(stderr, "{}: {}\n", kTool, r.error);
        s.status = armcli::kExitIo;
        return;
    }
    s.port = std::move(r.transport);
}

// The registry servos of --servos, and on --port sim their simulated bus.
Setup servo_setup(const CLI::App& app, const Options& opt) {
    Setup s;
    if (app.count("--model") || opt.port.starts_with("sim:")) {
        s.status = usage("--servos are servos without an arm; --model's arm has its own servos (give one or the other)");
        return s;
    }
    std::string error;
    const std::vector<arm::sim::ServoGroup> groups = arm::sim::parse_servo_list(opt.servos, error);
    if (groups.empty()) {
        s.status = usage(fmt::format("--servos {}: {}", arm::printable_quote(opt.servos), error));
        return s;
    }
    std::vector<arm::monitor::IdServo> ids;
    for (const arm::sim::ServoGroup& g : groups) {
        // One port, one rate: a group's @BAUD would be honoured by --port sim and ignored by a
        // real port, so it is refused everywhere.
        if (g.baud != 0) {
            s.status = usage(fmt::format("--servos: @BAUD ({} bit/s for {}): one port has one rate, give --baud",
                                         g.baud, g.model->name));
            return s;
        }
        if (!opt.protocol.empty() && g.model->protocol != (opt.protocol == "dxl2" ? 2 : 1)) {
            s.status = usage(fmt::format("--servos: {} speaks Protocol {}.0, not --protocol {}", g.model->name,
                                         g.model->protocol, opt.protocol));
            return s;
        }
        for (int id : g.ids) ids.push_back({g.model, id});
    }
    const int baud = opt.baud > 0 ? opt.baud : kDefaultServoBaud;
    s.joints = arm::monitor::servo_joints(ids, baud);
    arm::OpenResult r = opt.port == "sim" ? arm::open_sim_servos(groups, baud)
                                          : arm::open_port(opt.port, baud, *arm::builtin_model("ai-arm"));
    take_port(s, std::move(r));
    return s;
}

// The joints of the arm model.
Setup model_setup(const Options& opt) {
    Setup s;
    if (!opt.protocol.empty()) {
        s.status = usage("--protocol goes with --servos; an arm model has its own protocol");
        return s;
    }
    s.model = armcli::model_prelude(kTool, opt.model, s.status);
    if (!s.model) return s;
    const int baud = opt.baud > 0 ? opt.baud : s.model->serial.baud;
    std::string error;
    std::optional<arm::monitor::JointSource> joints = arm::monitor::model_joints(*s.model, baud, error);
    if (!joints) {
        s.status = usage(error);
        return s;
    }
    s.joints = std::move(*joints);
    arm::OpenResult r = arm::open_port(opt.port, baud, *s.model);
    take_port(s, std::move(r));
    return s;
}

bool stdout_is_file() {
    struct stat st {};
    return fstat(STDOUT_FILENO, &st) == 0 && S_ISREG(st.st_mode);
}

// The sampling loop: until --samples, --duration, a signal, a failed port or output.
int record(const Options& opt, Setup& s, arm::monitor::Recorder& recorder) {
    armcli::Output out;
    // A pipe or terminal gets each record at once (a live pipeline); a file in large blocks.
    out.set_line_buffered(!stdout_is_file());
    const arm::Nanos end = opt.duration_s > 0 ? static_cast<arm::Nanos>(opt.duration_s * 1e9) : 0;
    const auto stopped = [] { return g_stop != 0; };
    int status = armcli::kExitOk;
    while (!stopped() && (opt.samples == 0 || recorder.schedule().taken_count() < opt.samples)) {
        if (end && recorder.due() >= end) break;
        const std::optional<arm::monitor::RecordedSample> r = recorder.next(stopped);
        if (!r) break;
        // The first problem of each kind at once (a dead servo's every sample fails alike: one
        // line, not one per sample); the summary counts them all.
        if (r->new_problem && !r->sample.port_failed)
            say(fmt::format("sample at {:.3f} ms: {}", static_cast<double>(r->t) / 1e6, r->sample.problem));
        if (r->sample.port_failed) {
            fmt::print(stderr, "{}: {}\n", kTool, arm::printable_text(r->sample.problem));
            status = armcli::kExitIo;
            break;
        }
        if (!r->q) {
            status = armcli::kExitNoReply;
            // Nothing has ever answered: the wrong port or rate, not a servo that dropped out.
            if (recorder.complete() == 0 && r->sample.missing == static_cast<int>(r->sample.raw.size())) {
                fmt::print(stderr, "{}: no servo answers on {} at {} bit/s ('arm-scan --port {}' looks at every rate)\n",
                           kTool, s.port->name(), s.port->baud(), s.port->name());
                break;
            }
            continue;
        }
        armcli::append_joint_sample(out.buf(), opt.format, s.model, *r->q, opt.clock == "monotonic" ? r->monotonic : r->t);
        // glibc drops what a failed write held and lets later writes "succeed": ask each time.
        if (!out.end_record()) {
            fmt::print(stderr, "{}: cannot write to standard output\n", kTool);
            return armcli::kExitIo;
        }
    }
    if (!out.flush()) {
        fmt::print(stderr, "{}: cannot write to standard output\n", kTool);
        return armcli::kExitIo;
    }
    return status;
}

int worst(int a, int b) { return a != armcli::kExitOk ? a : b; }

// What putting the torque back on did: each goal clamped into its servo's limits (the hand took
// the joint past them), and a failure.
void say_held(const arm::monitor::Held& held) {
    for (const arm::monitor::Clamp& c : held.clamped)
        say(fmt::format("--teach: id {}: present_position {} is outside {} ({} ~ {}): goal_position clamped from {} to {}",
                        c.id, c.from, c.bounds, c.lo, c.hi, c.from, c.to));
    if (!held.outcome.ok()) say("--teach: torque on: " + held.outcome.message);
}

// --teach's end: every servo held where it is; its exit status.
int torque_back_on(const Setup& s, const arm::setup::LinkOptions& link) {
    const arm::monitor::Held held = arm::monitor::hold_where_they_are(*s.port, s.joints.all, link);
    say_held(held);
    return armcli::exit_of(held.outcome.status);
}

}  // namespace

static int run(int argc, char** argv) {
    CLI::App app{
        "Record an arm's joints: every joint of the model (--model, default ai-arm; or registry servos with "
        "--servos) read at --rate in the fewest transactions the protocol has (FAST_SYNC_READ, SYNC_READ, "
        "BULK_READ, a READ each on Protocol 1.0), written as timed joint records 'q1 .. qn t=MS' (t from the "
        "first sample; what arm-traj and arm-packet-encode read) or --json. --teach switches the torque off "
        "first, so that the arm can be moved by hand, and back on at the end where it then is, unless "
        "--keep-limp. SIGINT stops it with every record read written. At the end it says the rate achieved, "
        "the sample times missed and the servos that did not answer.",
        kTool};
    armcli::configure_app(app, kTool);
    Options opt;
    add_options(app, opt);
    if (int rc = armcli::parse(app, argc, argv); rc >= 0) return rc;
    if (opt.model.list_models) {
        armcli::print_model_list(stdout);
        return armcli::kExitOk;
    }
    if (opt.keep_limp && !opt.teach) return usage("--keep-limp goes with --teach");
    if (const std::string w = arm::latency_timer_warning(opt.port); !w.empty()) fmt::print(stderr, "{}: {}\n", kTool, w);
    Setup s = opt.servos.empty() ? model_setup(opt) : servo_setup(app, opt);
    if (!s.port) return s.status;

    // SA_RESTART: a signal that comes while a record is being written to a full pipe must not
    // fail that write (glibc would drop the buffer); the sampling's own waits return on it.
    // SIGHUP and SIGQUIT too (a dropped ssh session): every one of them ends the run with the
    // records written and, with --teach, the torque back on.
    struct sigaction sa {};
    sa.sa_handler = on_signal;
    sa.sa_flags = SA_RESTART;
    sigemptyset(&sa.sa_mask);
    for (int sig : {SIGINT, SIGTERM, SIGHUP, SIGQUIT}) sigaction(sig, &sa, nullptr);
    // A reader that went away (arm-record | head) shows as a failed write, checked per record.
    signal(SIGPIPE, SIG_IGN);

    const arm::setup::LinkOptions link{opt.retries, opt.latency_ms, opt.echo};
    if (opt.teach) {
        // A servo that goal_position cannot hold is refused before any torque goes off; a start
        // that fails part-way switches back on whatever it switched off.
        arm::monitor::Held restored;
        if (const arm::setup::Outcome start = arm::monitor::start_teaching(*s.port, s.joints.all, link, restored);
            !start.ok()) {
            say("--teach: " + start.message);
            say_held(restored);
            return armcli::exit_of(start.status);
        }
    }
    const auto period = static_cast<arm::Nanos>(1e9 / opt.rate_hz);
    const arm::monitor::ReadPreference pref = opt.read == "each"    ? arm::monitor::ReadPreference::each
                                              : opt.read == "plain" ? arm::monitor::ReadPreference::plain
                                                                    : arm::monitor::ReadPreference::fast;
    arm::monitor::Recorder recorder(*s.port, s.joints, link, period, pref);
    int status = armcli::kExitIo;
    // Whatever ends the sampling (an exception from a failed write included), the torque goes
    // back on before anything else: a taught arm is never left limp by an error.
    try {
        status = record(opt, s, recorder);
    } catch (const std::exception& e) {
        say(e.what());
    }
    if (opt.teach && !opt.keep_limp) status = worst(status, torque_back_on(s, link));
    if (!opt.quiet) fmt::print(stderr, "{}: {}\n", kTool, recorder.summary());
    if (status != armcli::kExitOk) return status;
    switch (g_stop) {
        case SIGINT: return armcli::kExitInterrupted;
        case SIGTERM: return armcli::kExitTerminated;
        case SIGHUP: return armcli::kExitHangup;
        case SIGQUIT: return armcli::kExitQuit;
        default: return armcli::kExitOk;
    }
}

int main(int argc, char** argv) {
    // fmt throws when a write to a closed pipe or a full disk fails: an I/O error, said.
    try {
        return run(argc, argv);
    } catch (const std::exception& e) {
        say(e.what());
        return armcli::kExitIo;
    }
}
